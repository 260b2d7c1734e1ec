# The native model format: docs/model-format.md.
sinew_add_plugin(yaml
  register.cpp
  yaml_model_reader.cpp
  yaml_model_writer.cpp
  yaml_values.cpp
  yaml_document.cpp
  file_units.cpp
  numbers.cpp)
target_link_libraries(sinew_plugin_yaml PRIVATE yaml-cpp)
