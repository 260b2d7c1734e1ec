// Non-muscle actuators of the ForceSet (CoordinateActuator, PointActuator,
// TorqueActuator: OpenSim/Actuators/*.cpp) and the control functions of the
// ControllerSet's PrescribedControllers (OpenSim/Simulation/Control/
// PrescribedController.cpp), into ModelSpec::actuators and ModelSpec::controls.
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>

#include "osim_actuators.h"
#include "osim_functions.h"

namespace sinew::osim {

namespace {

// A bound of a control: a number, or OpenSim's "Inf", "-Inf" (any case, "infinity" too).
double controlBound(Context& ctx, const XMLElement* e, const char* tag, const std::string& element, double fallback) {
    const XMLElement* c = child(e, tag);
    if (!c) return fallback;
    std::string text = textOf(c);
    std::string lower;
    for (char ch : text) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    const double inf = std::numeric_limits<double>::infinity();
    if (lower == "inf" || lower == "+inf" || lower == "infinity") return inf;
    if (lower == "-inf" || lower == "-infinity") return -inf;
    errno = 0;
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE) {
        ctx.error(c, element, std::string("<") + tag + ">: expected a number or Inf, got '" + text + "'");
        return fallback;
    }
    return v;  // NaN is left to validation, which names it
}

// A body named by a property ("pelvis", or a 4.x path "/bodyset/pelvis").
std::string bodyRef(const XMLElement* e, const char* tag) {
    const std::string s = childText(e, tag);
    return s.find('/') == std::string::npos ? s : lastComponent(s);
}

}  // namespace

bool readActuator(Context& ctx, const XMLElement* e, ModelSpec& spec) {
    const char* type = e->Name();
    ActuatorSpec a;
    if (std::strcmp(type, "CoordinateActuator") == 0) a.kind = ActuatorKind::Coordinate;
    else if (std::strcmp(type, "PointActuator") == 0) a.kind = ActuatorKind::Point;
    else if (std::strcmp(type, "TorqueActuator") == 0) a.kind = ActuatorKind::Torque;
    else return false;
    const std::string element = describe(e);
    // OpenSim 4's <appliesForce>false</appliesForce>, 3.x's <isDisabled>true</isDisabled>.
    if (!childFlag(ctx, e, "appliesForce", element, true) || childFlag(ctx, e, "isDisabled", element, false)) {
        ctx.notImported("ForceSet: " + element + " (it applies no force in the file)");
        return true;
    }
    a.name = nameOf(e);
    a.where = ctx.at(e);
    // OpenSim's defaults: optimal_force 1, controls unbounded.
    a.optimalForce = childNumber(ctx, e, "optimal_force", element, 1.0);
    a.minControl = controlBound(ctx, e, "min_control", element, a.minControl);
    a.maxControl = controlBound(ctx, e, "max_control", element, a.maxControl);
    switch (a.kind) {
        case ActuatorKind::Coordinate: {
            const std::string c = childText(e, "coordinate");
            a.coordinate = c.find('/') == std::string::npos ? c : lastComponent(c);
            break;
        }
        case ActuatorKind::Point:
            a.body = bodyRef(e, "body");
            a.point = childVec3(ctx, e, "point", element, {0, 0, 0});
            a.pointIsGlobal = childFlag(ctx, e, "point_is_global", element, false);
            a.direction = childVec3(ctx, e, "direction", element, {1, 0, 0});
            a.forceIsGlobal = childFlag(ctx, e, "force_is_global", element, false);
            break;
        case ActuatorKind::Torque:
            a.bodyA = bodyRef(e, "bodyA");
            a.bodyB = bodyRef(e, "bodyB");
            if (a.bodyB == "Unassigned") a.bodyB.clear();
            a.axis = childVec3(ctx, e, "axis", element, {0, 0, 1});
            a.torqueIsGlobal = childFlag(ctx, e, "torque_is_global", element, true);
            break;
    }
    spec.actuators.push_back(std::move(a));
    return true;
}

void readControllers(Context& ctx, const XMLElement* model, ModelSpec& spec) {
    const XMLElement* objects = child(child(model, "ControllerSet"), "objects");
    std::set<std::string> controllable;
    for (const auto& m : spec.muscles) controllable.insert(m.name);
    for (const auto& a : spec.actuators) controllable.insert(a.name);
    for (const XMLElement* c = objects ? objects->FirstChildElement() : nullptr; c; c = c->NextSiblingElement()) {
        const std::string element = describe(c);
        if (std::strcmp(c->Name(), "PrescribedController") != 0) {
            ctx.notImported("ControllerSet: " + element);
            continue;
        }
        // A disabled controller computes no controls (Controller::isEnabled).
        if (!childFlag(ctx, c, "enabled", element, true)) {
            ctx.notImported("ControllerSet: " + element + " (disabled in the file)");
            continue;
        }
        if (!childText(c, "controls_file").empty()) {
            ctx.error(child(c, "controls_file"), element,
                      "<controls_file> is not read by Sinew; give the controls with sinew simulate --excitations");
            continue;
        }
        // Before 4.6 the names are <actuator_list>, 4.6's <socket_actuators>
        // holds paths; either way function i controls actuator i.
        std::vector<std::string> names = words(childText(c, "actuator_list"));
        for (const std::string& p : words(childText(c, "socket_actuators"))) names.push_back(lastComponent(p));
        const XMLElement* functions =
            child(child(c, "FunctionSet"), "objects") ? child(child(c, "FunctionSet"), "objects")
                                                      : child(child(c, "ControlFunctions"), "objects");
        std::vector<const XMLElement*> fs;
        for (const XMLElement* f = functions ? functions->FirstChildElement() : nullptr; f; f = f->NextSiblingElement())
            fs.push_back(f);
        for (const std::string& n : names)
            if (n == "ALL" || n == "all") {
                ctx.error(c, element, "the actuator list ALL is not supported; name the actuators");
                names.clear();
            }
        if (names.size() != fs.size()) {
            ctx.error(c, element,
                      std::to_string(fs.size()) + " control functions for " + std::to_string(names.size()) +
                          " actuators (OpenSim requires one each)");
            continue;
        }
        for (size_t i = 0; i < names.size(); ++i) {
            if (!controllable.count(names[i])) {
                ctx.warn(fs[i]->GetLineNum(), element,
                         "controls '" + names[i] + "', which was not imported: its control is dropped");
                continue;
            }
            ControlSpec control;
            control.target = names[i];
            control.controller = nameOf(c);
            control.where = ctx.at(fs[i]);
            control.function = readFunction(ctx, fs[i], element);
            spec.controls.push_back(std::move(control));
        }
    }
}

}  // namespace sinew::osim
