# tests/analysis: Tables 2-4, passes, SVG plots (unit) and `gyrorts report` on PostgreSQL (integration).
gyrorts_add_test(analysis_unit_tests LABEL unit
  SOURCES track_analysis_test.cpp passes_test.cpp svg_test.cpp availability_test.cpp
  LIBS gyrorts_service)

gyrorts_add_test(analysis_integration_tests LABEL integration TIMEOUT 180
  SOURCES report_command_test.cpp
  LIBS store_test_support)
target_compile_definitions(analysis_integration_tests PRIVATE
  GYRORTS_EXECUTABLE="$<TARGET_FILE:gyrorts>")
add_dependencies(analysis_integration_tests gyrorts)

gyrorts_add_test(analysis_api_tests LABEL unit
  SOURCES api_analysis_test.cpp
  LIBS gyrorts_api_test_support)
