// The checks of ModelSpec::actuators and ModelSpec::controls (part of validateModelSpec).
#pragma once

#include "spec/model_error.h"
#include "spec/model_spec.h"

namespace sinew {

/// Adds a problem, at the element's location, for: an unnamed actuator or one
/// whose name another actuator or a muscle has; an unknown coordinate or body;
/// an optimal force that is not finite and > 0; min_control > max_control (or
/// either NaN); a zero or non-finite direction or axis; a point that is not
/// finite; a control for a name that is neither muscle nor actuator, or given
/// twice, or whose function is malformed.
void validateActuators(const ModelSpec& spec, DiagnosticList& out);

}  // namespace sinew
