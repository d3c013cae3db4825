# service/hub: the fix hub (serialise once, replay memory per station, fan-out) and the fix JSON
# forms (the nlohmann::json one and the direct writer the stream uses).
target_sources(gyrorts_service PRIVATE
  fix_hub.cpp
  fix_json.cpp
  fix_json_writer.cpp
)
