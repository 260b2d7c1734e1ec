#include "file_units.h"

namespace sinew::yamlmodel {
namespace {
bool isRotational(const CoordinateSpec* c) { return c && c->motion == MotionType::Rotational; }
}  // namespace

Scale angleScale(bool isAngle, double angleFactor) { return Scale{isAngle ? angleFactor : 1.0, false}; }

FunctionScales functionScales(bool argumentIsAngle, bool valueIsAngle, double angleFactor) {
    FunctionScales s;
    s.x = angleScale(argumentIsAngle, angleFactor);
    s.y = angleScale(valueIsAngle, angleFactor);
    // Degrees per degree is a plain ratio; computing d * k / k could change d in the last bit.
    if (valueIsAngle != argumentIsAngle) s.slope = Scale{angleFactor, argumentIsAngle};
    return s;
}

Scale coordinateScale(MotionType motion, double angleFactor) {
    return angleScale(motion == MotionType::Rotational, angleFactor);
}

Scale coordinateScale(const CoordinateSpec* coordinate, double angleFactor) {
    return angleScale(isRotational(coordinate), angleFactor);
}

FunctionScales transformAxisScales(const JointSpec& joint, size_t axis, double angleFactor) {
    const CoordinateSpec* argument = nullptr;
    for (const auto& c : joint.coordinates)
        if (!argument && !c.name.empty() && c.name == joint.transform[axis].coordinate) argument = &c;
    return functionScales(isRotational(argument), axis < 3, angleFactor);
}

FunctionScales couplingScales(const ModelSpec& spec, const CouplingSpec& coupling, double angleFactor) {
    return functionScales(isRotational(spec.findCoordinate(coupling.independent)),
                          isRotational(spec.findCoordinate(coupling.dependent)), angleFactor);
}

FunctionScales movingPointScales(const ModelSpec& spec, const PathPointSpec& point, double angleFactor) {
    return functionScales(isRotational(spec.findCoordinate(point.coordinate)), false, angleFactor);
}

}  // namespace sinew::yamlmodel
