// Writes contact geometry and force elements (spec/force_element_spec.h) back
// as OpenSim's ContactGeometrySet and ForceSet elements, in OpenSim's file
// units (a CoordinateLimitForce on a rotational coordinate in degrees), so
// that osim_forces.cpp reads them back to the same values.
#include <cmath>

#include "osim_writer.h"

namespace sinew::osim {
namespace {

bool isIdentityFrame(const FrameSpec& f) {
    return f.translation == Vec3d{0, 0, 0} && f.orientation == Vec3d{0, 0, 0};
}

void material(XmlOut& x, const ContactParametersSpec& p) {
    x.leaf("stiffness", number(p.stiffness));
    x.leaf("dissipation", number(p.dissipation));
    x.leaf("static_friction", number(p.staticFriction));
    x.leaf("dynamic_friction", number(p.dynamicFriction));
    x.leaf("viscous_friction", number(p.viscousFriction));
}

}  // namespace

void writeContactGeometry(XmlOut& x, WriteContext& ctx) {
    x.open("ContactGeometrySet", "contactgeometryset");
    if (ctx.spec.contactGeometry.empty()) {
        x.empty("objects");
    } else {
        x.open("objects");
        for (const ContactGeometrySpec& g : ctx.spec.contactGeometry) {
            ctx.checkName(g.name, g.where, "contact geometry '" + g.name + "'");
            x.open(g.kind == ContactGeometryKind::Sphere ? "ContactSphere" : "ContactHalfSpace", g.name);
            x.leaf("socket_frame", ctx.framePath(g.segment));
            x.leaf("location", vec3(g.frame.translation));
            x.leaf("orientation", vec3(g.frame.orientation));
            if (g.kind == ContactGeometryKind::Sphere) x.leaf("radius", number(g.radius));
            x.close();
        }
        x.close();
    }
    x.empty("groups");
    x.close();
}

void writePointOnLineConstraints(XmlOut& x, WriteContext& ctx) {
    for (const PointOnLineConstraintSpec& c : ctx.spec.pointOnLineConstraints) {
        ctx.checkName(c.name, c.where, "point-on-line constraint '" + c.name + "'");
        x.open("PointOnLineConstraint", c.name);
        x.leaf("isEnforced", "true");
        x.leaf("socket_line_body", ctx.framePath(c.lineSegment));
        x.leaf("socket_follower_body", ctx.framePath(c.followerSegment));
        x.leaf("line_direction_vec", vec3(c.lineDirection));
        x.leaf("point_on_line", vec3(c.pointOnLine));
        x.leaf("point_on_follower", vec3(c.pointOnFollower));
        x.close();
    }
}

void writeForceElements(XmlOut& x, WriteContext& ctx) {
    for (const ForceElementSpec& f : ctx.spec.forceElements) {
        ctx.checkName(f.name, f.where, "force element '" + f.name + "'");
        switch (f.kind) {
            case ForceElementKind::HuntCrossley:
                x.open("HuntCrossleyForce", f.name);
                x.open("HuntCrossleyForce::ContactParametersSet", "contact_parameters");
                x.open("objects");
                for (const ContactParametersSpec& p : f.contactParameters) {
                    x.open("HuntCrossleyForce::ContactParameters");
                    std::string names;
                    for (const std::string& g : p.geometry) names += (names.empty() ? "" : " ") + g;
                    x.leaf("geometry", names);
                    material(x, p);
                    x.close();
                }
                x.close();
                x.empty("groups");
                x.close();
                x.leaf("transition_velocity", number(f.transitionVelocity));
                break;
            case ForceElementKind::SmoothSphereHalfSpace:
                x.open("SmoothSphereHalfSpaceForce", f.name);
                x.leaf("socket_sphere", "/contactgeometryset/" + f.sphere);
                x.leaf("socket_half_space", "/contactgeometryset/" + f.halfSpace);
                material(x, f.material);
                x.leaf("transition_velocity", number(f.transitionVelocity));
                x.leaf("constant_contact_force", number(f.constantContactForce));
                x.leaf("hertz_smoothing", number(f.hertzSmoothing));
                x.leaf("hunt_crossley_smoothing", number(f.huntCrossleySmoothing));
                break;
            case ForceElementKind::Bushing:
                x.open("BushingForce", f.name);
                x.leaf("socket_frame1", isIdentityFrame(f.frame1) ? ctx.framePath(f.segment1) : "frame1");
                x.leaf("socket_frame2", isIdentityFrame(f.frame2) ? ctx.framePath(f.segment2) : "frame2");
                if (!isIdentityFrame(f.frame1) || !isIdentityFrame(f.frame2)) {
                    x.open("frames");
                    if (!isIdentityFrame(f.frame1)) writeOffsetFrame(x, ctx, "frame1", f.segment1, f.frame1);
                    if (!isIdentityFrame(f.frame2)) writeOffsetFrame(x, ctx, "frame2", f.segment2, f.frame2);
                    x.close();
                }
                x.leaf("rotational_stiffness", vec3(f.rotationalStiffness));
                x.leaf("translational_stiffness", vec3(f.translationalStiffness));
                x.leaf("rotational_damping", vec3(f.rotationalDamping));
                x.leaf("translational_damping", vec3(f.translationalDamping));
                break;
            case ForceElementKind::PointToPointSpring:
                x.open("PointToPointSpring", f.name);
                x.leaf("socket_body1", ctx.framePath(f.segment1));
                x.leaf("socket_body2", ctx.framePath(f.segment2));
                x.leaf("point1", vec3(f.frame1.translation));
                x.leaf("point2", vec3(f.frame2.translation));
                x.leaf("stiffness", number(f.stiffness));
                x.leaf("rest_length", number(f.restLength));
                break;
            case ForceElementKind::CoordinateLimit: {
                const CoordinateSpec* c = ctx.spec.findCoordinate(f.coordinate);
                const double w = c && c->motion == MotionType::Rotational ? M_PI / 180.0 : 1.0;
                x.open("CoordinateLimitForce", f.name);
                x.leaf("coordinate", f.coordinate);
                x.leaf("upper_stiffness", number(f.upperStiffness * w));
                x.leaf("upper_limit", number(f.upperLimit / w));
                x.leaf("lower_stiffness", number(f.lowerStiffness * w));
                x.leaf("lower_limit", number(f.lowerLimit / w));
                x.leaf("damping", number(f.damping * w));
                x.leaf("transition", number(f.transition / w));
                break;
            }
        }
        x.close();
    }
}

}  // namespace sinew::osim
