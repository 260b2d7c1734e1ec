// Which numbers of a model file are angles, and how each becomes SI.
// The reader and the writer both go through here, so they cannot disagree
// (docs/model-format.md, "What counts as an angle").
#pragma once

#include <cmath>
#include <cstddef>

#include "spec/model_spec.h"

namespace sinew::yamlmodel {

/// The one degree-to-radian factor: a file angle d is d * kRadiansPerDegree inside.
constexpr double kRadiansPerDegree = M_PI / 180.0;

/// How a number in the file becomes SI: times `factor`, or divided by it (a
/// slope per degree). `factor` is kRadiansPerDegree or 1, and 1 is exact.
struct Scale {
    double factor = 1.0;
    bool divides = false;

    double toSI(double fileValue) const { return divides ? fileValue / factor : fileValue * factor; }
    /// A first guess at the file value whose toSI() is `si` (the writer refines it).
    double guessFileValue(double si) const { return divides ? si * factor : si / factor; }
    bool isIdentity() const { return factor == 1.0; }
};

/// The scales of a function's numbers: `x` for the abscissae, `y` for what it
/// yields (spline y, constant value, linear intercept), `slope` for y per x.
/// A multiplier's scale is a plain number and its inner function has the same scales.
struct FunctionScales {
    Scale x, y, slope;
};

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
