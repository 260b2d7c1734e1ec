sinew_add_test(yaml_model_test unit yaml_model_test.cpp)
# The test loads the plugin at run time, so it must be built first.
add_dependencies(yaml_model_test sinew_plugin_yaml)
