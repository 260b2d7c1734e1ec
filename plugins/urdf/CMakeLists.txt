# URDF skeletons through urdfdom (docs/urdf.md). urdfdom has no version file:
# find it without one (SIMBODY-NOTES.md). The first pass (urdf_document.cpp)
# reads the XML with tinyxml2, which bounds the nesting depth and gives the
# line numbers of elements for messages; urdfdom then reads it with TinyXML.
find_package(urdfdom REQUIRED)
find_package(tinyxml2 CONFIG REQUIRED)
sinew_add_plugin(urdf
  register.cpp
  urdf_document.cpp
  urdf_console.cpp
  urdf_frames.cpp
  urdf_reader.cpp)
target_link_libraries(sinew_plugin_urdf PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2)
