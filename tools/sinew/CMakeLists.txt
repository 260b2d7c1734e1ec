add_executable(sinew main.cpp common.cpp info.cpp sweep.cpp)
target_link_libraries(sinew PRIVATE sinew_engine CLI11::CLI11)
target_compile_definitions(sinew PRIVATE SINEW_VERSION="${PROJECT_VERSION}")
set_target_properties(sinew PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
# The command finds its plugins at run time; build them with it.
add_dependencies(sinew sinew_plugin_csv)
if(TARGET sinew_plugin_yaml)
  add_dependencies(sinew sinew_plugin_yaml)
endif()
