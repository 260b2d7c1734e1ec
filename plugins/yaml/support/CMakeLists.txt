# The YAML support shared by Sinew's YAML readers (the model format in
# plugins/yaml, surgery plans in ../surgery_plan_reader.cpp): the compact
# document and its guards against hostile input, typed values with file:line,
# key checking, numbers and units. Static: each user holds its own copy, and
# only the yaml plugin and the plan reader link yaml-cpp.
add_library(sinew_yaml_support STATIC yaml_document.cpp yaml_values.cpp numbers.cpp units.cpp)
target_include_directories(sinew_yaml_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sinew_yaml_support PUBLIC sinew_engine yaml-cpp)
# Kept out of the yaml plugin's exported symbols, as the plugin's own code is.
set_target_properties(sinew_yaml_support PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
