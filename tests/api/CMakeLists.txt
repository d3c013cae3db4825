# tests/api: the api against an in-memory backend, over loopback HTTP and WebSocket (unit).
add_library(gyrorts_api_test_support STATIC memory_backend.cpp test_harness.cpp)
target_link_libraries(gyrorts_api_test_support PUBLIC gyrorts_api GTest::gtest
                                               PRIVATE gyrorts_warnings)
target_compile_definitions(gyrorts_api_test_support PRIVATE
  GYRORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

gyrorts_add_test(api_tests LABEL unit
  SOURCES
    api_unit_test.cpp
    auth_test.cpp
    fix_json_writer_test.cpp
    hub_test.cpp
    limits_test.cpp
    openapi_test.cpp
    query_test.cpp
    rest_test.cpp
    stream_test.cpp
  LIBS gyrorts_api_test_support)

# Its own program: it replaces the global operator new with a counting one.
gyrorts_add_test(hub_memory_tests LABEL unit
  SOURCES replay_memory_test.cpp
  LIBS gyrorts_api_test_support)

gyrorts_add_test(api_fuzz_tests LABEL unit
  SOURCES fuzz_test.cpp
  LIBS gyrorts_api_test_support
  TIMEOUT 600)
