// Contact geometry (ContactGeometrySet: ContactSphere, ContactHalfSpace) and
// the passive force elements of the ForceSet that Sinew builds on Simbody's
// own elements (engine/model/force_elements.h): HuntCrossleyForce,
// SmoothSphereHalfSpaceForce, BushingForce, PointToPointSpring,
// CoordinateLimitForce. Property names, defaults and units as OpenSim's
// OpenSim/Simulation/Model/<Class>.cpp constructProperties.
#include <cmath>
#include <cstring>

#include "osim_forces.h"

namespace sinew::osim {
namespace {

// An element OpenSim would not apply: 4.x <appliesForce>false, 3.x <isDisabled>true.
bool disabled(Context& ctx, const XMLElement* e) {
    return !childFlag(ctx, e, "appliesForce", describe(e), true) || childFlag(ctx, e, "isDisabled", describe(e), false);
}

// Where a socket (4.x) or a body name (3.x) puts a frame, composed with an
// offset given in that frame.
bool place(Context& ctx, const XMLElement* e, Layout layout, const FrameResolver* frames, const char* socket,
           const char* oldBody, const std::string& owner, const std::string& element, Placement& out) {
    if (layout == Layout::JointsInBodies) {
        out.segment = childText(e, oldBody);
        out.frame = FrameSpec{};
        if (out.segment.empty()) ctx.error(e, element, describe(e) + " has no <" + oldBody + ">");
        return !out.segment.empty();
    }
    const XMLElement* s = child(e, socket);
    if (!s) {
        ctx.error(e, element, describe(e) + " has no <" + socket + ">");
        return false;
    }
    return frames->resolve(textOf(s), owner, s, element, out);
}

}  // namespace

void readContactGeometry(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames,
                         ModelSpec& spec) {
    const XMLElement* objects = child(child(model, "ContactGeometrySet"), "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
        const bool sphere = std::strcmp(e->Name(), "ContactSphere") == 0;
        if (!sphere && std::strcmp(e->Name(), "ContactHalfSpace") != 0) {
            ctx.notImported("ContactGeometrySet: " + describe(e));
            continue;
        }
        ContactGeometrySpec g;
        g.name = nameOf(e);
        g.where = ctx.at(e);
        g.kind = sphere ? ContactGeometryKind::Sphere : ContactGeometryKind::HalfSpace;
        const std::string element = describe(e);
        Placement at;
        if (!place(ctx, e, layout, frames, "socket_frame", "body_name", "/contactgeometryset/" + g.name, element, at))
            continue;
        FrameSpec own;
        own.translation = childVec3(ctx, e, "location", element);
        own.orientation = childVec3(ctx, e, "orientation", element);
        g.segment = at.segment;
        g.frame = compose(at.frame, own);
        if (sphere) g.radius = childNumber(ctx, e, "radius", element, 0.0);
        spec.contactGeometry.push_back(std::move(g));
    }
}

void readPointOnLineConstraints(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames,
                                ModelSpec& spec) {
    const XMLElement* objects = child(child(model, "ConstraintSet"), "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement("PointOnLineConstraint") : nullptr; e;
         e = e->NextSiblingElement("PointOnLineConstraint")) {
        const std::string element = describe(e);
        if (!childFlag(ctx, e, "isEnforced", element, true) || childFlag(ctx, e, "isDisabled", element, false)) {
            ctx.notImported("ConstraintSet: " + element + " (not enforced in the file)");
            continue;
        }
        PointOnLineConstraintSpec c;
        c.name = nameOf(e);
        c.where = ctx.at(e);
        const std::string owner = "/constraintset/" + c.name;
        Placement line, follower;
        const bool ok1 = place(ctx, e, layout, frames, "socket_line_body", "line_body", owner, element, line);
        const bool ok2 = place(ctx, e, layout, frames, "socket_follower_body", "follower_body", owner, element, follower);
        if (!ok1 || !ok2) continue;
        // The direction and points are given in the socket frames; carried to the bodies.
        c.lineSegment = line.segment;
        c.followerSegment = follower.segment;
        FrameSpec turn = line.frame;
        turn.translation = {0, 0, 0};
        c.lineDirection = transformPoint(turn, childVec3(ctx, e, "line_direction_vec", element, {0, 1, 0}));
        c.pointOnLine = transformPoint(line.frame, childVec3(ctx, e, "point_on_line", element));
        c.pointOnFollower = transformPoint(follower.frame, childVec3(ctx, e, "point_on_follower", element));
        spec.pointOnLineConstraints.push_back(std::move(c));
    }
}

bool readForceElement(Context& ctx, const XMLElement* e, Layout layout, const FrameResolver* frames,
                      ModelSpec& spec) {
    const std::string type = e->Name();
    ForceElementSpec f;
    if (type == "HuntCrossleyForce") f.kind = ForceElementKind::HuntCrossley;
    else if (type == "SmoothSphereHalfSpaceForce") f.kind = ForceElementKind::SmoothSphereHalfSpace;
    else if (type == "BushingForce") f.kind = ForceElementKind::Bushing;
    else if (type == "PointToPointSpring") f.kind = ForceElementKind::PointToPointSpring;
    else if (type == "CoordinateLimitForce") f.kind = ForceElementKind::CoordinateLimit;
    else return false;
    f.name = nameOf(e);
    f.where = ctx.at(e);
    const std::string element = describe(e);
    if (disabled(ctx, e)) {
        ctx.notImported("ForceSet: " + element + " (disabled: OpenSim does not apply it)");
        return true;
    }
    const std::string owner = "/forceset/" + f.name;
    const auto number = [&](const XMLElement* holder, const char* tag, double fallback) {
        return childNumber(ctx, holder, tag, element, fallback);
    };
    const auto material = [&](const XMLElement* holder, ContactParametersSpec& p) {
        p.where = ctx.at(holder);
        p.stiffness = number(holder, "stiffness", p.stiffness);
        p.dissipation = number(holder, "dissipation", p.dissipation);
        p.staticFriction = number(holder, "static_friction", p.staticFriction);
        p.dynamicFriction = number(holder, "dynamic_friction", p.dynamicFriction);
        p.viscousFriction = number(holder, "viscous_friction", p.viscousFriction);
    };
    switch (f.kind) {
        case ForceElementKind::HuntCrossley: {
            f.transitionVelocity = number(e, "transition_velocity", 0.001);
            const XMLElement* set = child(child(e, "HuntCrossleyForce::ContactParametersSet"), "objects");
            for (const XMLElement* p = set ? set->FirstChildElement("HuntCrossleyForce::ContactParameters") : nullptr;
                 p; p = p->NextSiblingElement("HuntCrossleyForce::ContactParameters")) {
                // OpenSim's ContactParameters defaults: stiffness 0, dissipation 0, frictions 0.
                ContactParametersSpec params;
                material(p, params);
                params.geometry = words(childText(p, "geometry"));
                f.contactParameters.push_back(std::move(params));
            }
            break;
        }
        case ForceElementKind::SmoothSphereHalfSpace:
            // OpenSim's defaults: stiffness 1, transition velocity 0.01, cf 1e-5, bd 300, bv 50.
            f.material.stiffness = 1.0;
            material(e, f.material);
            f.material.where = f.where;
            f.transitionVelocity = number(e, "transition_velocity", 0.01);
            f.constantContactForce = number(e, "constant_contact_force", 1e-5);
            f.hertzSmoothing = number(e, "hertz_smoothing", 300.0);
            f.huntCrossleySmoothing = number(e, "hunt_crossley_smoothing", 50.0);
            f.sphere = lastComponent(childText(e, "socket_sphere"));
            f.halfSpace = lastComponent(childText(e, "socket_half_space"));
            break;
        case ForceElementKind::Bushing: {
            Placement p1, p2;
            const bool ok1 = place(ctx, e, layout, frames, "socket_frame1", "body_1", owner, element, p1);
            const bool ok2 = place(ctx, e, layout, frames, "socket_frame2", "body_2", owner, element, p2);
            if (!ok1 || !ok2) return true;
            if (layout == Layout::JointsInBodies) {
                // 3.x: the frames' offsets on their bodies are properties of the force.
                p1.frame = {childVec3(ctx, e, "location_body_1", element), childVec3(ctx, e, "orientation_body_1", element)};
                p2.frame = {childVec3(ctx, e, "location_body_2", element), childVec3(ctx, e, "orientation_body_2", element)};
            }
            f.segment1 = p1.segment, f.frame1 = p1.frame;
            f.segment2 = p2.segment, f.frame2 = p2.frame;
            f.rotationalStiffness = childVec3(ctx, e, "rotational_stiffness", element);
            f.translationalStiffness = childVec3(ctx, e, "translational_stiffness", element);
            f.rotationalDamping = childVec3(ctx, e, "rotational_damping", element);
            f.translationalDamping = childVec3(ctx, e, "translational_damping", element);
            break;
        }
        case ForceElementKind::PointToPointSpring: {
            Placement p1, p2;
            const bool ok1 = place(ctx, e, layout, frames, "socket_body1", "body1", owner, element, p1);
            const bool ok2 = place(ctx, e, layout, frames, "socket_body2", "body2", owner, element, p2);
            if (!ok1 || !ok2) return true;
            f.segment1 = p1.segment;
            f.segment2 = p2.segment;
            f.frame1.translation = transformPoint(p1.frame, childVec3(ctx, e, "point1", element));
            f.frame2.translation = transformPoint(p2.frame, childVec3(ctx, e, "point2", element));
            f.stiffness = number(e, "stiffness", 1.0);
            f.restLength = number(e, "rest_length", 0.0);
            break;
        }
        case ForceElementKind::CoordinateLimit: {
            f.coordinate = lastComponent(childText(e, "coordinate"));
            const CoordinateSpec* c = spec.findCoordinate(f.coordinate);
            // OpenSim's file holds degrees (and stiffness per degree) for a
            // rotational coordinate; its extendConnectToModel converts with w.
            const double w = c && c->motion == MotionType::Rotational ? M_PI / 180.0 : 1.0;
            f.upperStiffness = number(e, "upper_stiffness", 1.0) / w;
            f.upperLimit = number(e, "upper_limit", 0.0) * w;
            f.lowerStiffness = number(e, "lower_stiffness", 1.0) / w;
            f.lowerLimit = number(e, "lower_limit", 0.0) * w;
            f.damping = number(e, "damping", 0.001) / w;
            f.transition = number(e, "transition", 0.1) * w;
            break;
        }
    }
    spec.forceElements.push_back(std::move(f));
    return true;
}

}  // namespace sinew::osim
