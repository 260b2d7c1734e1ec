// The non-muscle actuators of a written .osim (in the ForceSet, after the
// muscles) and the prescribed controls (a PrescribedController per
// controller name in the ControllerSet), as osim_actuators.cpp reads them.
#include <cmath>
#include <map>

#include "osim_writer.h"

namespace sinew::osim {

namespace {

// OpenSim writes an unbounded control as Inf or -Inf.
std::string bound(double v) { return std::isinf(v) ? (v > 0 ? "Inf" : "-Inf") : number(v); }

}  // namespace

void writeActuators(XmlOut& x, WriteContext& ctx) {
    for (const ActuatorSpec& a : ctx.spec.actuators) {
        const char* tag = a.kind == ActuatorKind::Coordinate ? "CoordinateActuator"
                          : a.kind == ActuatorKind::Point    ? "PointActuator"
                                                             : "TorqueActuator";
        ctx.checkName(a.name, a.where, std::string(tag) + " '" + a.name + "'");
        x.open(tag, a.name);
        x.leaf("min_control", bound(a.minControl));
        x.leaf("max_control", bound(a.maxControl));
        switch (a.kind) {
            case ActuatorKind::Coordinate: x.leaf("coordinate", a.coordinate); break;
            case ActuatorKind::Point:
                x.leaf("body", a.body);
                x.leaf("point", vec3(a.point));
                x.leaf("point_is_global", flag(a.pointIsGlobal));
                x.leaf("direction", vec3(a.direction));
                x.leaf("force_is_global", flag(a.forceIsGlobal));
                break;
            case ActuatorKind::Torque:
                x.leaf("bodyA", a.bodyA);
                x.leaf("bodyB", a.bodyB.empty() ? "Unassigned" : a.bodyB);
                x.leaf("torque_is_global", flag(a.torqueIsGlobal));
                x.leaf("axis", vec3(a.axis));
                break;
        }
        x.leaf("optimal_force", number(a.optimalForce));
        x.close();
    }
}

void writeControllerSet(XmlOut& x, WriteContext& ctx) {
    x.open("ControllerSet", "controllerset");
    // One PrescribedController per controller name (unnamed controls share one).
    std::map<std::string, std::vector<const ControlSpec*>> byController;
    for (const ControlSpec& c : ctx.spec.controls) byController[c.controller].push_back(&c);
    if (byController.empty()) {
        x.empty("objects");
    } else {
        x.open("objects");
        for (const auto& [name, controls] : byController) {
            x.open("PrescribedController", name.empty() ? "prescribed_controls" : name);
            x.leaf("enabled", "true");
            std::string list;
            for (const ControlSpec* c : controls) list += (list.empty() ? "" : " ") + c->target;
            x.leaf("actuator_list", list);
            x.open("FunctionSet", "ControlFunctions");
            x.open("objects");
            for (const ControlSpec* c : controls)
                writeFunction(x, ctx, c->function, c->target, "control of '" + c->target + "'");
            x.close();
            x.empty("groups");
            x.close();
            x.close();
        }
        x.close();
    }
    x.empty("groups");
    x.close();
}

}  // namespace sinew::osim
