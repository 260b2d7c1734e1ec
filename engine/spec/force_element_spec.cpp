#include "spec/force_element_spec.h"

#include <cmath>
#include <cstdio>
#include <set>

#include "spec/model_error.h"
#include "spec/model_spec.h"

namespace sinew {

const char* forceElementKindName(ForceElementKind kind) {
    switch (kind) {
        case ForceElementKind::HuntCrossley: return "hunt_crossley";
        case ForceElementKind::SmoothSphereHalfSpace: return "smooth_sphere_half_space";
        case ForceElementKind::Bushing: return "bushing";
        case ForceElementKind::PointToPointSpring: return "point_to_point_spring";
        case ForceElementKind::CoordinateLimit: return "coordinate_limit";
    }
    return "?";
}

const ContactGeometrySpec* ModelSpec::findContactGeometry(const std::string& n) const {
    for (const auto& g : contactGeometry)
        if (g.name == n) return &g;
    return nullptr;
}

namespace {

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

bool finite(const Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

class Checker {
public:
    Checker(const ModelSpec& spec, DiagnosticList& out) : spec_(spec), out_(out) {
        for (const auto& s : spec.segments) segments_.insert(s.name);
        segments_.insert("ground");
    }

    void run() {
        std::set<std::string> names;
        for (size_t i = 0; i < spec_.contactGeometry.size(); ++i) {
            const ContactGeometrySpec& g = spec_.contactGeometry[i];
            const std::string element = label("contact geometry", g.name, i);
            unique(names, g.name, element, g.where);
            segment(g.segment, element, g.where, "segment");
            if (!finite(g.frame.translation) || !finite(g.frame.orientation))
                out_.add(g.where, element, "location and orientation must be finite");
            if (g.kind == ContactGeometryKind::Sphere && !(g.radius > 0 && std::isfinite(g.radius)))
                out_.add(g.where, element, "radius must be > 0, got " + num(g.radius));
        }
        names.clear();
        for (size_t i = 0; i < spec_.pointOnLineConstraints.size(); ++i) {
            const PointOnLineConstraintSpec& c = spec_.pointOnLineConstraints[i];
            const std::string element = label("point-on-line constraint", c.name, i);
            unique(names, c.name, element, c.where);
            segment(c.lineSegment, element, c.where, "line_segment");
            segment(c.followerSegment, element, c.where, "follower_segment");
            const Vec3d& d = c.lineDirection;
            if (!finite(d) || !finite(c.pointOnLine) || !finite(c.pointOnFollower))
                out_.add(c.where, element, "direction and points must be finite");
            else if (d[0] == 0 && d[1] == 0 && d[2] == 0)
                out_.add(c.where, element, "line_direction must not be zero");
        }
        names.clear();
        for (size_t i = 0; i < spec_.forceElements.size(); ++i) {
            const ForceElementSpec& f = spec_.forceElements[i];
            const std::string element = label("force element", f.name, i);
            unique(names, f.name, element, f.where);
            check(f, element);
        }
    }

private:
    static std::string label(const std::string& kind, const std::string& name, size_t i) {
        return name.empty() ? kind + " #" + std::to_string(i + 1) : kind + " '" + name + "'";
    }
    void unique(std::set<std::string>& names, const std::string& name, const std::string& element,
                const SourceLocation& where) {
        if (name.empty()) out_.add(where, element, "has no name");
        else if (!names.insert(name).second) out_.add(where, element, "name '" + name + "' is used twice");
    }
    void segment(const std::string& s, const std::string& element, const SourceLocation& where, const char* what) {
        if (!segments_.count(s)) out_.add(where, element, std::string(what) + ": unknown segment '" + s + "'");
    }
    void atLeastZero(double v, const std::string& element, const SourceLocation& where, const std::string& what) {
        if (!(v >= 0 && std::isfinite(v))) out_.add(where, element, what + " must be >= 0, got " + num(v));
    }
    void positive(double v, const std::string& element, const SourceLocation& where, const std::string& what) {
        if (!(v > 0 && std::isfinite(v))) out_.add(where, element, what + " must be > 0, got " + num(v));
    }
    void atLeastZero(const Vec3d& v, const std::string& element, const SourceLocation& where, const std::string& what) {
        for (int k = 0; k < 3; ++k) atLeastZero(v[k], element, where, what + " " + "xyz"[k]);
    }
    void material(const ContactParametersSpec& p, const std::string& element, const SourceLocation& where) {
        atLeastZero(p.stiffness, element, where, "stiffness");
        atLeastZero(p.dissipation, element, where, "dissipation");
        atLeastZero(p.staticFriction, element, where, "static_friction");
        atLeastZero(p.dynamicFriction, element, where, "dynamic_friction");
        atLeastZero(p.viscousFriction, element, where, "viscous_friction");
    }
    void geometry(const std::string& name, const std::string& element, const SourceLocation& where,
                  const char* what, int kind) {
        const ContactGeometrySpec* g = spec_.findContactGeometry(name);
        if (!g) {
            out_.add(where, element, std::string(what) + ": unknown contact geometry '" + name + "'");
            return;
        }
        if (kind == 0 && g->kind != ContactGeometryKind::Sphere)
            out_.add(where, element, std::string(what) + ": '" + name + "' is not a sphere");
        if (kind == 1 && g->kind != ContactGeometryKind::HalfSpace)
            out_.add(where, element, std::string(what) + ": '" + name + "' is not a half-space");
    }

    void check(const ForceElementSpec& f, const std::string& element) {
        const SourceLocation& at = f.where;
        switch (f.kind) {
            case ForceElementKind::HuntCrossley:
                for (const ContactParametersSpec& p : f.contactParameters) {
                    const SourceLocation& w = p.where.line > 0 ? p.where : at;
                    if (p.geometry.empty()) out_.add(w, element, "contact parameters name no geometry");
                    for (const std::string& g : p.geometry) geometry(g, element, w, "geometry", -1);
                    material(p, element, w);
                }
                positive(f.transitionVelocity, element, at, "transition_velocity");
                break;
            case ForceElementKind::SmoothSphereHalfSpace:
                geometry(f.sphere, element, at, "sphere", 0);
                geometry(f.halfSpace, element, at, "half_space", 1);
                material(f.material, element, at);
                positive(f.transitionVelocity, element, at, "transition_velocity");
                positive(f.constantContactForce, element, at, "constant_contact_force");
                positive(f.hertzSmoothing, element, at, "hertz_smoothing");
                positive(f.huntCrossleySmoothing, element, at, "hunt_crossley_smoothing");
                break;
            case ForceElementKind::Bushing:
            case ForceElementKind::PointToPointSpring:
                segment(f.segment1, element, at, f.kind == ForceElementKind::Bushing ? "frame1" : "body1");
                segment(f.segment2, element, at, f.kind == ForceElementKind::Bushing ? "frame2" : "body2");
                if (!finite(f.frame1.translation) || !finite(f.frame1.orientation) || !finite(f.frame2.translation) ||
                    !finite(f.frame2.orientation))
                    out_.add(at, element, "frames and points must be finite");
                if (f.kind == ForceElementKind::Bushing) {
                    atLeastZero(f.rotationalStiffness, element, at, "rotational_stiffness");
                    atLeastZero(f.translationalStiffness, element, at, "translational_stiffness");
                    atLeastZero(f.rotationalDamping, element, at, "rotational_damping");
                    atLeastZero(f.translationalDamping, element, at, "translational_damping");
                } else {
                    atLeastZero(f.stiffness, element, at, "stiffness");
                    atLeastZero(f.restLength, element, at, "rest_length");
                }
                break;
            case ForceElementKind::CoordinateLimit:
                if (!spec_.findCoordinate(f.coordinate))
                    out_.add(at, element, "unknown coordinate '" + f.coordinate + "'");
                // OpenSim's damping term divides by the stiffness (CoordinateLimitForce::calcLimitForce).
                positive(f.upperStiffness, element, at, "upper_stiffness");
                positive(f.lowerStiffness, element, at, "lower_stiffness");
                positive(f.transition, element, at, "transition");
                atLeastZero(f.damping, element, at, "damping");
                if (!std::isfinite(f.upperLimit) || !std::isfinite(f.lowerLimit))
                    out_.add(at, element, "upper_limit and lower_limit must be finite");
                else if (f.lowerLimit > f.upperLimit)
                    out_.add(at, element, "lower_limit must not exceed upper_limit");
                break;
        }
    }

    const ModelSpec& spec_;
    DiagnosticList& out_;
    std::set<std::string> segments_;
};

}  // namespace

void checkForceElements(const ModelSpec& spec, DiagnosticList& out) { Checker(spec, out).run(); }

}  // namespace sinew
