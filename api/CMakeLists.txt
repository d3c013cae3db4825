# api: Beast HTTP + WebSocket server, routes, JSON mapping, auth, OpenAPI, dashboard files.

# The OpenAPI document is compiled in from api/openapi.json.
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json GYRORTS_OPENAPI_JSON)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
             ${CMAKE_CURRENT_SOURCE_DIR}/openapi.json)
configure_file(openapi_document.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp @ONLY)

add_library(gyrorts_api STATIC
  analysis_handlers.cpp
  auth.cpp
  calibration_handlers.cpp
  data_handlers.cpp
  error_mapping.cpp
  http_connection.cpp
  metrics.cpp
  request_target.cpp
  routes.cpp
  server.cpp
  static_files.cpp
  station_handlers.cpp
  stream_connection.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp
)
# The document is one raw string literal, longer than the 65 536 characters the standard asks every
# compiler to support (GCC and Clang take any length).
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cpp PROPERTIES
                            COMPILE_OPTIONS -Wno-overlength-strings)
gyrorts_layer_headers(gyrorts_api api)
target_link_libraries(gyrorts_api PUBLIC gyrorts_service PRIVATE gyrorts_warnings)
