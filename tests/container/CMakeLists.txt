# tests/container: scripts/container-test under the ctest label `container` (the host's binaries in
# podman images, the e2e suite through docker/podman-run), and the Dockerfile's package list (unit).

gyrorts_add_test(container_files_tests LABEL unit SOURCES dockerfile_packages_test.cpp)

# Every e2e test program (tests/e2e is added before this folder), run against the containers, the
# programs with the longest time limit first (a few tests at a time: the long ones start first).
set(container_test_args --gyrorts $<TARGET_FILE:gyrorts> --sim $<TARGET_FILE:gyrorts-sim>)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/../e2e/CMakeLists.txt)
  get_property(e2e_targets DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/../e2e
               PROPERTY BUILDSYSTEM_TARGETS)
  set(by_timeout "")
  foreach(t IN LISTS e2e_targets)
    get_target_property(timeout ${t} GYRORTS_E2E_TIMEOUT)
    if(timeout)
      list(APPEND by_timeout "${timeout}:${t}")
    endif()
  endforeach()
  list(SORT by_timeout COMPARE NATURAL ORDER DESCENDING)
  foreach(entry IN LISTS by_timeout)
    string(REGEX REPLACE "^[0-9]+:" "" t "${entry}")
    list(APPEND container_test_args --e2e $<TARGET_FILE:${t}>)
  endforeach()
endif()

add_test(NAME container_test
         COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/container-test ${container_test_args})
# Cold: debootstrap and three image builds before the tests (docs/deployment.md gives the times).
# The longest test, mostly waiting on image builds: ctest starts it first so the rest run beside it.
set_tests_properties(container_test PROPERTIES LABELS container TIMEOUT 2700 COST 1000)
