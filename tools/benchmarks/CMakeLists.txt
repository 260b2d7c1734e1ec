add_executable(sinew_bench geometry_bench.cpp simulation_bench.cpp analyze_bench.cpp server_bench.cpp
               model_file_bench.cpp wrap_bench.cpp params_bench.cpp ik_bench.cpp inverse_dynamics_bench.cpp
               scale_bench.cpp)
target_link_libraries(sinew_bench PRIVATE sinew_engine sinew_server sinew_osim_setup benchmark::benchmark)
target_compile_definitions(sinew_bench PRIVATE SINEW_PLUGIN_DIR="${SINEW_PLUGIN_OUTPUT_DIR}"
  SINEW_MODELS_DIR="${PROJECT_SOURCE_DIR}/models" SINEW_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  SINEW_REFERENCE_DIR="${PROJECT_SOURCE_DIR}/../shared/reference")
add_dependencies(sinew_bench sinew_plugin_yaml sinew_plugin_zajac sinew_plugin_osim sinew_plugin_thelen2003
                 sinew_plugin_millard2012)
# model_file_bench runs the sinew command.
add_dependencies(sinew_bench sinew)
