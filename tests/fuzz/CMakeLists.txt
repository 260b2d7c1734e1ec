# The fuzz targets' regression inputs replayed in the ordinary build (fuzz/README.md):
# the targets' own sources, without libFuzzer.
set(SINEW_FUZZ_DIR ${PROJECT_SOURCE_DIR}/fuzz)
sinew_add_test(fuzz_replay_test regression fuzz_replay_test.cpp
  ${SINEW_FUZZ_DIR}/fuzz_support.cpp
  ${SINEW_FUZZ_DIR}/yaml_model_fuzzer.cpp
  ${SINEW_FUZZ_DIR}/surgery_plan_fuzzer.cpp
  ${SINEW_FUZZ_DIR}/osim_fuzzer.cpp
  ${SINEW_FUZZ_DIR}/urdf_fuzzer.cpp
  ${SINEW_FUZZ_DIR}/motion_fuzzer.cpp
  ${SINEW_FUZZ_DIR}/server_json_fuzzer.cpp)
target_link_libraries(fuzz_replay_test PRIVATE sinew_server)
target_include_directories(fuzz_replay_test PRIVATE ${SINEW_FUZZ_DIR})
target_compile_definitions(fuzz_replay_test PRIVATE SINEW_FUZZ_SERVER
  SINEW_FUZZ_SOURCE_DIR="${SINEW_FUZZ_DIR}"
  SINEW_FUZZ_PLUGIN_DIR="${SINEW_PLUGIN_OUTPUT_DIR}"
  SINEW_FUZZ_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  SINEW_FUZZ_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")
add_dependencies(fuzz_replay_test sinew_plugin_yaml sinew_plugin_osim sinew_plugin_zajac)
foreach(plugin sinew_plugin_urdf sinew_plugin_thelen2003 sinew_plugin_millard2012)
  if(TARGET ${plugin})
    add_dependencies(fuzz_replay_test ${plugin})
  endif()
endforeach()
