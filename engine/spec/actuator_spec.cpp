#include <cmath>
#include <set>
#include <sstream>

#include "spec/model_spec.h"
#include "spec/validate.h"
#include "spec/validate_actuators.h"

namespace sinew {

const char* actuatorKindName(ActuatorKind kind) {
    switch (kind) {
        case ActuatorKind::Coordinate: return "coordinate";
        case ActuatorKind::Point: return "point";
        case ActuatorKind::Torque: return "torque";
    }
    return "coordinate";
}

const ActuatorSpec* ModelSpec::findActuator(const std::string& n) const {
    for (const auto& a : actuators)
        if (a.name == n) return &a;
    return nullptr;
}

namespace {

std::string num(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

bool finite(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }
bool nonZero(const Vec3d& v) { return finite(v) && v[0] * v[0] + v[1] * v[1] + v[2] * v[2] > 0; }

}  // namespace

void validateActuators(const ModelSpec& spec, DiagnosticList& out) {
    std::set<std::string> muscles, segments{"ground"}, names;
    for (const auto& m : spec.muscles) muscles.insert(m.name);
    for (const auto& s : spec.segments) segments.insert(s.name);
    for (size_t i = 0; i < spec.actuators.size(); ++i) {
        const ActuatorSpec& a = spec.actuators[i];
        const std::string element =
            std::string(actuatorKindName(a.kind)) + " actuator " +
            (a.name.empty() ? "#" + std::to_string(i + 1) : "'" + a.name + "'");
        if (a.name.empty()) out.add(a.where, element, "has no name");
        else if (muscles.count(a.name)) out.add(a.where, element, "has the name of a muscle; excitations name either");
        else if (!names.insert(a.name).second) out.add(a.where, element, "is given twice");
        if (!(a.optimalForce > 0) || !std::isfinite(a.optimalForce))
            out.add(a.where, element, "optimal_force must be finite and > 0, got " + num(a.optimalForce));
        if (std::isnan(a.minControl) || std::isnan(a.maxControl) || a.minControl > a.maxControl)
            out.add(a.where, element,
                    "min_control (" + num(a.minControl) + ") must not exceed max_control (" + num(a.maxControl) + ")");
        const auto body = [&](const std::string& name, const char* what, bool optional) {
            if (name.empty()) {
                if (!optional) out.add(a.where, element, std::string("needs a ") + what);
            } else if (!segments.count(name)) {
                out.add(a.where, element, std::string(what) + " '" + name + "' is not a segment of the model");
            }
        };
        switch (a.kind) {
            case ActuatorKind::Coordinate:
                if (a.coordinate.empty()) out.add(a.where, element, "needs a coordinate");
                else if (!spec.findCoordinate(a.coordinate))
                    out.add(a.where, element, "coordinate '" + a.coordinate + "' is not a coordinate of the model");
                break;
            case ActuatorKind::Point:
                body(a.body, "body", false);
                if (!finite(a.point)) out.add(a.where, element, "point must be finite");
                if (!nonZero(a.direction)) out.add(a.where, element, "direction must be finite and not zero");
                break;
            case ActuatorKind::Torque:
                body(a.bodyA, "bodyA", false);
                body(a.bodyB, "bodyB", true);
                if (!a.bodyB.empty() && a.bodyB == a.bodyA)
                    out.add(a.where, element, "bodyA and bodyB are the same segment: the torques would cancel");
                if (!nonZero(a.axis)) out.add(a.where, element, "axis must be finite and not zero");
                break;
        }
    }
    std::set<std::string> controlled;
    for (size_t i = 0; i < spec.controls.size(); ++i) {
        const ControlSpec& c = spec.controls[i];
        const std::string element = "control of '" + c.target + "'" +
                                    (c.controller.empty() ? std::string() : " (controller '" + c.controller + "')");
        if (!muscles.count(c.target) && !names.count(c.target))
            out.add(c.where, element, "'" + c.target + "' is neither a muscle nor an actuator of the model");
        else if (!controlled.insert(c.target).second)
            out.add(c.where, element, "a second control for the same muscle or actuator");
        checkFunction(c.function, element, "function", c.where, out);
    }
}

}  // namespace sinew
