# drivers/geocom: GeoCOM codec, return codes, typed RPCs and the Asio client (part of gyrorts_drivers).
target_sources(gyrorts_drivers PRIVATE
  codec.cpp
  errc.cpp
  rpc.cpp
  rpc_com.cpp
  device_config.cpp
  rpc_tmc.cpp
  rpc_aut.cpp
  rpc_bap_mot.cpp
  rpc_vendor.cpp
  transaction.cpp
  trace_format.cpp
  trace_writer.cpp
  link.cpp
  client.cpp
  geocom_instrument.cpp
)
