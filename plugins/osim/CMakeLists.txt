# OpenSim .osim importer and writer (docs/osim.md). tinyxml2 is used here only.
find_package(tinyxml2 CONFIG REQUIRED)
sinew_add_plugin(osim
  register.cpp
  osim_actuators.cpp
  osim_document.cpp
  osim_forces.cpp
  osim_frames.cpp
  osim_functions.cpp
  osim_joints.cpp
  osim_muscles.cpp
  osim_writer.cpp
  osim_write_actuators.cpp
  osim_write_muscles.cpp
  osim_write_forces.cpp
  xml_values.cpp)
target_link_libraries(sinew_plugin_osim PRIVATE tinyxml2::tinyxml2)

# The readers (and the ScaleSet writer) of OpenSim setup files the command
# line calls directly, declared in engine headers: readExternalLoads
# (engine/motion/external_loads.h), readInverseDynamicsSetup
# (engine/inverse/inverse_dynamics.h), readInverseKinematicsSetup
# (engine/inverse/inverse_kinematics_setup.h), readScaleSetup, readMarkerSetFile,
# writeScaleSet (engine/scaling/scale_setup.h); the engine does not link tinyxml2.
add_library(sinew_osim_setup STATIC
  setup/setup_document.cpp
  setup/external_loads_reader.cpp
  setup/inverse_dynamics_setup_reader.cpp
  setup/marker_set_reader.cpp
  setup/scale_setup_reader.cpp
  ik_setup_reader.cpp
  xml_values.cpp)
target_include_directories(sinew_osim_setup PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinew_osim_setup PUBLIC sinew_engine PRIVATE tinyxml2::tinyxml2)
