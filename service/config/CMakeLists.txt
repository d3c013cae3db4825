# service/config: the JSON configuration, validated at start.
target_sources(gyrorts_service PRIVATE config.cpp)
