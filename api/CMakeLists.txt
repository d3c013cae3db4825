# api: Beast HTTP + WebSocket server, routes, JSON mapping, auth, OpenAPI, dashboard files.
add_library(gyrorts_api INTERFACE)
target_include_directories(gyrorts_api INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(gyrorts_api INTERFACE gyrorts_service)
