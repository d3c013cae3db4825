# drivers/mqtt: the broker URL, the reconnection backoff and the libmosquitto connection driven
# from Asio (part of gyrorts_drivers).
target_sources(gyrorts_drivers PRIVATE
  broker_url.cpp
  connection.cpp
)
target_link_libraries(gyrorts_drivers PRIVATE PkgConfig::libmosquitto)
