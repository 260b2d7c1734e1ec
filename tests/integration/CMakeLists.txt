sinew_add_test(delp1990_model_test integration delp1990_model_test.cpp ../support/moment_arm_check.cpp ../support/plugins.cpp)
add_dependencies(delp1990_model_test sinew_plugin_yaml)
sinew_add_test(cli_test integration cli_test.cpp)
add_dependencies(cli_test sinew)
