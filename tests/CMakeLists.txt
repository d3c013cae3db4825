# tests: GoogleTest suites discovered by ctest and labelled unit, integration, browser, container.

# Tests and benchmarks see the whole repository (the libraries show only their own folder).
include_directories(${PROJECT_SOURCE_DIR})

# gyrorts_add_test(NAME LABEL label SOURCES ... [LIBS ...] [TIMEOUT seconds])
function(gyrorts_add_test name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main
                                        gyrorts_warnings)
  target_compile_definitions(${name} PRIVATE
    GYRORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GYRORTS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    GYRORTS_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # Integration tests take seconds each: ctest starts them first (COST), the quick ones fill in.
  set(cost 1)
  if(T_LABEL STREQUAL "integration")
    set(cost 50)
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} COST ${cost})
endfunction()

# One folder per area; each owns its CMakeLists.txt.
foreach(sub support repo geo drivers sim service store api integration e2e mqtt badinput analysis browser container cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
