# tests/drivers: GeoCOM codec, typed RPCs, client over loopback, instrument, field tool, fuzz run.
gyrorts_add_test(geocom_tests LABEL unit
  SOURCES codec_test.cpp errc_test.cpp rpc_test.cpp client_test.cpp time_mapper_test.cpp
    geocom_instrument_test.cpp
  LIBS gyrorts_drivers)

# The field tool's source is compiled in directly, so the test needs only the drivers.
gyrorts_add_test(geocom_command_tests LABEL unit
  SOURCES geocom_command_test.cpp ${PROJECT_SOURCE_DIR}/service/cli/geocom_command.cpp
  LIBS gyrorts_drivers nlohmann_json::nlohmann_json)
