# bench/store: ingest rate of the COPY fix writer against one INSERT per fix (docs/performance.md).
add_executable(store_bench store_bench.cpp)
target_link_libraries(store_bench PRIVATE gyrorts_service gyrorts_warnings)
target_compile_definitions(store_bench PRIVATE GYRORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
