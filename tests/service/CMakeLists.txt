# tests/service: unit tests of the station state machine and the configuration.
gyrorts_add_test(service_unit_tests LABEL unit
  SOURCES state_machine_test.cpp config_test.cpp poll_grid_test.cpp node_manager_test.cpp
          automatic_mode_test.cpp search_plan_test.cpp face_test.cpp list_diff_test.cpp
          start_rule_test.cpp fusion_test.cpp gyro_calibration_test.cpp orientation_choice_test.cpp
          setup_error_filter_test.cpp
  LIBS gyrorts_service)

# The real station over a scripted instrument (no sockets, no simulator process).
gyrorts_add_test(station_tests LABEL unit
  SOURCES station_test.cpp station_table_test.cpp station_calibration_test.cpp station_rig.cpp
          station_resetup_test.cpp
          scripted_instrument.cpp
  LIBS gyrorts_service)
