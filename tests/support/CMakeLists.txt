# tests/support: what several test folders share, compiled once: the HTTP client.
add_library(gyrorts_test_http STATIC http_client.cpp)
target_link_libraries(gyrorts_test_http PUBLIC nlohmann_json::nlohmann_json
                                        PRIVATE gyrorts_boost gyrorts_warnings)
