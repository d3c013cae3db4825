# bench/api: Google Benchmark of the fix hub: serialisation, publish, fan-out to subscribers.
add_executable(api_bench api_bench.cpp)
target_link_libraries(api_bench PRIVATE gyrorts_service benchmark::benchmark gyrorts_warnings)
