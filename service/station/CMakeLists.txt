# service/station: the station state machine, the station runner and automatic mode, the node manager.
target_sources(gyrorts_service PRIVATE
  state_machine.cpp
  automatic_mode.cpp
  orientation_choice.cpp
  search_plan.cpp
  capabilities.cpp
  validation.cpp
  face.cpp
  station.cpp
  station_setup_jobs.cpp
  station_tracking.cpp
  station_face.cpp
  station_calibration.cpp
  gyro_constants.cpp
  poll_grid.cpp
  node_manager.cpp
  instrument_factory.cpp
)
