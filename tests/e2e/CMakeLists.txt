# End-to-end tests of the browser front end: `sinew serve` on a free port, driven in Debian's headless
# chromium by playwright-core. tools/setup-web installs chromium and the npm packages and builds
# tools/web/dist; without them the test fails and says so (e2e.test.mjs checks before it starts), so a
# CI that forgot them cannot pass by running nothing.
find_program(SINEW_NODE node)
set(SINEW_E2E_ARTIFACTS ${CMAKE_BINARY_DIR}/test-artifacts)
set(SINEW_E2E_GEOMETRY ${PROJECT_SOURCE_DIR}/../shared/reference/geometry)

if(SINEW_NODE)
  add_test(NAME e2e.browser
    COMMAND ${CMAKE_COMMAND} -E env
      SINEW_BIN=${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/sinew
      SINEW_MODEL=${PROJECT_SOURCE_DIR}/models/delp1990/model.yaml
      SINEW_WEB_ROOT=${PROJECT_SOURCE_DIR}/tools/web/dist
      SINEW_GEOMETRY=${SINEW_E2E_GEOMETRY}
      SINEW_ARTIFACTS=${SINEW_E2E_ARTIFACTS}
      ${SINEW_NODE} --test --test-concurrency=1 --test-reporter=spec
        ${CMAKE_CURRENT_SOURCE_DIR}/e2e.test.mjs
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
else()
  add_test(NAME e2e.browser COMMAND ${CMAKE_COMMAND} -P ${CMAKE_CURRENT_SOURCE_DIR}/missing-node.cmake)
endif()
# One browser and one server; the serve binary must be built first (sinew and its plugins).
set_tests_properties(e2e.browser PROPERTIES LABELS e2e TIMEOUT 300 RUN_SERIAL TRUE)
