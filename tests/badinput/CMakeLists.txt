# tests/badinput: the bad-input suite: REST fuzz against the running service, GeoCOM garbage to the
# simulator, malformed configs, scenes and flags, and a short libFuzzer run (all integration).
gyrorts_add_test(badinput_tests LABEL integration TIMEOUT 600
  SOURCES config_family_test.cpp geocom_garbage_test.cpp rest_fuzz_test.cpp
  LIBS store_test_support gyrorts_drivers nlohmann_json::nlohmann_json)
target_compile_definitions(badinput_tests PRIVATE
  GYRORTS_PATH="$<TARGET_FILE:gyrorts>"
  GYRORTS_SIM_PATH="$<TARGET_FILE:gyrorts-sim>")
add_dependencies(badinput_tests gyrorts gyrorts-sim)

# The GeoCOM framer and parser under libFuzzer (clang++-14 and libclang-rt-14-dev from
# scripts/bootstrap) for 45 s; a crash, a sanitizer report or a failed check fails the test.
add_test(NAME badinput_geocom_libfuzzer COMMAND ${PROJECT_SOURCE_DIR}/scripts/fuzz 45)
set_tests_properties(badinput_geocom_libfuzzer PROPERTIES
  LABELS integration TIMEOUT 900 COST 100
  ENVIRONMENT "GYRORTS_FUZZ_DIR=${PROJECT_BINARY_DIR}/fuzz-badinput")
