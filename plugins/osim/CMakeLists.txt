# OpenSim .osim importer and writer (docs/osim.md). tinyxml2 is used here only.
find_package(tinyxml2 CONFIG REQUIRED)
sinew_add_plugin(osim
  register.cpp
  osim_document.cpp
  osim_frames.cpp
  osim_functions.cpp
  osim_joints.cpp
  osim_muscles.cpp
  osim_writer.cpp
  osim_write_muscles.cpp
  xml_values.cpp)
target_link_libraries(sinew_plugin_osim PRIVATE tinyxml2::tinyxml2)

# OpenSim setup and marker-set files (readScaleSetup, readMarkerSetFile,
# writeScaleSet, declared in engine/scaling/scale_setup.h), for the tools.
add_library(sinew_osim_setup STATIC
  setup/setup_document.cpp
  setup/marker_set_reader.cpp
  setup/scale_setup_reader.cpp
  xml_values.cpp)
target_link_libraries(sinew_osim_setup PUBLIC sinew_engine PRIVATE tinyxml2::tinyxml2)

# readInverseKinematicsSetup, declared in engine/inverse/inverse_kinematics_setup.h,
# for the CLI and tests (the engine does not link tinyxml2).
add_library(sinew_osim_ik_setup STATIC ik_setup_reader.cpp xml_values.cpp)
target_link_libraries(sinew_osim_ik_setup PUBLIC sinew_engine PRIVATE tinyxml2::tinyxml2)
