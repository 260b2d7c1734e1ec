// The model format's `actuators:` and `controls:` lists (docs/model-format.md,
// "Actuators"), read into ModelSpec::actuators and ModelSpec::controls.
#pragma once

#include <cstddef>

#include "spec/model_spec.h"
#include "yaml_values.h"

namespace sinew::yamlmodel {

/// One item of `actuators:` (list index `index`, for messages).
ActuatorSpec readActuator(yaml::Problems& problems, const yaml::Value& v, size_t index);
/// One item of `controls:`: {target, function} (a function of time in seconds).
ControlSpec readControl(yaml::Problems& problems, const yaml::Value& v, size_t index, double angleFactor);

}  // namespace sinew::yamlmodel
