# service/mqtt: topic names, the outbox and in-flight window (pure) and the publisher (I/O).
target_sources(gyrorts_service PRIVATE
  topics.cpp
  outbox.cpp
  in_flight.cpp
  publisher.cpp
)
