# The command line's pose grammar (--vary, --set) over the engine's typed
# PoseGridBuilder: its own library, for the commands and their tests.
add_library(sinew_pose_grid_args STATIC pose_grid_args.cpp)
target_link_libraries(sinew_pose_grid_args PUBLIC sinew_engine)
target_include_directories(sinew_pose_grid_args PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# The subcommands as a library, so that tests can build the command line in
# process (tests/integration/cli_options_test.cpp walks every option).
add_library(sinew_commands STATIC common.cpp commands.cpp info.cpp sweep.cpp sensitivity.cpp surgery.cpp
  convert.cpp simulate.cpp analyze.cpp ik.cpp id.cpp serve.cpp motion_poses.cpp scale.cpp)
target_link_libraries(sinew_commands PUBLIC sinew_engine sinew_server sinew_pose_grid_args CLI11::CLI11
  sinew_osim_setup sinew_scale_plan_reader)
target_include_directories(sinew_commands PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(sinew_commands PRIVATE SINEW_WEB_ROOT="${PROJECT_SOURCE_DIR}/tools/web/dist")
add_executable(sinew main.cpp)
target_link_libraries(sinew PRIVATE sinew_commands)
target_compile_definitions(sinew PRIVATE SINEW_VERSION="${PROJECT_VERSION}")
set_target_properties(sinew PROPERTIES BUILD_RPATH "$ORIGIN/../lib")
# The command finds its plugins at run time; build them with it.
foreach(plugin yaml csv zajac sto plot urdf osim thelen2003 millard2012)
  if(TARGET sinew_plugin_${plugin})
    add_dependencies(sinew sinew_plugin_${plugin})
  endif()
endforeach()
