# service: station state machine, automatic mode, node manager, fix hub, MQTT output, store, config,
# analysis, records, fusion.
add_library(gyrorts_service STATIC)
gyrorts_layer_headers(gyrorts_service service)
target_link_libraries(gyrorts_service
  PUBLIC gyrorts_geo gyrorts_drivers nlohmann_json::nlohmann_json PkgConfig::PQXX
  PRIVATE gyrorts_warnings)

# Each subfolder appends its sources to gyrorts_service with target_sources().
foreach(sub station store config hub mqtt analysis records fusion)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
