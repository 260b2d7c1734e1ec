# libFuzzer targets, one per reader (fuzz/README.md); built with
# -DSINEW_BUILD_FUZZERS=ON by clang, run by tools/fuzz. Every library of the
# build is instrumented (top-level CMakeLists.txt); these executables also
# link libFuzzer's driver. The plugins are loaded from the build's plugin folder.
add_library(sinew_fuzz_support STATIC fuzz_support.cpp)
# The plan reader (surgery_plan target) is a library of its own, outside the engine.
target_link_libraries(sinew_fuzz_support PUBLIC sinew_engine sinew_surgery_plan_reader)
target_compile_definitions(sinew_fuzz_support PUBLIC
  SINEW_FUZZ_PLUGIN_DIR="${SINEW_PLUGIN_OUTPUT_DIR}"
  SINEW_FUZZ_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  SINEW_FUZZ_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")
add_library(sinew_fuzz_support_server STATIC fuzz_support.cpp)
target_link_libraries(sinew_fuzz_support_server PUBLIC sinew_engine sinew_server)
target_compile_definitions(sinew_fuzz_support_server PUBLIC SINEW_FUZZ_SERVER
  SINEW_FUZZ_PLUGIN_DIR="${SINEW_PLUGIN_OUTPUT_DIR}"
  SINEW_FUZZ_MODELS_DIR="${PROJECT_SOURCE_DIR}/models"
  SINEW_FUZZ_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")

# The plugins every target may load (models name their muscle models).
set(SINEW_FUZZ_PLUGINS sinew_plugin_yaml sinew_plugin_osim sinew_plugin_urdf sinew_plugin_zajac
    sinew_plugin_hill sinew_plugin_thelen2003 sinew_plugin_millard2012)

# sinew_add_fuzzer(name source support-library)
function(sinew_add_fuzzer name source support)
  add_executable(fuzz_${name} ${source} fuzz_main.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${support})
  target_compile_definitions(fuzz_${name} PRIVATE SINEW_FUZZ_TARGET_NAME=${name})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  foreach(plugin ${SINEW_FUZZ_PLUGINS})
    if(TARGET ${plugin})
      add_dependencies(fuzz_${name} ${plugin})
    endif()
  endforeach()
endfunction()

sinew_add_fuzzer(yaml_model yaml_model_fuzzer.cpp sinew_fuzz_support)
sinew_add_fuzzer(surgery_plan surgery_plan_fuzzer.cpp sinew_fuzz_support)
sinew_add_fuzzer(osim osim_fuzzer.cpp sinew_fuzz_support)
sinew_add_fuzzer(urdf urdf_fuzzer.cpp sinew_fuzz_support)
sinew_add_fuzzer(motion motion_fuzzer.cpp sinew_fuzz_support)
sinew_add_fuzzer(server_json server_json_fuzzer.cpp sinew_fuzz_support_server)
