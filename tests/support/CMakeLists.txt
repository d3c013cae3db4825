# tests/support: what several test folders share: the HTTP client, compiled once, and
# child_process.hpp (starting, reading, signalling and reaping child programs), header-only since
# tests/cli uses it through tests/badinput/program_run.hpp without linking anything from here.
add_library(gyrorts_test_http STATIC http_client.cpp)
target_link_libraries(gyrorts_test_http PUBLIC nlohmann_json::nlohmann_json
                                        PRIVATE gyrorts_boost gyrorts_warnings)

gyrorts_add_test(support_child_process_tests LABEL unit SOURCES child_process_test.cpp)
