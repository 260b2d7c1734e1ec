find_package(GTest CONFIG REQUIRED)
include(GoogleTest)

# Paths the tests need: the build's plugin folder, the shipped models, the shared
# reference data (tests that use it skip cleanly when it is absent).
set(SINEW_TEST_DEFINITIONS
  SINEW_PLUGIN_DIR="${SINEW_PLUGIN_OUTPUT_DIR}"
  SINEW_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  SINEW_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference"
  SINEW_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# sinew_add_test(name label source...)
function(sinew_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE sinew_engine GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE ${SINEW_TEST_DEFINITIONS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(engine)
add_subdirectory(layering)
add_subdirectory(plugins)
add_subdirectory(integration)
add_subdirectory(validation)
add_subdirectory(server)
add_subdirectory(e2e)
add_subdirectory(fuzz)
