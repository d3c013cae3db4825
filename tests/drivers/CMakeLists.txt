# tests/drivers: GeoCOM codec, typed RPCs, client over loopback, instrument, fuzz smoke run.
gyrorts_add_test(geocom_tests LABEL unit
  SOURCES codec_test.cpp errc_test.cpp rpc_test.cpp client_test.cpp time_mapper_test.cpp
    geocom_instrument_test.cpp
  LIBS gyrorts_drivers)
