# Each plugin is a MODULE library placed in the build's plugin folder, found at run time.
function(sinew_add_plugin name)
  add_library(sinew_plugin_${name} MODULE ${ARGN})
  target_link_libraries(sinew_plugin_${name} PRIVATE sinew_engine)
  set_target_properties(sinew_plugin_${name} PROPERTIES
    OUTPUT_NAME sinew_${name}
    LIBRARY_OUTPUT_DIRECTORY ${SINEW_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden)
endfunction()

add_subdirectory(yaml)
add_subdirectory(csv)
add_subdirectory(zajac)
add_subdirectory(sto)
add_subdirectory(plot)
add_subdirectory(urdf)
add_subdirectory(osim)
add_subdirectory(hill)
add_subdirectory(thelen2003)
add_subdirectory(millard2012)
