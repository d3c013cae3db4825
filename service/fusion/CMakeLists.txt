# service/fusion: one track per target from every station's fixes (pure logic, no I/O).
target_sources(gyrorts_service PRIVATE
  consistency.cpp
  fused_json.cpp
  fused_tracks.cpp
  setup_error_filter.cpp
  target_fusion.cpp
)
