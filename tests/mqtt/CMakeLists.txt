# tests/mqtt: the MQTT output. Unit: URLs, backoff, outbox, in-flight window, topics, the config
# keys and the metrics (no sockets). Integration: the publisher and `gyrorts serve` against a real
# Mosquitto broker on a free loopback port, observed with mosquitto_sub.
gyrorts_add_test(mqtt_unit_tests LABEL unit
  SOURCES broker_url_test.cpp backoff_test.cpp outbox_test.cpp in_flight_test.cpp topics_test.cpp
    mqtt_config_test.cpp
  LIBS gyrorts_api gyrorts_service)

gyrorts_add_test(mqtt_publisher_tests LABEL integration TIMEOUT 180
  SOURCES publisher_broker_test.cpp
  LIBS gyrorts_service)

# Through gyrorts serve and gyrorts-sim (e2e_add_test of tests/e2e: the programs' paths).
e2e_add_test(mqtt_serve_tests TIMEOUT 400 SOURCES serve_broker_test.cpp)
