find_package(nlohmann_json 3 REQUIRED)
sinew_add_test(delp1990_reference_test validation delp1990_reference_test.cpp ../support/plugins.cpp)
target_link_libraries(delp1990_reference_test PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json)
add_dependencies(delp1990_reference_test sinew_plugin_yaml)
