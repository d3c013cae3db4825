# app: the composition root: main, the `gyrorts` commands and the adapter that gives the api the
# service (the only folder that includes both).
add_library(gyrorts_app STATIC
  cli/commands.cpp
  cli/geo_command.cpp
  cli/geocom_command.cpp
  cli/migrate_command.cpp
  cli/report_command.cpp
  cli/serve_command.cpp
  cli/version_command.cpp
  fusion_sink.cpp
  service_backend.cpp
  site_start.cpp
)
gyrorts_layer_headers(gyrorts_app app)
target_link_libraries(gyrorts_app
  PUBLIC gyrorts_api gyrorts_service gyrorts_cli gyrorts_version
  PRIVATE gyrorts_warnings)
target_compile_definitions(gyrorts_app PRIVATE
  GYRORTS_DEFAULT_DASHBOARD_DIR="${PROJECT_SOURCE_DIR}/api/dashboard")

add_executable(gyrorts main.cpp)
target_link_libraries(gyrorts PRIVATE gyrorts_app gyrorts_warnings)
