// Contact geometry and passive force elements of an .osim file (osim_forces.cpp).
#pragma once

#include "osim_reader.h"

namespace sinew::osim {

/// ContactSphere and ContactHalfSpace of the ContactGeometrySet into
/// ModelSpec::contactGeometry; any other geometry is listed as not imported.
void readContactGeometry(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames,
                         ModelSpec& spec);

/// PointOnLineConstraints of the ConstraintSet (readConstraints leaves them here).
void readPointOnLineConstraints(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames,
                                ModelSpec& spec);

/// One ForceSet element of a kind in spec/force_element_spec.h, into
/// ModelSpec::forceElements (a disabled one is listed as not imported). False
/// for any other kind, which the caller lists as not imported.
bool readForceElement(Context& ctx, const XMLElement* e, Layout layout, const FrameResolver* frames, ModelSpec& spec);

}  // namespace sinew::osim
