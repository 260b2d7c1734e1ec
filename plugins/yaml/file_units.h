// Which numbers of a model file are angles, and how each becomes SI.
// The reader and the writer both go through here, so they cannot disagree
// (docs/model-format.md, "What counts as an angle").
#pragma once

#include <cstddef>

#include "spec/model_spec.h"
#include "units.h"

namespace sinew::yamlmodel {

// The scale types and the degree factor are the YAML support library's (support/units.h).
using yaml::FunctionScales;
using yaml::kRadiansPerDegree;
using yaml::Scale;

/// @param angleFactor kRadiansPerDegree for a file in degrees, 1 for radians.
Scale angleScale(bool isAngle, double angleFactor);
FunctionScales functionScales(bool argumentIsAngle, bool valueIsAngle, double angleFactor);

/// Coordinate default and range, conditional-point range: angles when rotational.
Scale coordinateScale(MotionType motion, double angleFactor);
/// Same for a coordinate found by name; an unknown one (an error reported elsewhere) is not an angle.
Scale coordinateScale(const CoordinateSpec* coordinate, double angleFactor);

/// Joint axis `axis` (0..2 rotations, 3..5 translations): argument is the
/// joint's own coordinate, value an angle for the rotations.
FunctionScales transformAxisScales(const JointSpec& joint, size_t axis, double angleFactor);
/// dependent = f(independent).
FunctionScales couplingScales(const ModelSpec& spec, const CouplingSpec& coupling, double angleFactor);
/// Moving path point: coordinate -> location (m).
FunctionScales movingPointScales(const ModelSpec& spec, const PathPointSpec& point, double angleFactor);

}  // namespace sinew::yamlmodel
