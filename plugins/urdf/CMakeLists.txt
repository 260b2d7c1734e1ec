# URDF skeletons through urdfdom (docs/urdf.md). urdfdom has no version file:
# find it without one (SIMBODY-NOTES.md). Its XML library, TinyXML, comes with it
# and gives the line numbers of elements for messages.
find_package(urdfdom REQUIRED)
sinew_add_plugin(urdf
  register.cpp
  urdf_document.cpp
  urdf_console.cpp
  urdf_frames.cpp
  urdf_reader.cpp)
target_link_libraries(sinew_plugin_urdf PRIVATE urdfdom::urdfdom_model Eigen3::Eigen)
