sinew_add_test(yaml_model_test unit yaml_model_test.cpp)
# The test loads the plugin at run time, so it must be built first.
add_dependencies(yaml_model_test sinew_plugin_yaml)
# The YAML support library both readers share, and the plan reader over it.
sinew_add_test(yaml_support_test unit yaml_support_test.cpp)
target_link_libraries(yaml_support_test PRIVATE sinew_yaml_support sinew_surgery_plan_reader)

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
sinew_add_test(osim_model_test unit osim_model_test.cpp ../support/plugins.cpp ../support/command.cpp
               ../support/moment_arm_check.cpp)
add_dependencies(osim_model_test sinew_plugin_osim sinew_plugin_yaml)
sinew_add_test(thelen2003_test unit thelen2003_test.cpp ../support/plugins.cpp
               ${PROJECT_SOURCE_DIR}/plugins/thelen2003/thelen2003_muscle.cpp
               ${PROJECT_SOURCE_DIR}/plugins/thelen2003/thelen2003_dynamics.cpp)
target_link_libraries(thelen2003_test PRIVATE sinew_hill)
target_include_directories(thelen2003_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/thelen2003)
add_dependencies(thelen2003_test sinew_plugin_thelen2003 sinew_plugin_osim)
sinew_add_test(thelen2003_dynamics_test unit thelen2003_dynamics_test.cpp ../support/plugins.cpp ../support/pulley.cpp
               ${PROJECT_SOURCE_DIR}/plugins/thelen2003/thelen2003_muscle.cpp
               ${PROJECT_SOURCE_DIR}/plugins/thelen2003/thelen2003_dynamics.cpp)
target_link_libraries(thelen2003_dynamics_test PRIVATE sinew_hill)
target_include_directories(thelen2003_dynamics_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/thelen2003)
add_dependencies(thelen2003_dynamics_test sinew_plugin_thelen2003 sinew_plugin_osim)
sinew_add_test(millard2012_test unit millard2012_test.cpp ../support/plugins.cpp
               ${PROJECT_SOURCE_DIR}/plugins/millard2012/millard2012_muscle.cpp
               ${PROJECT_SOURCE_DIR}/plugins/millard2012/millard2012_dynamics.cpp
               ${PROJECT_SOURCE_DIR}/plugins/millard2012/quintic_bezier_curve.cpp)
target_link_libraries(millard2012_test PRIVATE sinew_hill)
target_include_directories(millard2012_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/millard2012)
add_dependencies(millard2012_test sinew_plugin_millard2012 sinew_plugin_osim)
sinew_add_test(yaml_wrap_test unit yaml_wrap_test.cpp ../support/plugins.cpp ../support/command.cpp)
add_dependencies(yaml_wrap_test sinew_plugin_yaml)
sinew_add_test(osim_wrap_test unit osim_wrap_test.cpp ../support/plugins.cpp ../support/moment_arm_check.cpp)
add_dependencies(osim_wrap_test sinew_plugin_osim sinew_plugin_thelen2003)
# Units: the writers show a table's radians in degrees (csv, sto, plot).
if(TARGET sinew_plugin_sto AND TARGET sinew_plugin_plot)
  sinew_add_test(writer_units_test unit writer_units_test.cpp ../support/plugins.cpp)
  add_dependencies(writer_units_test sinew_plugin_csv sinew_plugin_sto sinew_plugin_plot)
endif()
if(TARGET sinew_plugin_urdf)
  sinew_add_test(reader_diagnostics_test unit reader_diagnostics_test.cpp ../support/plugins.cpp ../support/command.cpp)
  add_dependencies(reader_diagnostics_test sinew_plugin_osim sinew_plugin_urdf sinew_plugin_yaml)
endif()
# The .osim writer: write -> read back with the importer, element paths against OpenSim's 4.x files.
sinew_add_test(osim_writer_test unit osim_writer_test.cpp ../support/plugins.cpp)
add_dependencies(osim_writer_test sinew_plugin_osim sinew_plugin_yaml sinew_plugin_zajac sinew_plugin_millard2012
                 sinew_plugin_thelen2003)
if(TARGET sinew_plugin_urdf)
  add_dependencies(osim_writer_test sinew_plugin_urdf)
endif()
sinew_add_test(osim_setup_test unit osim_setup_test.cpp ../support/plugins.cpp ../support/command.cpp)
target_link_libraries(osim_setup_test PRIVATE sinew_osim_setup)
add_dependencies(osim_setup_test sinew_plugin_osim sinew_plugin_yaml sinew)
sinew_add_test(osim_scale_setup_test unit osim_scale_setup_test.cpp ../support/command.cpp)
target_link_libraries(osim_scale_setup_test PRIVATE sinew_osim_setup)
# What OpenSim accepts, accepted with a warning (docs/osim.md): fixtures written in the test.
sinew_add_test(osim_accepted_test unit osim_accepted_test.cpp ../support/plugins.cpp ../support/command.cpp)
add_dependencies(osim_accepted_test sinew_plugin_osim sinew_plugin_thelen2003 sinew_plugin_millard2012 sinew_plugin_zajac)
sinew_add_test(millard2012_dynamics_test unit millard2012_dynamics_test.cpp ../support/plugins.cpp ../support/pulley.cpp
               ../support/command.cpp
               ${PROJECT_SOURCE_DIR}/plugins/millard2012/millard2012_muscle.cpp
               ${PROJECT_SOURCE_DIR}/plugins/millard2012/millard2012_dynamics.cpp
               ${PROJECT_SOURCE_DIR}/plugins/millard2012/quintic_bezier_curve.cpp)
target_link_libraries(millard2012_dynamics_test PRIVATE sinew_hill)
target_include_directories(millard2012_dynamics_test PRIVATE ${PROJECT_SOURCE_DIR}/plugins/millard2012)
add_dependencies(millard2012_dynamics_test sinew_plugin_millard2012 sinew_plugin_osim)
# Contact geometry and force elements from .osim and in the native format (plugins/osim/osim_forces.cpp).
sinew_add_test(osim_forces_test unit osim_forces_test.cpp ../support/plugins.cpp ../support/command.cpp)
add_dependencies(osim_forces_test sinew_plugin_osim sinew_plugin_yaml sinew_plugin_zajac)
