#include "yaml_actuators.h"

#include <algorithm>

#include "file_units.h"

namespace sinew::yamlmodel {

using namespace sinew::yaml;

namespace {

std::string label(const std::string& kind, const std::string& name, size_t index) {
    return name.empty() ? kind + " #" + std::to_string(index + 1) : kind + " '" + printable(name) + "'";
}

}  // namespace

ActuatorSpec readActuator(Problems& problems, const Value& v, size_t index) {
    ActuatorSpec a;
    a.where = problems.loc(v.mark);
    const Fields f(problems, ownElement(v), label("actuator", peekText(v.node, "name"), index),
                   {"name", "type", "optimal_force", "min_control", "max_control", "coordinate", "body", "point",
                    "direction", "point_is_global", "force_is_global", "body_a", "body_b", "axis",
                    "torque_is_global"});
    if (!f.ok()) return a;
    f.required("name", a.name);
    // Which keys each type has; another type's are refused, as wrap surfaces' are.
    std::vector<std::string> own;
    if (const Value* t = f.require("type")) {
        std::string type;
        if (parse(problems, *t, f.element(), type)) {
            if (type == "coordinate") {
                a.kind = ActuatorKind::Coordinate;
                own = {"coordinate"};
            } else if (type == "point") {
                a.kind = ActuatorKind::Point;
                own = {"body", "point", "direction", "point_is_global", "force_is_global"};
            } else if (type == "torque") {
                a.kind = ActuatorKind::Torque;
                own = {"body_a", "body_b", "axis", "torque_is_global"};
            } else {
                problems.add(t->mark, f.element(), "type: expected coordinate, point or torque, got '" + type + "'");
                return a;
            }
        }
    }
    for (const char* key : {"coordinate", "body", "point", "direction", "point_is_global", "force_is_global", "body_a",
                            "body_b", "axis", "torque_is_global"})
        if (const Value* x = f.find(key); x && std::find(own.begin(), own.end(), key) == own.end())
            problems.add(x->mark, f.element(),
                         std::string(key) + ": a " + actuatorKindName(a.kind) + " actuator has none");
    f.optional("optimal_force", a.optimalForce);
    // Absent bounds leave the control unbounded (every number of the format is finite).
    f.optional("min_control", a.minControl);
    f.optional("max_control", a.maxControl);
    switch (a.kind) {
        case ActuatorKind::Coordinate: f.required("coordinate", a.coordinate); break;
        case ActuatorKind::Point:
            f.required("body", a.body);
            f.optional("point", a.point);
            f.optional("direction", a.direction);
            f.optional("point_is_global", a.pointIsGlobal);
            f.optional("force_is_global", a.forceIsGlobal);
            break;
        case ActuatorKind::Torque:
            f.required("body_a", a.bodyA);
            f.optional("body_b", a.bodyB);
            f.optional("axis", a.axis);
            f.optional("torque_is_global", a.torqueIsGlobal);
            break;
    }
    return a;
}

ControlSpec readControl(Problems& problems, const Value& v, size_t index, double angleFactor) {
    ControlSpec c;
    c.where = problems.loc(v.mark);
    const Fields f(problems, ownElement(v), label("control", peekText(v.node, "target"), index),
                   {"target", "function", "controller"});
    if (!f.ok()) return c;
    f.required("target", c.target);
    f.optional("controller", c.controller);
    f.required("function", c.function, functionScales(false, false, angleFactor));
    c.function.where = c.where;
    return c;
}

}  // namespace sinew::yamlmodel
