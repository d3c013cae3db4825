# tests/store: the journal (unit) and the store against a real PostgreSQL (integration).
add_library(store_test_support STATIC test_support.cpp)
target_link_libraries(store_test_support PUBLIC gyrorts_service PRIVATE gyrorts_warnings)
target_compile_definitions(store_test_support PRIVATE GYRORTS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

gyrorts_add_test(store_journal_tests LABEL unit
  SOURCES journal_test.cpp
  LIBS store_test_support)

gyrorts_add_test(store_integration_tests LABEL integration
  SOURCES migrations_test.cpp writer_test.cpp queries_test.cpp geodetic_test.cpp
    site_records_test.cpp
  LIBS store_test_support gyrorts_app
  TIMEOUT 120)

gyrorts_add_test(store_outage_tests LABEL integration
  SOURCES outage_test.cpp
  LIBS store_test_support
  TIMEOUT 240)

add_executable(store_crash_helper crash_helper.cpp)
target_link_libraries(store_crash_helper PRIVATE store_test_support gyrorts_warnings)
gyrorts_add_test(store_crash_tests LABEL integration
  SOURCES crash_test.cpp
  LIBS store_test_support
  TIMEOUT 180)
target_compile_definitions(store_crash_tests PRIVATE
  STORE_CRASH_HELPER="$<TARGET_FILE:store_crash_helper>")
add_dependencies(store_crash_tests store_crash_helper)
