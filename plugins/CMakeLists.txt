# Each plugin is a MODULE library placed in the build's plugin folder, found at run time.
function(sinew_add_plugin name)
  add_library(sinew_plugin_${name} MODULE ${ARGN})
  target_link_libraries(sinew_plugin_${name} PRIVATE sinew_engine)
  set_target_properties(sinew_plugin_${name} PROPERTIES
    OUTPUT_NAME sinew_${name}
    LIBRARY_OUTPUT_DIRECTORY ${SINEW_PLUGIN_OUTPUT_DIR}
    CXX_VISIBILITY_PRESET hidden)
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/yaml/CMakeLists.txt)
  add_subdirectory(yaml)
endif()
add_subdirectory(csv)
