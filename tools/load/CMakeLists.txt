# tools/load: gyrorts-load, the load generator (in-process simulators, stream clients, report).
add_executable(gyrorts-load
  main.cpp
  options.cpp
  histogram.cpp
  sim_farm.cpp
  stream_clients.cpp
  service_process.cpp
  report.cpp
)
gyrorts_layer_headers(gyrorts-load tools)
target_link_libraries(gyrorts-load PRIVATE gyrorts_sim gyrorts_cli gyrorts_version PkgConfig::PQXX Threads::Threads
                                           gyrorts_warnings)
target_compile_definitions(gyrorts-load PRIVATE
  GYRORTS_LOAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GYRORTS_LOAD_GYRORTS="$<TARGET_FILE:gyrorts>")
add_dependencies(gyrorts-load gyrorts)

# A short run of gyrorts-load itself (needs PostgreSQL: GYRORTS_TEST_DB_URL, set by scripts/test).
if(GYRORTS_BUILD_TESTS)
  enable_testing()  # the root enables testing only after this directory
  include(GoogleTest)
  add_executable(load_smoke_test load_smoke_test.cpp)
  target_link_libraries(load_smoke_test PRIVATE PkgConfig::PQXX nlohmann_json::nlohmann_json
                                                GTest::gtest GTest::gtest_main gyrorts_warnings)
  target_compile_definitions(load_smoke_test PRIVATE
    GYRORTS_LOAD_BIN="$<TARGET_FILE:gyrorts-load>")
  add_dependencies(load_smoke_test gyrorts-load)
  gtest_discover_tests(load_smoke_test
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS integration TIMEOUT 400)
endif()
