# service/fusion: one track per target from every station's fixes (pure logic, no I/O).
target_sources(gyrorts_service PRIVATE
  consistency.cpp
  target_fusion.cpp
)
