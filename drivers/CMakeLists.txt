# drivers: the instrument interface, the GeoCOM codec and client, and the simulator executable.
add_library(gyrorts_drivers INTERFACE)
target_include_directories(gyrorts_drivers INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(gyrorts_drivers INTERFACE gyrorts_geo Boost::boost Threads::Threads)
