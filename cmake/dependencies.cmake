# dependencies.cmake: every third-party library, found from Debian 12 packages (nothing is downloaded).
find_package(Threads REQUIRED)
find_package(Boost 1.81 REQUIRED)
# Asio and Beast by their separate compilation: every file declares what drivers/boost_sources.cpp
# defines once, instead of compiling Asio's and Beast's non-template code itself. The definitions
# are global so that no file of the build sees the header-only form (one definition of each).
add_compile_definitions(BOOST_ASIO_NO_DEPRECATED BOOST_ASIO_SEPARATE_COMPILATION
                        BOOST_BEAST_SEPARATE_COMPILATION)
add_library(gyrorts_boost STATIC ${PROJECT_SOURCE_DIR}/drivers/boost_sources.cpp)
target_link_libraries(gyrorts_boost PUBLIC Boost::boost Threads::Threads)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PROJ REQUIRED IMPORTED_TARGET proj>=9.1)
pkg_check_modules(PQXX REQUIRED IMPORTED_TARGET libpqxx>=6.4)
# The MQTT client (docs/mqtt.md says why libmosquitto): Debian libmosquitto-dev.
pkg_check_modules(libmosquitto REQUIRED IMPORTED_TARGET libmosquitto>=2.0)
if(GYRORTS_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(GYRORTS_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
