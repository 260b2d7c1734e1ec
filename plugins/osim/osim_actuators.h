// Non-muscle actuators and prescribed controls of an .osim file (osim_actuators.cpp).
#pragma once

#include "xml_values.h"

namespace sinew::osim {

/// If `e` (an element of the ForceSet) is a CoordinateActuator, PointActuator
/// or TorqueActuator: reads it into spec.actuators (or lists it as not imported
/// when it applies no force) and returns true; otherwise false.
bool readActuator(Context& ctx, const XMLElement* e, ModelSpec& spec);

/// The ControllerSet: each enabled PrescribedController's functions become
/// spec.controls of the muscles and actuators it names (after readForces);
/// other controllers are listed as not imported.
void readControllers(Context& ctx, const XMLElement* model, ModelSpec& spec);

}  // namespace sinew::osim
