#include "yaml_force_elements.h"

namespace sinew::yamlmodel {
using namespace sinew::yaml;

namespace {

std::string label(const std::string& kind, const std::string& name, size_t index) {
    return name.empty() ? kind + " #" + std::to_string(index + 1) : kind + " '" + printable(name) + "'";
}

// A frame on a segment: {segment, translation, orientation}.
void readAttachment(Problems& problems, const Value& v, const std::string& element, double angleFactor,
                    std::string& segment, FrameSpec& frame, bool point) {
    const Fields f(problems, v, element,
                   point ? std::vector<std::string>{"segment", "location"}
                         : std::vector<std::string>{"segment", "translation", "orientation"});
    f.required("segment", segment);
    if (point) {
        f.required("location", frame.translation);
        return;
    }
    f.optional("translation", frame.translation);
    f.optional("orientation", frame.orientation, angleScale(true, angleFactor));
}

void readMaterial(const Fields& f, ContactParametersSpec& p) {
    f.required("stiffness", p.stiffness);
    f.required("dissipation", p.dissipation);
    f.optional("static_friction", p.staticFriction);
    f.optional("dynamic_friction", p.dynamicFriction);
    f.optional("viscous_friction", p.viscousFriction);
}

}  // namespace

bool limitIsRotational(const ModelSpec& spec, const ForceElementSpec& f) {
    const CoordinateSpec* c = spec.findCoordinate(f.coordinate);
    return c && c->motion == MotionType::Rotational;
}

ContactGeometrySpec readContactGeometry(Problems& problems, const Value& v, size_t index, double angleFactor) {
    ContactGeometrySpec g;
    g.where = problems.loc(v.mark);
    const Fields f(problems, ownElement(v), label("contact geometry", peekText(v.node, "name"), index),
                   {"name", "type", "segment", "location", "orientation", "radius"});
    if (!f.ok()) return g;
    f.required("name", g.name);
    std::string type;
    if (const Value* t = f.require("type"); t && parse(problems, *t, f.element(), type)) {
        if (type == "sphere") g.kind = ContactGeometryKind::Sphere;
        else if (type == "half_space") g.kind = ContactGeometryKind::HalfSpace;
        else problems.add(t->mark, f.element(), "type: expected sphere or half_space, got '" + type + "'");
    }
    f.required("segment", g.segment);
    f.optional("location", g.frame.translation);
    f.optional("orientation", g.frame.orientation, angleScale(true, angleFactor));
    if (g.kind == ContactGeometryKind::Sphere) f.required("radius", g.radius);
    else if (const Value* r = f.find("radius")) problems.add(r->mark, f.element(), "radius: a half_space has none");
    return g;
}

PointOnLineConstraintSpec readPointOnLineConstraint(Problems& problems, const Value& v, size_t index) {
    PointOnLineConstraintSpec c;
    c.where = problems.loc(v.mark);
    const Fields f(problems, ownElement(v), label("point-on-line constraint", peekText(v.node, "name"), index),
                   {"name", "line_segment", "line_direction", "point_on_line", "follower_segment", "point_on_follower"});
    if (!f.ok()) return c;
    f.required("name", c.name);
    f.required("line_segment", c.lineSegment);
    f.required("line_direction", c.lineDirection);
    f.optional("point_on_line", c.pointOnLine);
    f.required("follower_segment", c.followerSegment);
    f.optional("point_on_follower", c.pointOnFollower);
    return c;
}

ForceElementSpec readForceElement(Problems& problems, const Value& v, size_t index, double angleFactor,
                                  const ModelSpec& spec) {
    ForceElementSpec e;
    e.where = problems.loc(v.mark);
    const std::string element = label("force element", peekText(v.node, "name"), index);
    const std::string type = peekText(v.node, "type");
    std::vector<std::string> keys = {"name", "type"};
    const auto more = [&](std::initializer_list<const char*> k) { keys.insert(keys.end(), k.begin(), k.end()); };
    bool known = true;
    if (type == "hunt_crossley") {
        e.kind = ForceElementKind::HuntCrossley;
        more({"transition_velocity", "contact_parameters"});
    } else if (type == "smooth_sphere_half_space") {
        e.kind = ForceElementKind::SmoothSphereHalfSpace;
        more({"sphere", "half_space", "stiffness", "dissipation", "static_friction", "dynamic_friction",
              "viscous_friction", "transition_velocity", "constant_contact_force", "hertz_smoothing",
              "hunt_crossley_smoothing"});
    } else if (type == "bushing") {
        e.kind = ForceElementKind::Bushing;
        more({"frame1", "frame2", "rotational_stiffness", "translational_stiffness", "rotational_damping",
              "translational_damping"});
    } else if (type == "point_to_point_spring") {
        e.kind = ForceElementKind::PointToPointSpring;
        more({"point1", "point2", "stiffness", "rest_length"});
    } else if (type == "coordinate_limit") {
        e.kind = ForceElementKind::CoordinateLimit;
        more({"coordinate", "upper_stiffness", "upper_limit", "lower_stiffness", "lower_limit", "damping",
              "transition"});
    } else {
        known = false;
    }
    if (!known) {
        problems.add(v.mark, element,
                     (type.empty() ? std::string("missing key 'type'") : "type: got '" + printable(type) + "'") +
                         "; expected hunt_crossley, smooth_sphere_half_space, bushing, point_to_point_spring or "
                         "coordinate_limit");
        return e;
    }
    const Fields f(problems, ownElement(v), element, keys);
    if (!f.ok()) return e;
    f.required("name", e.name);
    switch (e.kind) {
        case ForceElementKind::HuntCrossley: {
            e.transitionVelocity = 0.001;
            f.optional("transition_velocity", e.transitionVelocity);
            const Value* list = f.require("contact_parameters");
            if (!list) break;
            const size_t n = itemCount(problems, *list, element);
            for (size_t i = 0; i < n; ++i) {
                const Value item_ = item(*list, i);
                ContactParametersSpec p;
                p.where = problems.loc(item_.mark);
                const Fields c(problems, item_, element + " contact_parameters #" + std::to_string(i + 1),
                               {"geometry", "stiffness", "dissipation", "static_friction", "dynamic_friction",
                                "viscous_friction"});
                if (!c.ok()) continue;
                c.required("geometry", p.geometry);
                readMaterial(c, p);
                e.contactParameters.push_back(std::move(p));
            }
            break;
        }
        case ForceElementKind::SmoothSphereHalfSpace:
            f.required("sphere", e.sphere);
            f.required("half_space", e.halfSpace);
            readMaterial(f, e.material);
            e.material.where = e.where;
            e.transitionVelocity = 0.01;
            f.optional("transition_velocity", e.transitionVelocity);
            f.optional("constant_contact_force", e.constantContactForce);
            f.optional("hertz_smoothing", e.hertzSmoothing);
            f.optional("hunt_crossley_smoothing", e.huntCrossleySmoothing);
            break;
        case ForceElementKind::Bushing:
            if (const Value* a = f.require("frame1")) readAttachment(problems, *a, element + " frame1", angleFactor, e.segment1, e.frame1, false);
            if (const Value* a = f.require("frame2")) readAttachment(problems, *a, element + " frame2", angleFactor, e.segment2, e.frame2, false);
            f.optional("rotational_stiffness", e.rotationalStiffness, perAngleScale(true, angleFactor));
            f.optional("translational_stiffness", e.translationalStiffness);
            f.optional("rotational_damping", e.rotationalDamping, perAngleScale(true, angleFactor));
            f.optional("translational_damping", e.translationalDamping);
            break;
        case ForceElementKind::PointToPointSpring:
            if (const Value* a = f.require("point1")) readAttachment(problems, *a, element + " point1", angleFactor, e.segment1, e.frame1, true);
            if (const Value* a = f.require("point2")) readAttachment(problems, *a, element + " point2", angleFactor, e.segment2, e.frame2, true);
            f.required("stiffness", e.stiffness);
            f.required("rest_length", e.restLength);
            break;
        case ForceElementKind::CoordinateLimit: {
            f.required("coordinate", e.coordinate);
            const bool angle = limitIsRotational(spec, e);
            f.required("upper_stiffness", e.upperStiffness, perAngleScale(angle, angleFactor));
            f.required("upper_limit", e.upperLimit, angleScale(angle, angleFactor));
            f.required("lower_stiffness", e.lowerStiffness, perAngleScale(angle, angleFactor));
            f.required("lower_limit", e.lowerLimit, angleScale(angle, angleFactor));
            f.required("damping", e.damping, perAngleScale(angle, angleFactor));
            f.required("transition", e.transition, angleScale(angle, angleFactor));
            break;
        }
    }
    return e;
}

}  // namespace sinew::yamlmodel
