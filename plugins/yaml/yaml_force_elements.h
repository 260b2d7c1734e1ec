// Contact geometry and force elements in the model format (docs/model-format.md,
// "Contact and force elements"): reading, and the scales both halves share.
#pragma once

#include "file_units.h"
#include "yaml_values.h"

namespace sinew::yamlmodel {

/// One item of `contact_geometry`.
ContactGeometrySpec readContactGeometry(yaml::Problems& problems, const yaml::Value& v, size_t index,
                                        double angleFactor);
/// One item of `force_elements`; `spec` gives the coordinates' motion (a
/// coordinate limit's numbers are angles for a rotational coordinate).
ForceElementSpec readForceElement(yaml::Problems& problems, const yaml::Value& v, size_t index, double angleFactor,
                                  const ModelSpec& spec);

/// One item of `point_on_line_constraints`.
PointOnLineConstraintSpec readPointOnLineConstraint(yaml::Problems& problems, const yaml::Value& v, size_t index);

/// A quantity per angle (N m/deg, N m s/deg in a file in degrees).
inline Scale perAngleScale(bool isAngle, double angleFactor) { return Scale{isAngle ? angleFactor : 1.0, true}; }
/// Whether a coordinate limit's coordinate is rotational (unknown: no; validation names it).
bool limitIsRotational(const ModelSpec& spec, const ForceElementSpec& f);

}  // namespace sinew::yamlmodel
