sinew_add_test(yaml_model_test unit yaml_model_test.cpp)
# The test loads the plugin at run time, so it must be built first.
add_dependencies(yaml_model_test sinew_plugin_yaml)

# The sto and plot writers (plugins/sto, plugins/plot), loaded at run time; only
# when their plugin targets exist (plugins/CMakeLists.txt adds their folders).
if(TARGET sinew_plugin_sto)
  sinew_add_test(sto_writer_test unit sto_writer_test.cpp ../support/plugins.cpp)
  add_dependencies(sto_writer_test sinew_plugin_sto)
endif()
if(TARGET sinew_plugin_plot)
  sinew_add_test(plot_writer_test unit plot_writer_test.cpp ../support/plugins.cpp)
  add_dependencies(plot_writer_test sinew_plugin_plot)
endif()
sinew_add_test(zajac_test unit zajac_test.cpp ../support/plugins.cpp)
add_dependencies(zajac_test sinew_plugin_zajac sinew_plugin_yaml)

# The URDF importer (plugins/urdf); the kinematics test computes its own chain
# with urdfdom and Eigen.
if(TARGET sinew_plugin_urdf)
  find_package(urdfdom REQUIRED)
  sinew_add_test(urdf_kinematics_test validation urdf_kinematics_test.cpp ../support/plugins.cpp
                 ../support/command.cpp ../support/urdf_files.cpp ../support/moment_arm_check.cpp)
  target_link_libraries(urdf_kinematics_test PRIVATE urdfdom::urdfdom_model Eigen3::Eigen)
  add_dependencies(urdf_kinematics_test sinew_plugin_urdf sinew_plugin_yaml)
endif()
if(TARGET sinew_plugin_urdf)
  sinew_add_test(urdf_importer_test unit urdf_importer_test.cpp ../support/plugins.cpp ../support/command.cpp
                 ../support/urdf_files.cpp)
  add_dependencies(urdf_importer_test sinew_plugin_urdf)
endif()
