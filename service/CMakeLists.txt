# service: station state machine, automatic mode, node manager, fix hub, store, config, CLI, main.
add_library(gyrorts_service STATIC
  cli/geo_command.cpp
  cli/geocom_command.cpp
)
target_include_directories(gyrorts_service PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gyrorts_service
  PUBLIC gyrorts_geo gyrorts_drivers gyrorts_cli nlohmann_json::nlohmann_json PkgConfig::PQXX
  PRIVATE gyrorts_warnings)

# Each subfolder appends its sources to gyrorts_service with target_sources().
foreach(sub station store config hub analysis)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# The executable holds the command table and the commands that need the api (serve).
add_executable(gyrorts
  main.cpp
  cli/commands.cpp
  cli/serve_command.cpp
  cli/version_command.cpp
  ${PROJECT_SOURCE_DIR}/api/service_backend.cpp
)
target_compile_definitions(gyrorts PRIVATE
  GYRORTS_DEFAULT_DASHBOARD_DIR="${PROJECT_SOURCE_DIR}/api/dashboard")
target_link_libraries(gyrorts PRIVATE gyrorts_service gyrorts_api gyrorts_version gyrorts_warnings)
