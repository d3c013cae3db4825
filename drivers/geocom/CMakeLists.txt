# drivers/geocom: GeoCOM codec, return codes, typed RPCs and the Asio client (part of gyrorts_drivers).
target_sources(gyrorts_drivers PRIVATE
  codec.cpp
  errc.cpp
  rpc.cpp
)
