# tests/sim: the simulator's pure parts (unit) and gyrorts-sim driven over TCP (integration).
gyrorts_add_test(sim_unit_tests LABEL unit
  SOURCES
    scene_test.cpp
    shuttle_test.cpp
    truth_test.cpp
    physics_test.cpp
    clock_test.cpp
    engine_test.cpp
    engine_measure_test.cpp
    engine_atr_test.cpp
    control_test.cpp
    replay_test.cpp
    stations_test.cpp
  LIBS gyrorts_sim)

# Drives the real executable (found through GYRORTS_SIM_PATH) with the project's GeoCOM client.
gyrorts_add_test(sim_integration_tests LABEL integration TIMEOUT 600
  SOURCES
    sim_client_test.cpp
    sim_fault_test.cpp
    sim_protocol_test.cpp
    sim_settings_test.cpp
    sim_stations_test.cpp
    sim_trace_test.cpp
  LIBS gyrorts_sim gyrorts_drivers gyrorts_test_http)
target_compile_definitions(sim_integration_tests PRIVATE
  GYRORTS_SIM_PATH="$<TARGET_FILE:gyrorts-sim>")
add_dependencies(sim_integration_tests gyrorts-sim)
