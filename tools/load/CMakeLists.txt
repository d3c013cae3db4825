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
target_include_directories(gyrorts-load PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(gyrorts-load PRIVATE gyrorts_sim PkgConfig::PQXX Threads::Threads
                                           gyrorts_warnings)
target_compile_definitions(gyrorts-load PRIVATE
  GYRORTS_LOAD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GYRORTS_LOAD_GYRORTS="$<TARGET_FILE:gyrorts>")
add_dependencies(gyrorts-load gyrorts)
