// Writes a ModelSpec as docs/model-format.md text. Every field is written, in
// a fixed order and layout, so that save -> load -> save is byte-identical;
// numbers are exact (numbers.h), so that load -> save -> load changes nothing.
#include <array>
#include <cctype>
#include <cmath>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "file_units.h"
#include "yaml_force_elements.h"
#include "numbers.h"
#include "yaml_model.h"

namespace sinew::yamlmodel {
// Numbers and scales: the YAML support library (support/numbers.h, support/units.h).
using namespace sinew::yaml;

namespace {

constexpr size_t kWidth = 100;  // a map that fits on one line this wide is written in flow style
const char* const kAxisNames[6] = {"rotation1", "rotation2", "rotation3",
                                   "translation1", "translation2", "translation3"};

/// A value to write: finished text (a scalar or a flow list of scalars), a map, or a list of maps.
struct Out {
    enum Kind { Text, Map, List } kind = Text;
    std::string text;
    std::vector<std::pair<std::string, Out>> entries;
    std::vector<Out> items;
    bool block = false;  ///< a map always one key per line (the big elements: segments, joints, ...)

    static Out scalar(std::string s) { return Out{Text, std::move(s), {}, {}, false}; }
    static Out map(bool block = false) { return Out{Map, {}, {}, {}, block}; }
    static Out list() { return Out{List, {}, {}, {}, false}; }
    Out& add(std::string key, Out value) {
        entries.emplace_back(std::move(key), std::move(value));
        return *this;
    }
};

bool isYamlWord(const std::string& s) {
    std::string lower;
    for (char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    for (const char* w : {"true", "false", "yes", "no", "on", "off", "y", "n", "null"})
        if (lower == w) return true;
    return false;
}

// Names are written bare when no YAML reader could take them for anything
// but text; everything else is double-quoted.
std::string text(const std::string& s) {
    bool plain = !s.empty() && (std::isalnum(static_cast<unsigned char>(s[0])) || s[0] == '_');
    for (char c : s)
        plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' || c == '/');
    double unused = 0;
    if (plain && !isYamlWord(s) && !parseNumber(s, unused)) return s;
    std::string q = "\"";
    for (char c : s) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            q += '\\';
            q += c;
        } else if (c == '\n') {
            q += "\\n";
        } else if (c == '\t') {
            q += "\\t";
        } else if (u < 0x20 || u == 0x7f) {
            const char* hex = "0123456789ABCDEF";
            q += "\\x";
            q += hex[u >> 4];
            q += hex[u & 15];
        } else {
            q += c;
        }
    }
    return q + "\"";
}

Out name(const std::string& s) { return Out::scalar(text(s)); }
Out number(double v, Scale scale = {}) { return Out::scalar(formatInFileUnits(v, scale)); }
Out boolean(bool b) { return Out::scalar(b ? "true" : "false"); }

template <class Numbers>
Out numbers(const Numbers& values, Scale scale = {}) {
    std::string s = "[";
    for (double v : values) s += (s.size() > 1 ? ", " : "") + formatInFileUnits(v, scale);
    return Out::scalar(s + "]");
}

Out names(const std::vector<std::string>& values) {
    std::string s = "[";
    for (const auto& v : values) s += (s.size() > 1 ? ", " : "") + text(v);
    return Out::scalar(s + "]");
}

Out function(const FunctionSpec& f, const FunctionScales& scales) {
    Out m = Out::map();
    switch (f.kind) {
        case FunctionKind::Constant:
            m.add("type", Out::scalar("constant")).add("value", number(f.value, scales.y));
            break;
        case FunctionKind::Linear:
            m.add("type", Out::scalar("linear"))
                .add("slope", number(f.slope, scales.slope))
                .add("intercept", number(f.intercept, scales.y));
            break;
        case FunctionKind::Spline:
            m.add("type", Out::scalar("spline")).add("x", numbers(f.x, scales.x)).add("y", numbers(f.y, scales.y));
            break;
        case FunctionKind::PiecewiseLinear:
            m.add("type", Out::scalar("piecewise_linear")).add("x", numbers(f.x, scales.x)).add("y", numbers(f.y, scales.y));
            break;
        case FunctionKind::Polynomial:
            m.add("type", Out::scalar("polynomial")).add("coefficients", numbers(f.coefficients));
            break;
        case FunctionKind::NaturalSpline:
            m.add("type", Out::scalar("natural_spline"))
                .add("degree", Out::scalar(std::to_string(f.degree)))
                .add("x", numbers(f.x, scales.x))
                .add("y", numbers(f.y, scales.y));
            break;
        case FunctionKind::Multiplier:
            m.add("type", Out::scalar("multiplier")).add("scale", number(f.scale));
            // Without exactly one inner function a multiplier is invalid; write
            // what there is, for the reader to report.
            for (const auto& inner : f.inner) m.add("function", function(inner, scales));
            break;
    }
    return m;
}

Out segment(const SegmentSpec& s) {
    Out m = Out::map(true);
    m.add("name", name(s.name))
        .add("mass", number(s.mass))
        .add("mass_center", numbers(s.massCenter))
        .add("inertia", numbers(s.inertia))
        .add("meshes", names(s.meshes));
    // Only when the meshes are scaled, so that other files write as before.
    if (s.meshScale != Vec3d{1, 1, 1}) m.add("mesh_scale", numbers(s.meshScale));
    return m;
}

Out frame(const FrameSpec& f) {
    Out m = Out::map();
    m.add("translation", numbers(f.translation))
        .add("orientation", numbers(f.orientation, angleScale(true, kRadiansPerDegree)));
    return m;
}

Out coordinate(const CoordinateSpec& c) {
    const Scale scale = coordinateScale(c.motion, kRadiansPerDegree);
    Out m = Out::map();
    m.add("name", name(c.name))
        .add("motion", Out::scalar(c.motion == MotionType::Rotational ? "rotational" : "translational"))
        .add("default", number(c.defaultValue, scale))
        .add("range", numbers(std::array<double, 2>{c.rangeMin, c.rangeMax}, scale))
        .add("clamped", boolean(c.clamped))
        .add("locked", boolean(c.locked));
    return m;
}

Out joint(const JointSpec& j) {
    Out m = Out::map(true);
    m.add("name", name(j.name))
        .add("parent", name(j.parent))
        .add("child", name(j.child))
        .add("frame_in_parent", frame(j.frameInParent))
        .add("frame_in_child", frame(j.frameInChild));
    Out coordinates = Out::list();
    for (const auto& c : j.coordinates) coordinates.items.push_back(coordinate(c));
    m.add("coordinates", coordinates);
    Out transform = Out::map(true);
    for (size_t k = 0; k < 6; ++k) {
        const TransformAxisSpec& t = j.transform[k];
        Out axis = Out::map();
        axis.add("axis", numbers(t.axis));
        if (!t.coordinate.empty()) axis.add("coordinate", name(t.coordinate));
        axis.add("function", function(t.function, transformAxisScales(j, k, kRadiansPerDegree)));
        transform.add(kAxisNames[k], axis);
    }
    m.add("spatial_transform", transform);
    return m;
}

Out coupling(const ModelSpec& spec, const CouplingSpec& c) {
    Out m = Out::map(true);
    m.add("name", name(c.name))
        .add("dependent", name(c.dependent))
        .add("independent", name(c.independent))
        .add("function", function(c.function, couplingScales(spec, c, kRadiansPerDegree)));
    return m;
}

Out curve(const NamedCurveSpec& c) {
    Out m = Out::map(true);
    m.add("name", name(c.name)).add("function", function(c.function, functionScales(false, false, kRadiansPerDegree)));
    return m;
}

Out pathPoint(const ModelSpec& spec, const PathPointSpec& p) {
    Out m = Out::map();
    m.add("name", name(p.name)).add("segment", name(p.segment));
    if (p.kind != PathPointKind::Moving) m.add("location", numbers(p.location));
    if (p.kind == PathPointKind::Conditional) {
        const Scale scale = coordinateScale(spec.findCoordinate(p.coordinate), kRadiansPerDegree);
        Out when = Out::map();
        when.add("coordinate", name(p.coordinate))
            .add("range", numbers(std::array<double, 2>{p.rangeMin, p.rangeMax}, scale));
        m.add("active_when", when);
    } else if (p.kind == PathPointKind::Moving) {
        const FunctionScales scales = movingPointScales(spec, p, kRadiansPerDegree);
        Out moving = Out::map();
        moving.add("coordinate", name(p.coordinate))
            .add("x", function(p.moving[0], scales))
            .add("y", function(p.moving[1], scales))
            .add("z", function(p.moving[2], scales));
        m.add("moving", moving);
    }
    return m;
}

Out muscle(const ModelSpec& spec, const MuscleSpec& mu) {
    Out m = Out::map(true);
    m.add("name", name(mu.name)).add("model", name(mu.model)).add("rigid_tendon", boolean(mu.rigidTendon));
    // Known parameters in their documented order; any others after them, so
    // that a spec built in code is written whole (and the reader names them).
    for (const auto& p : knownMuscleParameters()) {
        const auto it = mu.parameters.find(p.name);
        if (it != mu.parameters.end())
            m.add(p.name, number(it->second, angleScale(p.dimension == ParameterDimension::Angle, kRadiansPerDegree)));
    }
    for (const auto& [key, value] : mu.parameters)
        if (!findMuscleParameter(key)) m.add(text(key), number(value));
    Out curves = Out::map();
    for (const auto& [key, c] : mu.curves)
        curves.add(text(key), c.ref.empty() ? function(c.function, functionScales(false, false, kRadiansPerDegree))
                                            : name(c.ref));
    m.add("curves", curves);
    Out path = Out::list();
    for (const auto& p : mu.path) path.items.push_back(pathPoint(spec, p));
    m.add("path", path);
    if (!mu.wraps.empty()) {
        Out wraps = Out::list();
        for (const auto& w : mu.wraps) {
            Out one = Out::map();
            one.add("surface", name(w.surface))
                .add("range", Out::scalar("[" + std::to_string(w.rangeBegin) + ", " + std::to_string(w.rangeEnd) + "]"));
            wraps.items.push_back(one);
        }
        m.add("wraps", wraps);
    }
    return m;
}

Out wrapSurface(const WrapSurfaceSpec& w) {
    static const char* const types[] = {"cylinder", "sphere", "ellipsoid", "torus"};
    Out m = Out::map(true);
    m.add("name", name(w.name))
        .add("type", Out::scalar(types[static_cast<int>(w.kind)]))
        .add("segment", name(w.segment))
        .add("frame", frame(w.frame));
    switch (w.kind) {
        case WrapSurfaceKind::Cylinder: m.add("radius", number(w.radius)).add("length", number(w.length)); break;
        case WrapSurfaceKind::Sphere: m.add("radius", number(w.radius)); break;
        case WrapSurfaceKind::Ellipsoid: m.add("dimensions", numbers(w.dimensions)); break;
        case WrapSurfaceKind::Torus:
            m.add("inner_radius", number(w.innerRadius)).add("outer_radius", number(w.outerRadius));
            break;
    }
    m.add("quadrant", name(w.quadrant)).add("active", boolean(w.active));
    return m;
}

Out landmark(const LandmarkSpec& l) {
    Out m = Out::map();
    m.add("name", name(l.name)).add("segment", name(l.segment)).add("location", numbers(l.location));
    return m;
}

Out marker(const MarkerSpec& k) {
    Out m = Out::map();
    m.add("name", name(k.name))
        .add("segment", name(k.segment))
        .add("location", numbers(k.location))
        .add("fixed", boolean(k.fixed));
    return m;
}

Out group(const MuscleGroupSpec& g) {
    Out m = Out::map();
    m.add("name", name(g.name)).add("muscles", names(g.muscles));
    return m;
}

// A non-muscle actuator: its type's keys only; unbounded controls are left out
// (every number of the format is finite).
Out actuator(const ActuatorSpec& a) {
    Out m = Out::map();
    m.add("name", name(a.name)).add("type", Out::scalar(actuatorKindName(a.kind)));
    switch (a.kind) {
        case ActuatorKind::Coordinate: m.add("coordinate", name(a.coordinate)); break;
        case ActuatorKind::Point:
            m.add("body", name(a.body))
                .add("point", numbers(a.point))
                .add("direction", numbers(a.direction))
                .add("point_is_global", boolean(a.pointIsGlobal))
                .add("force_is_global", boolean(a.forceIsGlobal));
            break;
        case ActuatorKind::Torque:
            m.add("body_a", name(a.bodyA));
            if (!a.bodyB.empty()) m.add("body_b", name(a.bodyB));
            m.add("axis", numbers(a.axis)).add("torque_is_global", boolean(a.torqueIsGlobal));
            break;
    }
    m.add("optimal_force", number(a.optimalForce));
    if (std::isfinite(a.minControl)) m.add("min_control", number(a.minControl));
    if (std::isfinite(a.maxControl)) m.add("max_control", number(a.maxControl));
    return m;
}

Out control(const ControlSpec& c) {
    Out m = Out::map();
    m.add("target", name(c.target));
    if (!c.controller.empty()) m.add("controller", name(c.controller));
    m.add("function", function(c.function, functionScales(false, false, kRadiansPerDegree)));
    return m;
}

// Contact geometry and force elements (yaml_force_elements.h): SI in the spec,
// angles and per-angle quantities in degrees in the file.
const Scale kDegrees{kRadiansPerDegree, false}, kPerDegree{kRadiansPerDegree, true};

Out contactGeometry(const ContactGeometrySpec& g) {
    Out o = Out::map();
    o.add("name", name(g.name))
        .add("type", Out::scalar(g.kind == ContactGeometryKind::Sphere ? "sphere" : "half_space"))
        .add("segment", name(g.segment))
        .add("location", numbers(g.frame.translation))
        .add("orientation", numbers(g.frame.orientation, kDegrees));
    if (g.kind == ContactGeometryKind::Sphere) o.add("radius", number(g.radius));
    return o;
}

void material(Out& o, const ContactParametersSpec& p) {
    o.add("stiffness", number(p.stiffness))
        .add("dissipation", number(p.dissipation))
        .add("static_friction", number(p.staticFriction))
        .add("dynamic_friction", number(p.dynamicFriction))
        .add("viscous_friction", number(p.viscousFriction));
}

Out attachment(const std::string& segment, const FrameSpec& f, bool point) {
    Out o = Out::map();
    o.add("segment", name(segment));
    if (point) return o.add("location", numbers(f.translation));
    return o.add("translation", numbers(f.translation)).add("orientation", numbers(f.orientation, kDegrees));
}

Out forceElement(const ModelSpec& spec, const ForceElementSpec& f) {
    Out o = Out::map(true);
    o.add("name", name(f.name)).add("type", Out::scalar(forceElementKindName(f.kind)));
    switch (f.kind) {
        case ForceElementKind::HuntCrossley: {
            o.add("transition_velocity", number(f.transitionVelocity));
            Out list = Out::list();
            for (const ContactParametersSpec& p : f.contactParameters) {
                Out m = Out::map();
                m.add("geometry", names(p.geometry));
                material(m, p);
                list.items.push_back(m);
            }
            o.add("contact_parameters", list);
            break;
        }
        case ForceElementKind::SmoothSphereHalfSpace:
            o.add("sphere", name(f.sphere)).add("half_space", name(f.halfSpace));
            material(o, f.material);
            o.add("transition_velocity", number(f.transitionVelocity))
                .add("constant_contact_force", number(f.constantContactForce))
                .add("hertz_smoothing", number(f.hertzSmoothing))
                .add("hunt_crossley_smoothing", number(f.huntCrossleySmoothing));
            break;
        case ForceElementKind::Bushing:
            o.add("frame1", attachment(f.segment1, f.frame1, false))
                .add("frame2", attachment(f.segment2, f.frame2, false))
                .add("rotational_stiffness", numbers(f.rotationalStiffness, kPerDegree))
                .add("translational_stiffness", numbers(f.translationalStiffness))
                .add("rotational_damping", numbers(f.rotationalDamping, kPerDegree))
                .add("translational_damping", numbers(f.translationalDamping));
            break;
        case ForceElementKind::PointToPointSpring:
            o.add("point1", attachment(f.segment1, f.frame1, true))
                .add("point2", attachment(f.segment2, f.frame2, true))
                .add("stiffness", number(f.stiffness))
                .add("rest_length", number(f.restLength));
            break;
        case ForceElementKind::CoordinateLimit: {
            const bool angle = limitIsRotational(spec, f);
            const Scale q = angle ? kDegrees : Scale{}, k = angle ? kPerDegree : Scale{};
            o.add("coordinate", name(f.coordinate))
                .add("upper_stiffness", number(f.upperStiffness, k))
                .add("upper_limit", number(f.upperLimit, q))
                .add("lower_stiffness", number(f.lowerStiffness, k))
                .add("lower_limit", number(f.lowerLimit, q))
                .add("damping", number(f.damping, k))
                .add("transition", number(f.transition, q));
            break;
        }
    }
    return o;
}

Out pointOnLine(const PointOnLineConstraintSpec& c) {
    Out o = Out::map();
    o.add("name", name(c.name))
        .add("line_segment", name(c.lineSegment))
        .add("line_direction", numbers(c.lineDirection))
        .add("point_on_line", numbers(c.pointOnLine))
        .add("follower_segment", name(c.followerSegment))
        .add("point_on_follower", numbers(c.pointOnFollower));
    return o;
}

template <class T, class Make>
Out listOf(const std::vector<T>& elements, Make make) {
    Out l = Out::list();
    for (const auto& e : elements) l.items.push_back(make(e));
    return l;
}

std::string flow(const Out& v) {
    if (v.kind == Out::Text) return v.text;
    std::string s = v.kind == Out::Map ? "{" : "[";
    if (v.kind == Out::Map)
        for (const auto& [key, value] : v.entries) s += (s.size() > 1 ? ", " : "") + key + ": " + flow(value);
    else
        for (const auto& item : v.items) s += (s.size() > 1 ? ", " : "") + flow(item);
    return s + (v.kind == Out::Map ? "}" : "]");
}

class Emitter {
public:
    explicit Emitter(std::ostream& out) : out_(out) {}

    /// Writes `v` at `indent`, after `prefix` ("key: " or "- ").
    void emit(size_t indent, const std::string& prefix, const Out& v) {
        const bool isEmpty = (v.kind == Out::Map && v.entries.empty()) || (v.kind == Out::List && v.items.empty());
        if (v.kind == Out::Text || isEmpty ||
            (v.kind == Out::Map && !v.block && indent + prefix.size() + flow(v).size() <= kWidth)) {
            line(indent, prefix + flow(v));
            return;
        }
        // Block style. Under "- " the first entry shares the dash's line.
        const bool dash = prefix == "- ";
        if (dash)
            lead_ = std::string(indent, ' ') + prefix;
        else
            line(indent, prefix.substr(0, prefix.size() - 1));  // "key:" without the trailing space
        const size_t inner = indent + 2;
        if (v.kind == Out::Map)
            for (const auto& [key, value] : v.entries) emit(inner, key + ": ", value);
        else
            for (const auto& item : v.items) emit(inner, "- ", item);
    }

    void comment(const std::string& s) { out_ << "# " << s << '\n'; }

private:
    void line(size_t indent, const std::string& s) {
        out_ << (lead_.empty() ? std::string(indent, ' ') : lead_) << s << '\n';
        lead_.clear();
    }

    std::ostream& out_;
    std::string lead_;
};

}  // namespace

void writeModel(const ModelSpec& spec, std::ostream& out) {
    Out units = Out::map();
    units.add("angle", Out::scalar("degrees"))
        .add("length", Out::scalar("meters"))
        .add("mass", Out::scalar("kilograms"))
        .add("force", Out::scalar("newtons"))
        .add("time", Out::scalar("seconds"));

    Out root = Out::map(true);
    root.add("sinew_model", Out::scalar("1"))
        .add("name", name(spec.name))
        .add("credits", name(spec.credits))
        .add("units", units)
        .add("gravity", numbers(spec.gravity))
        .add("dynamics", Out::map()
                             .add("joint_limit_stiffness", number(spec.dynamics.jointLimitStiffness))
                             .add("joint_limit_transition",
                                  number(spec.dynamics.jointLimitTransition, Scale{kRadiansPerDegree, false}))
                             .add("joint_damping", number(spec.dynamics.jointDamping, Scale{kRadiansPerDegree, true})))
        .add("segments", listOf(spec.segments, segment))
        .add("joints", listOf(spec.joints, joint))
        .add("couplings", listOf(spec.couplings, [&](const CouplingSpec& c) { return coupling(spec, c); }))
        .add("curves", listOf(spec.curves, curve));
    // Written only when there are some, so that files without wrapping read as before.
    if (!spec.wrapSurfaces.empty()) root.add("wrap_surfaces", listOf(spec.wrapSurfaces, wrapSurface));
    root.add("muscles", listOf(spec.muscles, [&](const MuscleSpec& m) { return muscle(spec, m); }))
        .add("landmarks", listOf(spec.landmarks, landmark))
        .add("groups", listOf(spec.groups, group));
    // Last, and only when there are some, so that files without markers read and write as before.
    if (!spec.markers.empty()) root.add("markers", listOf(spec.markers, marker));
    if (!spec.actuators.empty()) root.add("actuators", listOf(spec.actuators, actuator));
    if (!spec.controls.empty()) root.add("controls", listOf(spec.controls, control));
    // Likewise for contact and force elements (forward dynamics only).
    if (!spec.contactGeometry.empty()) root.add("contact_geometry", listOf(spec.contactGeometry, contactGeometry));
    if (!spec.forceElements.empty())
        root.add("force_elements",
                 listOf(spec.forceElements, [&](const ForceElementSpec& f) { return forceElement(spec, f); }));
    if (!spec.pointOnLineConstraints.empty())
        root.add("point_on_line_constraints", listOf(spec.pointOnLineConstraints, pointOnLine));

    Emitter e(out);
    e.comment("Sinew model, format version 1 (docs/model-format.md).");
    e.comment("Units: angles in degrees; lengths in meters, masses in kilograms, forces in newtons, times in seconds.");
    for (const auto& [key, value] : root.entries) e.emit(0, key + ": ", value);
}

}  // namespace sinew::yamlmodel
