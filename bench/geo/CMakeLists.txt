# bench/geo: Google Benchmark of the per-fix path (polar fix, Kalman update) and a free station.
add_executable(geo_bench geo_bench.cpp)
target_link_libraries(geo_bench PRIVATE gyrorts_geo benchmark::benchmark gyrorts_warnings)
