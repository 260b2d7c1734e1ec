#include "spec/validate.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "spec/model_error.h"

namespace sinew {
namespace {

const char* const kGround = "ground";
const char* const kAxisNames[6] = {"rotation1", "rotation2", "rotation3",
                                   "translation1", "translation2", "translation3"};

std::string num(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

// Files hold degrees, so a message in radians would not match what the user wrote.
std::string inUnits(double v, MotionType motion) {
    return motion == MotionType::Rotational ? num(v * (180.0 / M_PI)) + " degrees" : num(v) + " m";
}

std::string rangeText(double lo, double hi, MotionType motion) {
    const bool deg = motion == MotionType::Rotational;
    const double k = deg ? 180.0 / M_PI : 1.0;
    return "[" + num(lo * k) + ", " + num(hi * k) + "] " + (deg ? "degrees" : "m");
}

template <size_t N>
bool allFinite(const std::array<double, N>& v) {
    for (double x : v)
        if (!std::isfinite(x)) return false;
    return true;
}

template <size_t N>
std::string listText(const std::array<double, N>& v) {
    std::string s = "[";
    for (size_t i = 0; i < N; ++i) s += (i ? ", " : "") + num(v[i]);
    return s + "]";
}

bool known(const SourceLocation& w) { return w.line > 0 || !w.file.empty(); }

const SourceLocation& either(const SourceLocation& preferred, const SourceLocation& fallback) {
    return known(preferred) ? preferred : fallback;
}

// An unnamed element still needs a label the user can find.
std::string label(const std::string& kind, const std::string& name, size_t index) {
    return name.empty() ? kind + " #" + std::to_string(index + 1) : kind + " '" + printable(name) + "'";
}

// "" for text of printable characters; else which control character it holds.
// A NUL would cut the name short wherever it is passed on as a C string (Simbody,
// file names, messages), and the others print as nothing or move the cursor.
std::string controlCharacter(const std::string& text) {
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x20 || c == 0x7F) {
            char buf[48];
            std::snprintf(buf, sizeof buf, c == 0 ? "a NUL character" : "a control character (0x%02X)", c);
            return buf;
        }
    }
    return "";
}

// Reports empty, repeated and unprintable names within one category. The
// names are the spec's own (it outlives this), so a model of a million
// landmarks costs a view and a line each, not a copy of every name and file.
class UniqueNames {
public:
    explicit UniqueNames(DiagnosticList& out) : out_(out) {}
    void add(const std::string& name, const std::string& element, const SourceLocation& where) {
        if (name.empty()) {
            out_.add(where, element, "name is empty");
            return;
        }
        if (const std::string bad = controlCharacter(name); !bad.empty()) out_.add(where, element, "name contains " + bad);
        const auto r = first_.emplace(name, where.line);
        if (!r.second)
            out_.add(where, element,
                     "duplicate name" + (r.first->second > 0
                                             ? " (first defined at line " + std::to_string(r.first->second) + ")"
                                             : std::string()));
    }

private:
    DiagnosticList& out_;
    std::unordered_map<std::string_view, int> first_;
};

}  // namespace

void checkMuscleParameter(const std::string& key, double value, const SourceLocation& where,
                          const std::string& element, DiagnosticList& out) {
    const MuscleParameterInfo* info = findMuscleParameter(key);
    if (!info) {
        std::string knownNames;
        for (const auto& p : knownMuscleParameters()) knownNames += (knownNames.empty() ? "" : ", ") + std::string(p.name);
        out.add(where, element, "unknown parameter '" + key + "' (known: " + knownNames + ")");
    } else if (!std::isfinite(value)) {
        out.add(where, element, key + " must be finite, got " + num(value));
    } else if (info->dimension == ParameterDimension::Angle) {
        // cos(pennation) scales fiber force onto the tendon; at 90 degrees none is transmitted.
        if (value < 0 || value >= M_PI / 2)
            out.add(where, element, key + " must be in [0, 90) degrees, got " + inUnits(value, MotionType::Rotational));
    } else if (info->mustBePositive && !(value > 0)) {
        out.add(where, element, key + " must be > 0, got " + num(value));
    } else if (!info->mustBePositive && !info->mayBeNegative && value < 0) {
        out.add(where, element, key + " must be >= 0, got " + num(value));
    }
}

void checkFunction(const FunctionSpec& f, const std::string& element, const std::string& what,
                   const SourceLocation& owner, DiagnosticList& out) {
    const SourceLocation& where = either(f.where, owner);
    auto bad = [&](const std::string& m) { out.add(where, element, what + ": " + m); };
    switch (f.kind) {
        case FunctionKind::Constant:
            if (!std::isfinite(f.value)) bad("constant value must be finite, got " + num(f.value));
            break;
        case FunctionKind::Linear:
            if (!std::isfinite(f.slope) || !std::isfinite(f.intercept))
                bad("linear slope and intercept must be finite, got " + num(f.slope) + " and " + num(f.intercept));
            break;
        case FunctionKind::Spline:
        case FunctionKind::PiecewiseLinear:
        case FunctionKind::NaturalSpline: {
            const std::string kind = f.kind == FunctionKind::Spline            ? "spline"
                                     : f.kind == FunctionKind::PiecewiseLinear ? "piecewise linear function"
                                                                               : "natural spline";
            if (f.kind == FunctionKind::NaturalSpline &&
                (f.degree < 1 || f.degree > 7 || f.degree % 2 == 0 || f.x.size() <= size_t((f.degree + 1) / 2)))
                bad("natural spline degree must be 1, 3, 5 or 7, with more knots than (degree + 1) / 2; got degree " +
                    std::to_string(f.degree) + " and " + std::to_string(f.x.size()) + " knots");
            if (f.x.size() != f.y.size())
                bad(kind + " has " + std::to_string(f.x.size()) + " x values but " + std::to_string(f.y.size()) +
                    " y values");
            else if (f.x.size() < 2)
                bad(kind + " needs at least 2 knots, got " + std::to_string(f.x.size()));
            bool finite = true;
            for (const auto* v : {&f.x, &f.y})
                for (size_t i = 0; i < v->size() && finite; ++i)
                    if (!std::isfinite((*v)[i])) {
                        bad(kind + " " + (v == &f.x ? "x" : "y") + "[" + std::to_string(i) +
                            "] must be finite, got " + num((*v)[i]));
                        finite = false;
                    }
            if (!finite) break;
            for (size_t i = 1; i < f.x.size(); ++i)
                if (!(f.x[i] > f.x[i - 1])) {
                    bad(kind + " x must be strictly increasing, but x[" + std::to_string(i) + "] <= x[" +
                        std::to_string(i - 1) + "] (counting from 0)");
                    break;
                }
            break;
        }
        case FunctionKind::Polynomial:
            if (f.coefficients.empty()) bad("polynomial needs at least one coefficient");
            for (size_t i = 0; i < f.coefficients.size(); ++i)
                if (!std::isfinite(f.coefficients[i])) {
                    bad("polynomial coefficients[" + std::to_string(i) + "] must be finite, got " +
                        num(f.coefficients[i]));
                    break;
                }
            break;
        case FunctionKind::Multiplier:
            if (!std::isfinite(f.scale)) bad("multiplier scale must be finite, got " + num(f.scale));
            if (f.inner.size() != 1)
                bad("multiplier needs exactly one inner function, got " + std::to_string(f.inner.size()));
            else
                checkFunction(f.inner[0], element, what, where, out);
            break;
    }
}

namespace {

class Validator {
public:
    explicit Validator(const ModelSpec& spec) : spec_(spec) {
        for (const auto& s : spec.segments) segments_.insert(s.name);
        for (const auto& j : spec.joints)
            for (const auto& c : j.coordinates) coordinates_.emplace(c.name, &c);
        for (const auto& c : spec.curves) curves_.insert(c.name);
        for (const auto& m : spec.muscles) muscles_.insert(m.name);
    }

    void checkDynamics() {
        const DynamicsSpec& d = spec_.dynamics;
        const SourceLocation at = d.where.file.empty() ? SourceLocation{spec_.sourceFile, d.where.line} : d.where;
        auto check = [&](double v, bool positive, const char* key) {
            if (!std::isfinite(v) || v < 0 || (positive && v == 0))
                out_.add(at, "dynamics", std::string(key) + (positive ? " must be > 0" : " must be >= 0") +
                                             ", got " + num(v));
        };
        check(d.jointLimitStiffness, false, "joint_limit_stiffness");
        check(d.jointLimitTransition, true, "joint_limit_transition");
        check(d.jointDamping, false, "joint_damping");
    }

    void run() {
        if (!allFinite(spec_.gravity))
            out_.add({spec_.sourceFile, 0}, "gravity", "must be finite, got " + listText(spec_.gravity));
        checkDynamics();
        checkSegments();
        checkJoints();
        checkTree();
        checkCouplings();
        checkCurves();
        checkMuscles();
        checkLandmarks();
        checkMarkers();
        checkGroups();
        checkWrapSurfaces();
        out_.throwIfAny();
    }

private:
    bool isSegment(const std::string& name) const { return segments_.count(name) > 0; }
    const CoordinateSpec* coordinate(const std::string& name) const {
        const auto it = coordinates_.find(name);
        return it == coordinates_.end() ? nullptr : it->second;
    }

    void checkSegments() {
        UniqueNames names(out_);
        for (size_t i = 0; i < spec_.segments.size(); ++i) {
            const SegmentSpec& s = spec_.segments[i];
            const std::string element = label("segment", s.name, i);
            names.add(s.name, element, s.where);
            if (s.name == kGround)
                out_.add(s.where, element, "'ground' is the reserved name of the fixed frame, not a segment");
            if (!std::isfinite(s.mass))
                out_.add(s.where, element, "mass must be finite, got " + num(s.mass));
            else if (s.mass < 0)
                out_.add(s.where, element, "mass must be >= 0, got " + num(s.mass));
            if (!allFinite(s.massCenter))
                out_.add(s.where, element, "mass_center must be finite, got " + listText(s.massCenter));
            if (!allFinite(s.inertia))
                out_.add(s.where, element, "inertia must be finite, got " + listText(s.inertia));
            for (const auto& mesh : s.meshes)
                if (mesh.empty())
                    out_.add(s.where, element, "a mesh file name is empty");
                else if (const std::string bad = controlCharacter(mesh); !bad.empty())
                    out_.add(s.where, element, "a mesh file name contains " + bad);
        }
    }

    void checkJoints() {
        UniqueNames names(out_), coordinateNames(out_);
        for (size_t i = 0; i < spec_.joints.size(); ++i) {
            const JointSpec& j = spec_.joints[i];
            const std::string element = label("joint", j.name, i);
            names.add(j.name, element, j.where);
            if (j.parent.empty())
                out_.add(j.where, element, "parent is empty");
            else if (j.parent != kGround && !isSegment(j.parent))
                out_.add(j.where, element, "unknown parent segment '" + j.parent + "'");
            if (j.child.empty())
                out_.add(j.where, element, "child is empty");
            else if (j.child == kGround)
                out_.add(j.where, element, "child cannot be ground");
            else if (!isSegment(j.child))
                out_.add(j.where, element, "unknown child segment '" + j.child + "'");
            else if (j.child == j.parent)
                out_.add(j.where, element, "parent and child are the same segment '" + j.child + "'");
            for (const auto* frame : {&j.frameInParent, &j.frameInChild})
                if (!allFinite(frame->translation) || !allFinite(frame->orientation))
                    out_.add(j.where, element,
                             std::string(frame == &j.frameInParent ? "frame_in_parent" : "frame_in_child") +
                                 " must be finite");
            for (size_t c = 0; c < j.coordinates.size(); ++c)
                checkCoordinate(j.coordinates[c], c, coordinateNames);
            for (size_t k = 0; k < 6; ++k) checkTransformAxis(j, element, k);
        }
    }

    void checkCoordinate(const CoordinateSpec& c, size_t index, UniqueNames& names) {
        const std::string element = label("coordinate", c.name, index);
        names.add(c.name, element, c.where);
        if (!std::isfinite(c.defaultValue) || !std::isfinite(c.rangeMin) || !std::isfinite(c.rangeMax))
            out_.add(c.where, element, "default and range must be finite, got default " + num(c.defaultValue) +
                                           ", range [" + num(c.rangeMin) + ", " + num(c.rangeMax) + "]");
        else if (c.rangeMin > c.rangeMax)
            out_.add(c.where, element, "range min must be <= max, got " + rangeText(c.rangeMin, c.rangeMax, c.motion));
        else if (c.clamped && (c.defaultValue < c.rangeMin || c.defaultValue > c.rangeMax))
            out_.add(c.where, element,
                     "default " + inUnits(c.defaultValue, c.motion) + " is outside its clamped range " +
                         rangeText(c.rangeMin, c.rangeMax, c.motion));
    }

    void checkTransformAxis(const JointSpec& j, const std::string& element, size_t k) {
        const TransformAxisSpec& t = j.transform[k];
        const SourceLocation& where = either(t.where, j.where);
        const std::string axisName = kAxisNames[k];
        const double norm2 = t.axis[0] * t.axis[0] + t.axis[1] * t.axis[1] + t.axis[2] * t.axis[2];
        if (!allFinite(t.axis) || !(norm2 > 0))
            out_.add(where, element, axisName + ": axis must be finite and non-zero, got " + listText(t.axis));
        if (!t.coordinate.empty()) {
            bool own = false;
            for (const auto& c : j.coordinates) own = own || c.name == t.coordinate;
            if (!own)
                out_.add(where, element,
                         axisName + (coordinate(t.coordinate)
                                         ? ": coordinate '" + t.coordinate + "' belongs to another joint"
                                         : ": unknown coordinate '" + t.coordinate + "'"));
        }
        checkFunction(t.function, element, axisName + " function", where, out_);
    }

    // With one parent joint per segment, following parents from any segment
    // either reaches ground, stops at a problem reported elsewhere, or loops.
    void checkTree() {
        std::map<std::string, size_t> parentJoint;
        for (size_t i = 0; i < spec_.joints.size(); ++i) {
            const JointSpec& j = spec_.joints[i];
            if (!isSegment(j.child)) continue;
            const auto r = parentJoint.emplace(j.child, i);
            if (!r.second)
                out_.add(j.where, label("joint", j.name, i),
                         "segment '" + j.child + "' is already the child of joint '" +
                             spec_.joints[r.first->second].name + "'; a segment is the child of exactly one joint");
        }
        for (size_t i = 0; i < spec_.segments.size(); ++i) {
            const SegmentSpec& s = spec_.segments[i];
            if (!s.name.empty() && s.name != kGround && !parentJoint.count(s.name))
                out_.add(s.where, label("segment", s.name, i),
                         "is not the child of any joint, so it is not connected to ground");
        }

        enum State { Unseen, OnWalk, Done };
        std::map<std::string, State> state;
        for (const auto& start : spec_.segments) {
            std::vector<std::string> walk;
            std::string s = start.name;
            while (state[s] != Done) {
                if (state[s] == OnWalk) {
                    reportCycle(walk, s, parentJoint);
                    break;
                }
                const auto it = parentJoint.find(s);
                if (it == parentJoint.end()) break;
                state[s] = OnWalk;
                walk.push_back(s);
                const JointSpec& j = spec_.joints[it->second];
                if (j.parent == kGround || !isSegment(j.parent) || j.parent == j.child) break;
                s = j.parent;
            }
            for (const auto& w : walk) state[w] = Done;
        }
    }

    void reportCycle(const std::vector<std::string>& walk, const std::string& repeated,
                     const std::map<std::string, size_t>& parentJoint) {
        std::vector<size_t> joints;
        bool in = false;
        for (const auto& s : walk) {
            in = in || s == repeated;
            if (in) joints.push_back(parentJoint.at(s));
        }
        // Start at the joint that comes first in the file, so the message does
        // not depend on which segment the walk happened to start from.
        size_t first = 0;
        for (size_t i = 1; i < joints.size(); ++i)
            if (joints[i] < joints[first]) first = i;
        std::string chain;
        for (size_t i = 0; i <= joints.size(); ++i)
            chain += (i ? " -> " : "") + spec_.joints[joints[(first + i) % joints.size()]].name;
        const JointSpec& j = spec_.joints[joints[first]];
        out_.add(j.where, label("joint", j.name, joints[first]),
                 "joints form a cycle that never reaches ground (each joint's parent is the next one's child): " +
                     chain);
    }

    void checkCouplings() {
        std::map<std::string, size_t> drivenBy;
        for (size_t i = 0; i < spec_.couplings.size(); ++i)
            if (coordinate(spec_.couplings[i].dependent)) drivenBy.emplace(spec_.couplings[i].dependent, i);

        UniqueNames names(out_);
        for (size_t i = 0; i < spec_.couplings.size(); ++i) {
            const CouplingSpec& c = spec_.couplings[i];
            const std::string element = label("coupling", c.name, i);
            names.add(c.name, element, c.where);
            const bool dependentOk = checkCoordinateRef(c.dependent, "dependent", element, c.where);
            const bool independentOk = checkCoordinateRef(c.independent, "independent", element, c.where);
            if (dependentOk && independentOk && c.dependent == c.independent)
                out_.add(c.where, element, "dependent and independent are the same coordinate '" + c.dependent + "'");
            else if (independentOk && drivenBy.count(c.independent))
                out_.add(c.where, element,
                         "independent coordinate '" + c.independent + "' is itself the dependent of coupling '" +
                             spec_.couplings[drivenBy.at(c.independent)].name + "'");
            if (dependentOk && drivenBy.at(c.dependent) != i)
                out_.add(c.where, element,
                         "coordinate '" + c.dependent + "' is already the dependent of coupling '" +
                             spec_.couplings[drivenBy.at(c.dependent)].name + "'");
            checkFunction(c.function, element, "function", c.where, out_);
        }
    }

    bool checkCoordinateRef(const std::string& name, const std::string& role, const std::string& element,
                            const SourceLocation& where) {
        if (name.empty())
            out_.add(where, element, role + " coordinate is empty");
        else if (!coordinate(name))
            out_.add(where, element, "unknown " + role + " coordinate '" + name + "'");
        else
            return true;
        return false;
    }

    void checkCurves() {
        UniqueNames names(out_);
        for (size_t i = 0; i < spec_.curves.size(); ++i) {
            const NamedCurveSpec& c = spec_.curves[i];
            const std::string element = label("curve", c.name, i);
            names.add(c.name, element, c.where);
            checkFunction(c.function, element, "function", c.where, out_);
        }
    }

    void checkMuscles() {
        UniqueNames names(out_);
        for (size_t i = 0; i < spec_.muscles.size(); ++i) {
            const MuscleSpec& m = spec_.muscles[i];
            const std::string element = label("muscle", m.name, i);
            names.add(m.name, element, m.where);
            if (m.model.empty()) out_.add(m.where, element, "model is empty (it names a muscle-model plugin)");
            checkParameters(m, element);
            for (const auto& [key, curve] : m.curves) {
                if (key.empty()) {
                    out_.add(m.where, element, "a curve has an empty name");
                } else if (const std::string bad = controlCharacter(key); !bad.empty()) {
                    out_.add(m.where, element, "a curve name contains " + bad);
                } else if (!curve.ref.empty()) {
                    if (!curves_.count(curve.ref))
                        out_.add(either(curve.function.where, m.where), element,
                                 "curve '" + key + "': unknown model curve '" + curve.ref + "'");
                } else {
                    checkFunction(curve.function, element, "curve '" + key + "'", m.where, out_);
                }
            }
            if (m.path.size() < 2)
                out_.add(m.where, element,
                         "path has " + std::to_string(m.path.size()) + " point(s); a muscle path needs at least 2");
            UniqueNames pointNames(out_);
            for (size_t p = 0; p < m.path.size(); ++p) checkPathPoint(m.path[p], element, p, pointNames);
            for (const PathWrapSpec& w : m.wraps) {
                const SourceLocation& where = either(w.where, m.where);
                if (!spec_.findWrapSurface(w.surface))
                    out_.add(where, element, "wraps over unknown wrap surface '" + w.surface + "'");
                const int n = static_cast<int>(m.path.size());
                const auto badIndex = [n](int i) { return i != -1 && (i < 1 || i > n); };
                if (badIndex(w.rangeBegin) || badIndex(w.rangeEnd) ||
                    (w.rangeBegin != -1 && w.rangeEnd != -1 && w.rangeBegin > w.rangeEnd))
                    out_.add(where, element,
                             "wrap over '" + w.surface + "': range [" + std::to_string(w.rangeBegin) + ", " +
                                 std::to_string(w.rangeEnd) + "] must be 1-based point indices (or -1) in order, of " +
                                 std::to_string(n) + " points");
            }
        }
    }

    void checkParameters(const MuscleSpec& m, const std::string& element) {
        for (const auto& [key, value] : m.parameters) {
            const auto w = m.parameterWhere.find(key);
            const SourceLocation& where = w == m.parameterWhere.end() ? m.where : either(w->second, m.where);
            checkMuscleParameter(key, value, where, element, out_);
        }
        for (const char* required : {"max_isometric_force", "optimal_fiber_length", "tendon_slack_length"})
            if (!m.parameters.count(required))
                out_.add(m.where, element, std::string("missing required parameter '") + required + "'");
    }

    void checkPathPoint(const PathPointSpec& p, const std::string& muscle, size_t index, UniqueNames& names) {
        const std::string element = muscle + " " + label("point", p.name, index);
        names.add(p.name, element, p.where);
        checkSegmentRef(p.segment, element, p.where);
        if (p.kind != PathPointKind::Moving && !allFinite(p.location))
            out_.add(p.where, element, "location must be finite, got " + listText(p.location));
        if (p.kind == PathPointKind::Fixed) return;

        const CoordinateSpec* c = nullptr;
        if (p.coordinate.empty())
            out_.add(p.where, element, "coordinate is empty");
        else if (!(c = coordinate(p.coordinate)))
            out_.add(p.where, element, "unknown coordinate '" + p.coordinate + "'");
        if (p.kind == PathPointKind::Conditional) {
            const MotionType motion = c ? c->motion : MotionType::Rotational;
            if (!std::isfinite(p.rangeMin) || !std::isfinite(p.rangeMax))
                out_.add(p.where, element,
                         "active_when range must be finite, got [" + num(p.rangeMin) + ", " + num(p.rangeMax) + "]");
            else if (p.rangeMin > p.rangeMax)
                out_.add(p.where, element,
                         "active_when range min must be <= max, got " + rangeText(p.rangeMin, p.rangeMax, motion));
        } else {
            const char* axes[3] = {"moving x", "moving y", "moving z"};
            for (size_t k = 0; k < 3; ++k) checkFunction(p.moving[k], element, axes[k], p.where, out_);
        }
    }

    void checkSegmentRef(const std::string& segment, const std::string& element, const SourceLocation& where) {
        if (segment.empty())
            out_.add(where, element, "segment is empty");
        else if (segment != kGround && !isSegment(segment))
            out_.add(where, element, "unknown segment '" + segment + "'");
    }

    void checkLandmarks() { checkPlacedPoints(spec_.landmarks, "landmark"); }

    // Markers are their own name space (OpenSim's MarkerSet): a marker may share
    // a landmark's name, as ASIS the anatomical site and the marker stuck on it.
    void checkMarkers() { checkPlacedPoints(spec_.markers, "marker"); }

    // Landmarks and markers: named points at a location in a segment's frame.
    template <class Point>
    void checkPlacedPoints(const std::vector<Point>& points, const char* kind) {
        UniqueNames names(out_);
        for (size_t i = 0; i < points.size(); ++i) {
            const Point& p = points[i];
            const std::string element = label(kind, p.name, i);
            names.add(p.name, element, p.where);
            checkSegmentRef(p.segment, element, p.where);
            if (!allFinite(p.location))
                out_.add(p.where, element, "location must be finite, got " + listText(p.location));
        }
    }

    void checkGroups() {
        UniqueNames names(out_);
        for (size_t i = 0; i < spec_.groups.size(); ++i) {
            const MuscleGroupSpec& g = spec_.groups[i];
            const std::string element = label("group", g.name, i);
            names.add(g.name, element, g.where);
            std::set<std::string> listed;
            for (const auto& m : g.muscles) {
                if (!muscles_.count(m))
                    out_.add(g.where, element, "unknown muscle '" + m + "'");
                else if (!listed.insert(m).second)
                    out_.add(g.where, element, "lists muscle '" + m + "' twice");
            }
        }
    }

    void checkWrapSurfaces() {
        UniqueNames names(out_);
        static const char* const quadrants[] = {"all", "+x", "-x", "+y", "-y", "+z", "-z"};
        for (size_t i = 0; i < spec_.wrapSurfaces.size(); ++i) {
            const WrapSurfaceSpec& w = spec_.wrapSurfaces[i];
            const std::string element = label("wrap surface", w.name, i);
            names.add(w.name, element, w.where);
            checkSegmentRef(w.segment, element, w.where);
            if (!allFinite(w.frame.translation) || !allFinite(w.frame.orientation))
                out_.add(w.where, element, "frame must be finite");
            const bool round = w.kind == WrapSurfaceKind::Cylinder || w.kind == WrapSurfaceKind::Sphere;
            if (round && !(w.radius > 0 && std::isfinite(w.radius)))
                out_.add(w.where, element, "radius must be > 0, got " + num(w.radius));
            if (w.kind == WrapSurfaceKind::Ellipsoid)
                for (int k = 0; k < 3; ++k)
                    if (!(w.dimensions[k] > 0 && std::isfinite(w.dimensions[k])))
                        out_.add(w.where, element,
                                 std::string("dimensions: the ") + "xyz"[k] + " radius must be > 0, got " +
                                     num(w.dimensions[k]));
            if (w.kind == WrapSurfaceKind::Torus) {
                if (!(w.innerRadius > 0 && std::isfinite(w.innerRadius)))
                    out_.add(w.where, element, "inner_radius must be > 0, got " + num(w.innerRadius));
                if (!(w.outerRadius > w.innerRadius && std::isfinite(w.outerRadius)))
                    out_.add(w.where, element, "outer_radius must be > inner_radius (" + num(w.innerRadius) +
                                                   "), got " + num(w.outerRadius));
            }
            if (w.kind == WrapSurfaceKind::Cylinder && !(w.length > 0 && std::isfinite(w.length)))
                out_.add(w.where, element, "length must be > 0, got " + num(w.length));
            bool known = false;
            for (const char* q : quadrants) known |= w.quadrant == q;
            if (!known)
                out_.add(w.where, element, "quadrant must be all, +x, -x, +y, -y, +z or -z, got '" + w.quadrant + "'");
        }
    }

    const ModelSpec& spec_;
    DiagnosticList out_;
    std::set<std::string> segments_, curves_, muscles_;
    std::map<std::string, const CoordinateSpec*> coordinates_;
};

}  // namespace

void validateModelSpec(const ModelSpec& spec) { Validator(spec).run(); }

}  // namespace sinew
