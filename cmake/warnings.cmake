# warnings.cmake: the INTERFACE target that carries the project's warning flags.
add_library(gyrorts_warnings INTERFACE)
target_compile_options(gyrorts_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
  -Wold-style-cast -Woverloaded-virtual)
if(GYRORTS_WERROR)
  target_compile_options(gyrorts_warnings INTERFACE -Werror)
endif()
