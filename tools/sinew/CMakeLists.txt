add_executable(sinew main.cpp common.cpp info.cpp sweep.cpp sensitivity.cpp surgery.cpp convert.cpp simulate.cpp analyze.cpp serve.cpp)
target_link_libraries(sinew PRIVATE sinew_engine sinew_server CLI11::CLI11)
target_compile_definitions(sinew PRIVATE SINEW_VERSION="${PROJECT_VERSION}"
  SINEW_WEB_ROOT="${PROJECT_SOURCE_DIR}/tools/web/dist")
set_target_properties(sinew PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
# The command finds its plugins at run time; build them with it.
foreach(plugin yaml csv zajac sto plot urdf osim thelen2003 millard2012)
  if(TARGET sinew_plugin_${plugin})
    add_dependencies(sinew sinew_plugin_${plugin})
  endif()
endforeach()
