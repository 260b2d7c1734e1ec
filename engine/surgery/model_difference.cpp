#include "surgery/model_difference.h"

#include <cmath>
#include <cstdio>
#include <array>
#include <functional>

namespace sinew {
namespace {

const char* const kAxisNames[6] = {"rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"};

const char* pathPointKindName(PathPointKind k) {
    switch (k) {
        case PathPointKind::Fixed: return "fixed";
        case PathPointKind::Conditional: return "conditional";
        case PathPointKind::Moving: return "moving";
    }
    return "?";
}

const char* wrapKindName(WrapSurfaceKind k) {
    switch (k) {
        case WrapSurfaceKind::Cylinder: return "cylinder";
        case WrapSurfaceKind::Sphere: return "sphere";
        case WrapSurfaceKind::Ellipsoid: return "ellipsoid";
        case WrapSurfaceKind::Torus: return "torus";
    }
    return "?";
}

std::string unitOf(ParameterDimension d) {
    switch (d) {
        case ParameterDimension::Force: return "N";
        case ParameterDimension::Length: return "m";
        case ParameterDimension::Angle: return "rad";
        case ParameterDimension::Time: return "s";
        case ParameterDimension::PerTime: return "1/s";
        case ParameterDimension::Dimensionless: return "";
    }
    return "";
}

// The unit of y per x: "m/rad"; a plain number when both are the same.
std::string slopeUnit(const std::string& x, const std::string& y) {
    if (x == y) return "";
    if (x.empty()) return y;
    return (y.empty() ? "1" : y) + "/" + x;
}

std::string joinNames(const std::vector<std::string>& names) {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
    return "[" + s + "]";
}

std::string at(const std::string& prefix, const std::string& name) { return prefix.empty() ? name : prefix + " " + name; }

// Collects the changes of one element.
class Element {
public:
    Element(std::vector<ModelChange>& out, std::string kind, std::string name)
        : out_(out), kind_(std::move(kind)), name_(std::move(name)) {}

    void number(const std::string& parameter, double a, double b, const std::string& unit) {
        if (a == b || (std::isnan(a) && std::isnan(b))) return;
        ModelChange c = base(parameter);
        c.before = a;
        c.after = b;
        c.unit = unit;
        out_.push_back(std::move(c));
    }
    template <size_t N>
    void numbers(const std::string& parameter, const std::array<double, N>& a, const std::array<double, N>& b,
                 const std::string& unit) {
        for (size_t i = 0; i < N; ++i) number(parameter + "[" + std::to_string(i) + "]", a[i], b[i], unit);
    }
    void text(const std::string& parameter, const std::string& a, const std::string& b) {
        if (a == b) return;
        ModelChange c = base(parameter);
        c.beforeText = a;
        c.afterText = b;
        out_.push_back(std::move(c));
    }
    void flag(const std::string& parameter, bool a, bool b) { text(parameter, a ? "true" : "false", b ? "true" : "false"); }
    void names(const std::string& parameter, const std::vector<std::string>& a, const std::vector<std::string>& b) {
        if (a != b) text(parameter, joinNames(a), joinNames(b));
    }
    void frame(const std::string& parameter, const FrameSpec& a, const FrameSpec& b) {
        numbers(at(parameter, "translation"), a.translation, b.translation, "m");
        numbers(at(parameter, "orientation"), a.orientation, b.orientation, "rad");
    }

    /// A function y(x): its type, then each of its numbers.
    void function(const std::string& parameter, const FunctionSpec& a, const FunctionSpec& b, const std::string& xUnit,
                  const std::string& yUnit) {
        if (a.kind != b.kind) {
            text(at(parameter, "type"), functionKindName(a.kind), functionKindName(b.kind));
            return;
        }
        auto list = [&](const char* key, const std::vector<double>& x, const std::vector<double>& y,
                        const std::string& unit) {
            if (x.size() != y.size()) {
                number(at(parameter, std::string(key) + " count"), static_cast<double>(x.size()),
                       static_cast<double>(y.size()), "");
                return;
            }
            for (size_t i = 0; i < x.size(); ++i)
                number(at(parameter, std::string(key) + "[" + std::to_string(i) + "]"), x[i], y[i], unit);
        };
        switch (a.kind) {
            case FunctionKind::Constant: number(at(parameter, "value"), a.value, b.value, yUnit); break;
            case FunctionKind::Linear:
                number(at(parameter, "slope"), a.slope, b.slope, slopeUnit(xUnit, yUnit));
                number(at(parameter, "intercept"), a.intercept, b.intercept, yUnit);
                break;
            case FunctionKind::NaturalSpline:
                number(at(parameter, "degree"), a.degree, b.degree, "");
                [[fallthrough]];
            case FunctionKind::Spline:
            case FunctionKind::PiecewiseLinear:
                list("x", a.x, b.x, xUnit);
                list("y", a.y, b.y, yUnit);
                break;
            case FunctionKind::Polynomial:
                // Each power's coefficient has its own unit: plain numbers here.
                list("coefficients", a.coefficients, b.coefficients, "");
                break;
            case FunctionKind::Multiplier:
                number(at(parameter, "scale"), a.scale, b.scale, "");
                if (a.inner.size() == 1 && b.inner.size() == 1)
                    function(at(parameter, "function"), a.inner[0], b.inner[0], xUnit, yUnit);
                else
                    number(at(parameter, "function count"), static_cast<double>(a.inner.size()),
                           static_cast<double>(b.inner.size()), "");
                break;
        }
    }

private:
    ModelChange base(const std::string& parameter) const {
        ModelChange c;
        c.elementKind = kind_;
        c.element = name_;
        c.parameter = parameter;
        return c;
    }
    std::vector<ModelChange>& out_;
    std::string kind_, name_;
};

// Elements matched by name: those of `after` in order (added or compared), then those only in `before`.
template <class T>
void compareNamed(std::vector<ModelChange>& out, const char* kind, const std::vector<T>& before,
                  const std::vector<T>& after, const std::function<void(Element&, const T&, const T&)>& compare) {
    auto find = [](const std::vector<T>& list, const std::string& name) -> const T* {
        for (const T& x : list)
            if (x.name == name) return &x;
        return nullptr;
    };
    auto whole = [&](ModelChange::Kind k, const std::string& name) {
        ModelChange c;
        c.kind = k;
        c.elementKind = kind;
        c.element = name;
        out.push_back(std::move(c));
    };
    for (const T& b : after) {
        if (const T* a = find(before, b.name)) {
            Element e(out, kind, b.name);
            compare(e, *a, b);
        } else {
            whole(ModelChange::Kind::Added, b.name);
        }
    }
    for (const T& a : before)
        if (!find(after, a.name)) whole(ModelChange::Kind::Removed, a.name);
}

std::vector<CoordinateSpec> coordinatesOf(const ModelSpec& spec) {
    std::vector<CoordinateSpec> all;
    for (const auto& j : spec.joints) all.insert(all.end(), j.coordinates.begin(), j.coordinates.end());
    return all;
}

// The unit of a function's argument: that of the coordinate it is a function of.
std::string coordinateUnit(const ModelSpec& spec, const std::string& coordinate) {
    const CoordinateSpec* c = spec.findCoordinate(coordinate);
    return !c ? "" : c->motion == MotionType::Rotational ? "rad" : "m";
}

std::vector<std::string> pointNames(const MuscleSpec& m) {
    std::vector<std::string> names;
    for (const auto& p : m.path) names.push_back(p.name);
    return names;
}

void comparePathPoint(Element& e, const ModelSpec& spec, const PathPointSpec& a, const PathPointSpec& b) {
    const std::string p = "path '" + b.name + "'";
    e.text(at(p, "kind"), pathPointKindName(a.kind), pathPointKindName(b.kind));
    e.text(at(p, "segment"), a.segment, b.segment);
    e.text(at(p, "coordinate"), a.coordinate, b.coordinate);
    if (a.kind != PathPointKind::Moving || b.kind != PathPointKind::Moving) e.numbers(at(p, "location"), a.location, b.location, "m");
    const std::string xUnit = coordinateUnit(spec, b.coordinate);
    if (a.kind == PathPointKind::Conditional && b.kind == PathPointKind::Conditional) {
        e.number(at(p, "range[0]"), a.rangeMin, b.rangeMin, xUnit);
        e.number(at(p, "range[1]"), a.rangeMax, b.rangeMax, xUnit);
    }
    if (a.kind == PathPointKind::Moving && b.kind == PathPointKind::Moving) {
        const char* axes[3] = {"x", "y", "z"};
        for (size_t k = 0; k < 3; ++k) e.function(at(p, std::string("moving ") + axes[k]), a.moving[k], b.moving[k], xUnit, "m");
    }
}

void compareMuscle(Element& e, const ModelSpec& spec, const MuscleSpec& a, const MuscleSpec& b) {
    e.text("model", a.model, b.model);
    e.flag("rigid_tendon", a.rigidTendon, b.rigidTendon);
    // Parameters in b's order, then those only a has; one missing on one side is NaN there.
    auto parameter = [&](const std::string& name) {
        const MuscleParameterInfo* info = findMuscleParameter(name);
        const auto ia = a.parameters.find(name), ib = b.parameters.find(name);
        const double nan = std::numeric_limits<double>::quiet_NaN();
        e.number(name, ia == a.parameters.end() ? nan : ia->second, ib == b.parameters.end() ? nan : ib->second,
                 info ? unitOf(info->dimension) : "");
    };
    for (const auto& [name, value] : b.parameters) parameter(name);
    for (const auto& [name, value] : a.parameters)
        if (!b.parameters.count(name)) parameter(name);
    for (const auto& [name, curve] : b.curves) {
        const auto it = a.curves.find(name);
        if (it == a.curves.end()) {
            e.text("curves " + name, "", curve.ref.empty() ? functionKindName(curve.function.kind) : curve.ref);
            continue;
        }
        e.text("curves " + name, it->second.ref, curve.ref);
        e.function("curves " + name, it->second.function, curve.function, "", "");
    }
    for (const auto& [name, curve] : a.curves)
        if (!b.curves.count(name))
            e.text("curves " + name, curve.ref.empty() ? functionKindName(curve.function.kind) : curve.ref, "");
    e.names("path", pointNames(a), pointNames(b));
    for (const auto& pb : b.path)
        for (const auto& pa : a.path)
            if (pa.name == pb.name) {
                comparePathPoint(e, spec, pa, pb);
                break;
            }
    std::vector<std::string> wa, wb;
    for (const auto& w : a.wraps) wa.push_back(w.surface + " " + std::to_string(w.rangeBegin) + ":" + std::to_string(w.rangeEnd));
    for (const auto& w : b.wraps) wb.push_back(w.surface + " " + std::to_string(w.rangeBegin) + ":" + std::to_string(w.rangeEnd));
    e.names("wraps", wa, wb);
}

void compareJoint(Element& e, const ModelSpec& after, const JointSpec& a, const JointSpec& b) {
    e.text("parent", a.parent, b.parent);
    e.text("child", a.child, b.child);
    e.frame("frame_in_parent", a.frameInParent, b.frameInParent);
    e.frame("frame_in_child", a.frameInChild, b.frameInChild);
    std::vector<std::string> ca, cb;
    for (const auto& c : a.coordinates) ca.push_back(c.name);
    for (const auto& c : b.coordinates) cb.push_back(c.name);
    e.names("coordinates", ca, cb);
    for (size_t k = 0; k < 6; ++k) {
        const TransformAxisSpec &ta = a.transform[k], &tb = b.transform[k];
        e.numbers(at(kAxisNames[k], "axis"), ta.axis, tb.axis, "");
        e.text(at(kAxisNames[k], "coordinate"), ta.coordinate, tb.coordinate);
        e.function(at(kAxisNames[k], "function"), ta.function, tb.function, coordinateUnit(after, tb.coordinate),
                   k < 3 ? "rad" : "m");
    }
}

}  // namespace

std::string ModelChange::str() const {
    std::string s = elementKind + (element.empty() ? "" : " '" + element + "'");
    if (kind == Kind::Added) return s + ": added";
    if (kind == Kind::Removed) return s + ": removed";
    auto value = [&](double v, const std::string& text) {
        if (!text.empty() || std::isnan(v)) return text.empty() ? std::string("(none)") : text;
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.9g", v);
        return std::string(buf) + (unit.empty() ? "" : " " + unit);
    };
    return s + ": " + parameter + " " + value(before, beforeText) + " -> " + value(after, afterText);
}

std::vector<ModelChange> compareModels(const ModelSpec& before, const ModelSpec& after) {
    std::vector<ModelChange> out;
    {
        Element model(out, "model", "");
        model.numbers("gravity", before.gravity, after.gravity, "m/s^2");
        model.number("dynamics joint_limit_stiffness", before.dynamics.jointLimitStiffness,
                     after.dynamics.jointLimitStiffness, "N m");
        model.number("dynamics joint_limit_transition", before.dynamics.jointLimitTransition,
                     after.dynamics.jointLimitTransition, "rad");
        model.number("dynamics joint_damping", before.dynamics.jointDamping, after.dynamics.jointDamping, "N m s/rad");
    }
    compareNamed<SegmentSpec>(out, "segment", before.segments, after.segments,
                              [](Element& e, const SegmentSpec& a, const SegmentSpec& b) {
                                  e.number("mass", a.mass, b.mass, "kg");
                                  e.numbers("mass_center", a.massCenter, b.massCenter, "m");
                                  e.numbers("inertia", a.inertia, b.inertia, "kg m^2");
                                  e.names("meshes", a.meshes, b.meshes);
                              });
    compareNamed<JointSpec>(out, "joint", before.joints, after.joints,
                            [&](Element& e, const JointSpec& a, const JointSpec& b) {
                                compareJoint(e, after, a, b);
                            });
    compareNamed<CoordinateSpec>(out, "coordinate", coordinatesOf(before), coordinatesOf(after),
                                 [](Element& e, const CoordinateSpec& a, const CoordinateSpec& b) {
                                     e.text("motion", a.motion == MotionType::Rotational ? "rotational" : "translational",
                                            b.motion == MotionType::Rotational ? "rotational" : "translational");
                                     const std::string unit = b.motion == MotionType::Rotational ? "rad" : "m";
                                     e.number("default", a.defaultValue, b.defaultValue, unit);
                                     e.number("range[0]", a.rangeMin, b.rangeMin, unit);
                                     e.number("range[1]", a.rangeMax, b.rangeMax, unit);
                                     e.flag("clamped", a.clamped, b.clamped);
                                     e.flag("locked", a.locked, b.locked);
                                 });
    compareNamed<CouplingSpec>(out, "coupling", before.couplings, after.couplings,
                               [&](Element& e, const CouplingSpec& a, const CouplingSpec& b) {
                                   e.text("dependent", a.dependent, b.dependent);
                                   e.text("independent", a.independent, b.independent);
                                   e.function("function", a.function, b.function,
                                              coordinateUnit(after, b.independent), coordinateUnit(after, b.dependent));
                               });
    compareNamed<NamedCurveSpec>(out, "curve", before.curves, after.curves,
                                 [](Element& e, const NamedCurveSpec& a, const NamedCurveSpec& b) {
                                     e.function("function", a.function, b.function, "", "");
                                 });
    compareNamed<WrapSurfaceSpec>(out, "wrap surface", before.wrapSurfaces, after.wrapSurfaces,
                                  [](Element& e, const WrapSurfaceSpec& a, const WrapSurfaceSpec& b) {
                                      e.text("type", wrapKindName(a.kind), wrapKindName(b.kind));
                                      e.text("segment", a.segment, b.segment);
                                      e.frame("frame", a.frame, b.frame);
                                      e.number("radius", a.radius, b.radius, "m");
                                      e.number("length", a.length, b.length, "m");
                                      e.numbers("dimensions", a.dimensions, b.dimensions, "m");
                                      e.number("inner_radius", a.innerRadius, b.innerRadius, "m");
                                      e.number("outer_radius", a.outerRadius, b.outerRadius, "m");
                                      e.text("quadrant", a.quadrant, b.quadrant);
                                      e.flag("active", a.active, b.active);
                                  });
    compareNamed<MuscleSpec>(out, "muscle", before.muscles, after.muscles,
                             [&](Element& e, const MuscleSpec& a, const MuscleSpec& b) { compareMuscle(e, after, a, b); });
    compareNamed<LandmarkSpec>(out, "landmark", before.landmarks, after.landmarks,
                               [](Element& e, const LandmarkSpec& a, const LandmarkSpec& b) {
                                   e.text("segment", a.segment, b.segment);
                                   e.numbers("location", a.location, b.location, "m");
                               });
    compareNamed<MarkerSpec>(out, "marker", before.markers, after.markers,
                             [](Element& e, const MarkerSpec& a, const MarkerSpec& b) {
                                 e.text("segment", a.segment, b.segment);
                                 e.numbers("location", a.location, b.location, "m");
                                 e.flag("fixed", a.fixed, b.fixed);
                             });
    compareNamed<MuscleGroupSpec>(out, "group", before.groups, after.groups,
                                  [](Element& e, const MuscleGroupSpec& a, const MuscleGroupSpec& b) {
                                      e.names("muscles", a.muscles, b.muscles);
                                  });
    return out;
}

}  // namespace sinew
