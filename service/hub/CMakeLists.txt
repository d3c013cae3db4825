# service/hub: the fix hub (serialise once, ring per station, fan-out) and the fix JSON forms.
target_sources(gyrorts_service PRIVATE
  fix_hub.cpp
  fix_json.cpp
)
