# bench/drivers: Google Benchmark of the GeoCOM codec (reply parsing, request encoding, framing).
add_executable(geocom_bench geocom_bench.cpp)
target_link_libraries(geocom_bench PRIVATE gyrorts_drivers benchmark::benchmark gyrorts_warnings)
