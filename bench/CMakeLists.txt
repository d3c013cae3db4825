# bench: Google Benchmark programs (figures in docs/performance.md); one subfolder per area.
foreach(sub geo drivers store service api)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
