# drivers: the instrument interface, the GeoCOM codec and client, the MQTT connection, and the
# simulator executable.
add_library(gyrorts_drivers STATIC instrument.cpp instrument_error.cpp json/field_reader.cpp
  json/site.cpp)
gyrorts_layer_headers(gyrorts_drivers drivers)
target_link_libraries(gyrorts_drivers PUBLIC gyrorts_geo gyrorts_boost nlohmann_json::nlohmann_json
  PRIVATE gyrorts_warnings)

# Each subfolder appends its sources to gyrorts_drivers (geocom), adds its own libraries (cli:
# the shared command-line parser and the build's version) or its own executable (sim).
foreach(sub cli geocom mqtt sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
