# drivers/cli: the command-line parser shared by every program, and the build's version and commit.
add_library(gyrorts_cli STATIC options.cpp)
gyrorts_layer_headers(gyrorts_cli drivers)
target_link_libraries(gyrorts_cli PRIVATE gyrorts_warnings)

# Linked by the executables only: a new commit relinks them, nothing else.
gyrorts_version_library(gyrorts_version)
gyrorts_layer_headers(gyrorts_version drivers)
target_link_libraries(gyrorts_version PRIVATE gyrorts_warnings)
