# tests/cli: the shared option parser, and the built programs' --help, --version and bad flags.
gyrorts_add_test(cli_option_tests LABEL unit
  SOURCES options_test.cpp
  LIBS gyrorts_cli)

gyrorts_add_test(cli_binary_tests LABEL unit
  SOURCES cli_binaries_test.cpp
  LIBS gyrorts_boost nlohmann_json::nlohmann_json Threads::Threads)
target_include_directories(cli_binary_tests PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(cli_binary_tests PRIVATE
  GYRORTS_PATH="$<TARGET_FILE:gyrorts>"
  GYRORTS_SIM_PATH="$<TARGET_FILE:gyrorts-sim>"
  GYRORTS_LOAD_PATH="$<TARGET_FILE:gyrorts-load>"
  GYRORTS_PROJECT_VERSION="${PROJECT_VERSION}")
add_dependencies(cli_binary_tests gyrorts gyrorts-sim gyrorts-load)
