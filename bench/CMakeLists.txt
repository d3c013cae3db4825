# bench: Google Benchmark programs (figures in docs/performance.md); one subfolder per area.

# Tests and benchmarks see the whole repository (the libraries show only their own folder).
include_directories(${PROJECT_SOURCE_DIR})
foreach(sub geo drivers store service api mqtt)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
