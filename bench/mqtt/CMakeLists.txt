# bench/mqtt: gyrorts-mqtt-bench, stations x rate through the MQTT publisher and a real Mosquitto.
add_executable(gyrorts-mqtt-bench mqtt_bench.cpp)
target_link_libraries(gyrorts-mqtt-bench PRIVATE gyrorts_service PkgConfig::libmosquitto
                                                 gyrorts_warnings)
