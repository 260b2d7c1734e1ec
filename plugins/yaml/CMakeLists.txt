# Sinew's YAML formats over one support library (support/): the native model
# format (docs/model-format.md) as a plugin, and surgery plans
# (docs/surgery-plans.md) as a library that the tools and tests link.
add_subdirectory(support)

sinew_add_plugin(yaml
  register.cpp
  yaml_model_reader.cpp
  yaml_force_elements.cpp
  yaml_model_writer.cpp
  yaml_actuators.cpp
  file_units.cpp)
target_link_libraries(sinew_plugin_yaml PRIVATE sinew_yaml_support)

# readSurgeryPlan and readSurgeryPlanText, declared in engine/surgery/surgery.h.
add_library(sinew_surgery_plan_reader STATIC surgery_plan_reader.cpp)
target_link_libraries(sinew_surgery_plan_reader PUBLIC sinew_engine PRIVATE sinew_yaml_support)

# readScalePlan, declared in engine/scaling/scale_setup.h (docs/scale.md).
add_library(sinew_scale_plan_reader STATIC scale_plan_reader.cpp)
target_link_libraries(sinew_scale_plan_reader PUBLIC sinew_engine PRIVATE sinew_yaml_support)
