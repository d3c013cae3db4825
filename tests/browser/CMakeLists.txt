# tests/browser: the dashboard in headless Chromium (playwright-core, label browser), its stream
# logic against a fake WebSocket, its model's fused tracks and its command table against the state
# machine (node, label unit).
find_program(GYRORTS_NODE node)
if(NOT GYRORTS_NODE)
  # Registered all the same, so that a machine without Node.js fails the test instead of skipping.
  set(GYRORTS_NODE node)
endif()

add_test(NAME dashboard_browser
  COMMAND ${GYRORTS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_test.mjs
          --gyrorts $<TARGET_FILE:gyrorts> --sim $<TARGET_FILE:gyrorts-sim>
          --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dashboard_browser PROPERTIES LABELS browser TIMEOUT 300)

add_test(NAME dashboard_face_browser
  COMMAND ${GYRORTS_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/face_test.mjs
          --gyrorts $<TARGET_FILE:gyrorts> --sim $<TARGET_FILE:gyrorts-sim>
          --source ${PROJECT_SOURCE_DIR} --out ${CMAKE_CURRENT_BINARY_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dashboard_face_browser PROPERTIES LABELS browser TIMEOUT 180)

add_test(NAME dashboard_commands_table
  COMMAND ${GYRORTS_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/commands_table_test.mjs
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dashboard_commands_table PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "GYRORTS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

add_test(NAME dashboard_stream
  COMMAND ${GYRORTS_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/stream_test.mjs
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dashboard_stream PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "GYRORTS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")

add_test(NAME dashboard_model
  COMMAND ${GYRORTS_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/model_test.mjs
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(dashboard_model PROPERTIES LABELS unit TIMEOUT 60
  ENVIRONMENT "GYRORTS_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
