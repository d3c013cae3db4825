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
  LIBS gyrorts_sim)
