# tests/e2e: end to end through `gyrorts serve`, gyrorts-sim and PostgreSQL (label integration).
# Test names start with E2E (ctest -R E2E; the fault suite: -R E2EFault); those that need the
# service as a direct child (SIGKILL, LD_PRELOAD of libfaketime) are named *Kill*.

# The clients (WebSocket, PostgreSQL; HTTP from tests/support), compiled once for every e2e program.
add_library(e2e_support STATIC e2e_clients.cpp)
target_link_libraries(e2e_support PUBLIC gyrorts_test_http PkgConfig::PQXX nlohmann_json::nlohmann_json
                                         Threads::Threads PRIVATE gyrorts_boost gyrorts_warnings)
target_include_directories(e2e_support PUBLIC ${PROJECT_SOURCE_DIR})

# e2e_add_test(NAME SOURCES ... [TIMEOUT s] [ALONE]): like gyrorts_add_test, with the paths of the
# two programs; ALONE: ctest runs its tests with nothing beside them.
function(e2e_add_test name)
  cmake_parse_arguments(T "ALONE" "TIMEOUT" "SOURCES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE e2e_support GTest::gtest GTest::gtest_main
                                        gyrorts_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    GYRORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    GYRORTS_E2E_SERVE_BIN="$<TARGET_FILE:gyrorts>"
    GYRORTS_E2E_SIM_BIN="$<TARGET_FILE:gyrorts-sim>")
  add_dependencies(${name} gyrorts gyrorts-sim)
  # The container test runs the programs with the longest time limit first.
  set_target_properties(${name} PROPERTIES GYRORTS_E2E_TIMEOUT ${T_TIMEOUT})
  set(props LABELS integration TIMEOUT ${T_TIMEOUT} COST 60)
  if(T_ALONE)
    list(APPEND props RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES ${props})
endfunction()

e2e_add_test(e2e_tests TIMEOUT 360
  SOURCES backend_test.cpp stream_test.cpp fault_test.cpp kill_test.cpp reboot_test.cpp
    replay_test.cpp geodetic_test.cpp)
# The wall-clock jump test preloads libfaketime into `gyrorts serve`, and before it this shim (no
# sanitizers: it is loaded ahead of their runtime), which keeps libfaketime away from the
# service's monotonic timerfd (see the file's head).
add_library(e2e_timerfd_passthrough MODULE timerfd_passthrough.cpp)
set_target_properties(e2e_timerfd_passthrough PROPERTIES COMPILE_OPTIONS "" LINK_OPTIONS "")
# Alone: under a loaded machine libfaketime's start-up, preloaded ahead of the sanitizer runtime,
# has hung `gyrorts serve` before main (twice in a row in one run); on a quiet one it has not.
e2e_add_test(e2e_clock_tests TIMEOUT 420 ALONE SOURCES clock_test.cpp)
target_compile_definitions(e2e_clock_tests PRIVATE
  GYRORTS_E2E_TIMERFD_SHIM="$<TARGET_FILE:e2e_timerfd_passthrough>")
add_dependencies(e2e_clock_tests e2e_timerfd_passthrough)
e2e_add_test(e2e_outage_tests TIMEOUT 420 SOURCES outage_test.cpp)
# The advancing face: 20 support advances (and a restart after the tenth), minutes each.
e2e_add_test(e2e_advance_tests TIMEOUT 600 SOURCES advance_test.cpp)
e2e_add_test(e2e_site_tests TIMEOUT 300 SOURCES site_test.cpp)
e2e_add_test(e2e_calibration_tests TIMEOUT 480 SOURCES calibration_test.cpp)
# The whole face: one simulator of two stations, both tracking the one shearer.
e2e_add_test(e2e_whole_face_tests TIMEOUT 420 SOURCES whole_face_test.cpp)
# Availability on the whole face: the shearer passes a leg hiding it from one station.
e2e_add_test(e2e_availability_tests TIMEOUT 600 SOURCES availability_test.cpp)
# Set up again after an advance: both stations at the gyro's real duration (5.5 to 7.5 min).
e2e_add_test(e2e_resetup_tests TIMEOUT 600 SOURCES resetup_test.cpp)
