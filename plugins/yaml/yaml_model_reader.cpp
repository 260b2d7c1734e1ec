// Reads the elements of docs/model-format.md into a ModelSpec. Each element
// keeps going after a bad field, so that one load reports every problem of the
// file; then validateModelSpec adds what needs the whole model (references,
// the joint tree), and both are reported together in line order.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>
#include <vector>

#include <sys/stat.h>
#include <yaml-cpp/exceptions.h>

#include "file_units.h"
#include "yaml_actuators.h"
#include "yaml_force_elements.h"
#include "spec/validate.h"
#include "yaml_model.h"
#include "yaml_values.h"

namespace sinew::yamlmodel {
// The document, its guards and typed values: the YAML support library (support/).
using namespace sinew::yaml;

namespace {

const char* const kAxisNames[6] = {"rotation1", "rotation2", "rotation3",
                                   "translation1", "translation2", "translation3"};

std::string label(const std::string& kind, const std::string& name, size_t index) {
    return name.empty() ? kind + " #" + std::to_string(index + 1) : kind + " '" + printable(name) + "'";
}

// The fields of a list item that is a named element ("joint 'knee'").
Fields elementFields(Problems& problems, const Value& v, const std::string& kind, size_t index,
                     const std::vector<std::string>& allowed) {
    return Fields(problems, ownElement(v), label(kind, peekText(v.node, "name"), index), allowed);
}

// Omitted rotation axes take the first of x, y, z independent of the axes
// already set, so that the three rotations always span space.
void completeRotationAxes(std::array<TransformAxisSpec, 6>& transform, const std::array<bool, 3>& given) {
    std::vector<Vec3d> basis;  // orthonormal, spanning the axes set so far
    auto addToBasis = [&](const Vec3d& a) {
        Vec3d r = a;
        for (const auto& b : basis) {
            const double d = r[0] * b[0] + r[1] * b[1] + r[2] * b[2];
            for (int i = 0; i < 3; ++i) r[i] -= d * b[i];
        }
        const double n = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        const double size = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        if (!std::isfinite(n) || !(n > 1e-9 * size)) return false;
        basis.push_back({r[0] / n, r[1] / n, r[2] / n});
        return true;
    };
    for (size_t k = 0; k < 3; ++k)
        if (given[k]) addToBasis(transform[k].axis);
    for (size_t k = 0; k < 3; ++k) {
        if (given[k]) continue;
        for (const Vec3d& e : {Vec3d{1, 0, 0}, Vec3d{0, 1, 0}, Vec3d{0, 0, 1}})
            if (basis.size() >= 3 || addToBasis(e)) {
                transform[k].axis = e;
                break;
            }
    }
}

// A path in a model file is relative to that file's folder.
std::string besideFile(const std::string& file, const std::string& path) {
    if (!path.empty() && path[0] == '/') return path;
    const size_t slash = file.find_last_of('/');
    return slash == std::string::npos ? path : file.substr(0, slash + 1) + path;
}

// Whether `path` is among the files whose reading led here
// (ImportOptions::filesBeingRead, outermost first, this file last), so that a
// skeleton naming the file itself or one of the files that led to it is
// refused instead of recursing until the stack overflows. The chain travels
// with the options of each nested read: no state outside the call.
class FilesBeingRead {
public:
    /// "" when `path` is not being read; else what it is, for a message.
    static std::string cycleTo(std::string path, const std::vector<std::string>& chain) {
        if (isDirectory(path)) path += "/model.yaml";  // as readModelFile does
        const std::string file = canonical(path);
        for (size_t i = 0; i < chain.size(); ++i) {
            if (canonical(chain[i]) != file) continue;
            if (i + 1 == chain.size()) return "this file itself: a skeleton cannot be the model that names it";
            std::string files;
            for (size_t k = i; k < chain.size(); ++k) files += chain[k] + " -> ";
            return "already being read: skeletons would name each other forever (" + files + chain[i] + ")";
        }
        return "";
    }

private:
    static bool isDirectory(const std::string& path) {
        struct stat st;
        return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
    }
    static std::string canonical(const std::string& path) {
        char* real = ::realpath(path.c_str(), nullptr);
        if (!real) return path;
        std::string out = real;
        std::free(real);
        return out;
    }
};

class ModelReader {
public:
    /// `base`: read an overlay onto it (taking it over); nullptr: read a model.
    ModelReader(Problems& problems, const ImportOptions& options, ModelSpec* base)
        : problems_(problems), options_(options), base_(base) {}

    ModelSpec read(const Node& root);
    /// False when the file could not be read as a model at all, so that validating it would only add noise.
    bool complete() const { return complete_; }

private:
    bool checkVersion(const Node& root);
    void readUnits(const Value& v);
    void readDynamics(const Value& v, DynamicsSpec& d);
    SegmentSpec readSegment(const Value& v, size_t index);
    JointSpec readJoint(const Value& v, size_t index);
    CoordinateSpec readCoordinate(const Value& v, size_t index);
    void readFrame(const Value& v, const std::string& element, FrameSpec& frame);
    void readTransform(const Value* v, const std::string& element, JointSpec& joint);
    CouplingSpec readCoupling(const Value& v, size_t index, const ModelSpec& spec);
    NamedCurveSpec readCurve(const Value& v, size_t index);
    MuscleSpec readMuscle(const Value& v, size_t index, const ModelSpec& spec);
    PathPointSpec readPathPoint(const Value& v, const std::string& muscle, size_t index, const ModelSpec& spec);
    LandmarkSpec readLandmark(const Value& v, size_t index);
    MarkerSpec readMarker(const Value& v, size_t index);
    WrapSurfaceSpec readWrapSurface(const Value& v, size_t index);
    PathWrapSpec readPathWrap(const Value& v, const std::string& muscle, size_t index);
    MuscleGroupSpec readGroup(const Value& v, size_t index);

    void readSkeleton(const Value& v, ModelSpec& spec);
    void readIncludes(const Value& v, ModelSpec& spec);

    Problems& problems_;
    const ImportOptions& options_;
    ModelSpec* base_;
    double angleFactor_ = kRadiansPerDegree;
    bool complete_ = false;
};

ModelSpec ModelReader::read(const Node& root) {
    ModelSpec spec;
    spec.sourceFile = problems_.file();
    if (root.IsNull()) {
        problems_.add(YAML::Mark() /* line 1 */, "", "the file is empty; a model starts with 'sinew_model: 1'");
        return spec;
    }
    if (!checkVersion(root)) return spec;
    const std::vector<std::string> overlayKeys = {"sinew_model", "units",   "curves", "muscles",
                                                  "landmarks",   "markers", "groups"};
    const std::vector<std::string> modelKeys = {
        "sinew_model", "name",   "credits",   "units",  "gravity", "dynamics",  "skeleton", "include",      "segments",
        "joints",      "couplings", "curves", "muscles", "landmarks", "markers", "groups",   "wrap_surfaces",
        "actuators",   "controls",
        "contact_geometry", "force_elements", "point_on_line_constraints"};
    const Fields f(problems_, Value{root, root.Mark(), "", root.Mark()}, "", base_ ? overlayKeys : modelKeys);
    if (!f.ok()) return spec;
    if (!f.find("sinew_model"))
        problems_.add(YAML::Mark() /* line 1 */, "", "missing required key 'sinew_model' (the format version: 1)");
    complete_ = true;

    if (const Value* units = f.find("units")) readUnits(*units);
    const Value* skeleton = base_ ? nullptr : f.find("skeleton");
    if (base_) {
        spec = std::move(*base_);  // not a copy: a large model would be held twice
    } else {
        if (skeleton) readSkeleton(*skeleton, spec);
        if (skeleton)
            f.optional("name", spec.name);
        else
            f.required("name", spec.name);
        f.optional("credits", spec.credits);
        f.optional("gravity", spec.gravity);
        if (const Value* dynamics = f.find("dynamics")) readDynamics(*dynamics, spec.dynamics);
    }

    // One item at a time, into a list reserved at its final size: a file of a
    // million landmarks holds neither all their Values at once nor a vector
    // doubling (twice the landmarks while it moves).
    auto each = [&](const char* key, bool isRequired, auto& out, auto&& readOne) {
        const Value* list = isRequired ? f.require(key) : f.find(key);
        if (!list) return;
        const size_t n = itemCount(problems_, *list, "");
        out.reserve(out.size() + n);
        for (size_t i = 0; i < n; ++i) out.push_back(readOne(item(*list, i), i));
    };
    // A skeleton brings its own segments and joints; the file may add more.
    const bool needSkeleton = !base_ && !skeleton;
    each("segments", needSkeleton, spec.segments, [&](const Value& v, size_t i) { return readSegment(v, i); });
    const size_t skeletonJoints = spec.joints.size();
    each("joints", needSkeleton, spec.joints, [&](const Value& v, size_t i) { return readJoint(v, i); });
    // A joint this file gives with the name of one of its skeleton's takes that
    // joint's place (a variant that frees or locks a joint of a model it reuses).
    if (skeleton && !base_)
        for (size_t i = skeletonJoints; i < spec.joints.size();) {
            size_t same = 0;
            while (same < skeletonJoints && spec.joints[same].name != spec.joints[i].name) ++same;
            if (same == skeletonJoints) {
                ++i;
                continue;
            }
            spec.joints[same] = std::move(spec.joints[i]);
            spec.joints.erase(spec.joints.begin() + static_cast<std::ptrdiff_t>(i));
        }
    // Couplings and moving points need every coordinate's motion to convert their functions.
    each("couplings", false, spec.couplings, [&](const Value& v, size_t i) { return readCoupling(v, i, spec); });
    each("curves", false, spec.curves, [&](const Value& v, size_t i) { return readCurve(v, i); });
    each("wrap_surfaces", false, spec.wrapSurfaces, [&](const Value& v, size_t i) { return readWrapSurface(v, i); });
    each("muscles", false, spec.muscles, [&](const Value& v, size_t i) { return readMuscle(v, i, spec); });
    // Non-muscle actuators and prescribed controls (yaml_actuators.cpp).
    each("actuators", false, spec.actuators, [&](const Value& v, size_t i) { return readActuator(problems_, v, i); });
    each("controls", false, spec.controls,
         [&](const Value& v, size_t i) { return readControl(problems_, v, i, angleFactor_); });
    each("landmarks", false, spec.landmarks, [&](const Value& v, size_t i) { return readLandmark(v, i); });
    each("markers", false, spec.markers, [&](const Value& v, size_t i) { return readMarker(v, i); });
    each("groups", false, spec.groups, [&](const Value& v, size_t i) { return readGroup(v, i); });
    // Contact and force elements (yaml_force_elements.cpp), after the joints whose coordinates they limit.
    each("contact_geometry", false, spec.contactGeometry,
         [&](const Value& v, size_t i) { return readContactGeometry(problems_, v, i, angleFactor_); });
    each("force_elements", false, spec.forceElements,
         [&](const Value& v, size_t i) { return readForceElement(problems_, v, i, angleFactor_, spec); });
    each("point_on_line_constraints", false, spec.pointOnLineConstraints,
         [&](const Value& v, size_t i) { return readPointOnLineConstraint(problems_, v, i); });
    if (const Value* include = base_ ? nullptr : f.find("include")) readIncludes(*include, spec);

    // A curve reference carries the named function, so that nothing after the
    // reader needs to look it up; an unknown one is left to validation.
    for (auto& m : spec.muscles)
        for (auto& [key, curve] : m.curves) {
            if (curve.ref.empty()) continue;
            for (const auto& named : spec.curves)
                if (named.name == curve.ref) {
                    curve.function = named.function;
                    break;
                }
        }
    return spec;
}

// The skeleton is any importable model (a URDF, another native file), read
// with its own importer; this file's name, if given, replaces its name.
void ModelReader::readSkeleton(const Value& v, ModelSpec& spec) {
    std::string path;
    if (!parse(problems_, v, "skeleton", path)) return;
    const std::string file = besideFile(problems_.file(), path);
    if (const std::string cycle = FilesBeingRead::cycleTo(file, options_.filesBeingRead); !cycle.empty()) {
        problems_.add(v.mark, "skeleton", "'" + path + "' is " + cycle);
        complete_ = false;
        return;
    }
    try {
        spec = readModelFile(file, options_);
    } catch (const ModelError& e) {
        problems_.add(v.mark, "skeleton", "'" + path + "' cannot be read:");
        problems_.addFound(e);
        complete_ = false;
    } catch (const std::exception& e) {  // no importer for it
        problems_.add(v.mark, "skeleton", e.what());
        complete_ = false;
    }
    spec.sourceFile = problems_.file();
}

// Each included file is a muscle overlay onto what has been read so far.
void ModelReader::readIncludes(const Value& v, ModelSpec& spec) {
    std::vector<std::string> files;
    if (!parse(problems_, v, "include", files)) return;
    for (const auto& path : files) {
        try {
            spec = readMuscleOverlay(besideFile(problems_.file(), path), std::move(spec), options_);
        } catch (const ModelError& e) {
            problems_.add(v.mark, "include", "'" + path + "' cannot be added:");
            problems_.addFound(e);
            complete_ = false;
            return;
        } catch (const std::exception& e) {
            problems_.add(v.mark, "include", e.what());
            complete_ = false;
            return;
        }
    }
}

// Another version's keys would each be reported as unknown; say only this.
bool ModelReader::checkVersion(const Node& root) {
    if (!root.IsMap()) return true;  // reported by the top-level Fields
    for (size_t i = 0; i < root.size(); ++i) {
        const Node key = root.key(i), value = root.value(i);
        if (!key.IsScalar() || key.Scalar() != "sinew_model") continue;
        double version = 0;
        if (!parse(problems_, {value, value.IsNull() ? key.Mark() : value.Mark(), "sinew_model", key.Mark()}, "",
                   version))
            return false;
        if (version != 1) {
            problems_.add(value.Mark(), "",
                          "sinew_model: unsupported format version " + value.Scalar() + " (this Sinew reads 1)");
            return false;
        }
    }
    return true;
}

void ModelReader::readUnits(const Value& v) {
    const Fields f(problems_, ownElement(v), "units", {"angle", "length", "mass", "force", "time"});
    if (const Value* angle = f.find("angle")) {
        std::string s;
        if (parse(problems_, *angle, "units", s)) {
            if (s == "degrees")
                angleFactor_ = kRadiansPerDegree;
            else if (s == "radians")
                angleFactor_ = 1.0;
            else
                problems_.add(angle->mark, "units", "angle: expected degrees or radians, got '" + s + "'");
        }
    }
    const std::pair<const char*, const char*> fixed[] = {
        {"length", "meters"}, {"mass", "kilograms"}, {"force", "newtons"}, {"time", "seconds"}};
    for (const auto& [key, only] : fixed)
        if (const Value* u = f.find(key)) {
            std::string s;
            if (parse(problems_, *u, "units", s) && s != only)
                problems_.add(u->mark, "units",
                              std::string(key) + ": only " + only + " is supported, got '" + s + "'");
        }
}

// Joint stiffness K in N m, transition in file angles, damping in N m s per file angle.
void ModelReader::readDynamics(const Value& v, DynamicsSpec& d) {
    d.where = problems_.loc(v.mark);
    const Fields f(problems_, ownElement(v), "dynamics",
                   {"joint_limit_stiffness", "joint_limit_transition", "joint_damping"});
    if (!f.ok()) return;
    f.optional("joint_limit_stiffness", d.jointLimitStiffness);
    f.optional("joint_limit_transition", d.jointLimitTransition, angleScale(true, angleFactor_));
    f.optional("joint_damping", d.jointDamping, Scale{angleFactor_, true});
}

SegmentSpec ModelReader::readSegment(const Value& v, size_t index) {
    SegmentSpec s;
    s.where = problems_.loc(v.mark);
    const Fields f =
        elementFields(problems_, v, "segment", index, {"name", "mass", "mass_center", "inertia", "meshes", "mesh_scale"});
    if (!f.ok()) return s;
    f.required("name", s.name);
    f.optional("mass", s.mass);
    f.optional("mass_center", s.massCenter);
    f.optional("inertia", s.inertia);
    f.optional("meshes", s.meshes);
    f.optional("mesh_scale", s.meshScale);
    return s;
}

JointSpec ModelReader::readJoint(const Value& v, size_t index) {
    JointSpec j;
    j.where = problems_.loc(v.mark);
    for (auto& t : j.transform) t.where = j.where;
    const Fields f = elementFields(
        problems_, v, "joint", index,
        {"name", "parent", "child", "frame_in_parent", "frame_in_child", "coordinates", "spatial_transform"});
    if (!f.ok()) return j;
    f.required("name", j.name);
    f.required("parent", j.parent);
    f.required("child", j.child);
    if (const Value* frame = f.find("frame_in_parent")) readFrame(*frame, f.element(), j.frameInParent);
    if (const Value* frame = f.find("frame_in_child")) readFrame(*frame, f.element(), j.frameInChild);
    if (const Value* list = f.find("coordinates")) {
        size_t i = 0;
        for (const Value& c : items(problems_, *list, f.element())) j.coordinates.push_back(readCoordinate(c, i++));
    }
    readTransform(f.find("spatial_transform"), f.element(), j);
    return j;
}

void ModelReader::readFrame(const Value& v, const std::string& element, FrameSpec& frame) {
    const Fields f(problems_, v, element, {"translation", "orientation"});
    f.optional("translation", frame.translation);
    f.optional("orientation", frame.orientation, angleScale(true, angleFactor_));
}

CoordinateSpec ModelReader::readCoordinate(const Value& v, size_t index) {
    CoordinateSpec c;
    c.where = problems_.loc(v.mark);
    const Fields f = elementFields(problems_, v, "coordinate", index,
                                   {"name", "motion", "default", "range", "clamped", "locked"});
    if (!f.ok()) return c;
    f.required("name", c.name);
    if (const Value* motion = f.require("motion")) {
        std::string s;
        if (parse(problems_, *motion, f.element(), s)) {
            if (s == "rotational")
                c.motion = MotionType::Rotational;
            else if (s == "translational")
                c.motion = MotionType::Translational;
            else
                problems_.add(motion->mark, f.element(),
                              "motion: expected rotational or translational, got '" + s + "'");
        }
    }
    const Scale scale = coordinateScale(c.motion, angleFactor_);
    f.optional("default", c.defaultValue, scale);
    std::array<double, 2> range{c.rangeMin, c.rangeMax};
    f.required("range", range, scale);
    c.rangeMin = range[0];
    c.rangeMax = range[1];
    f.optional("clamped", c.clamped);
    f.optional("locked", c.locked);
    return c;
}

void ModelReader::readTransform(const Value* v, const std::string& element, JointSpec& joint) {
    std::array<const Value*, 6> entries{};
    std::optional<Fields> f;
    if (v) {
        f.emplace(problems_, ownElement(*v), element, std::vector<std::string>(kAxisNames, kAxisNames + 6));
        for (size_t k = 0; k < 6; ++k) entries[k] = f->find(kAxisNames[k]);
    }
    std::array<bool, 3> rotationGiven{false, false, false};
    for (size_t k = 0; k < 6; ++k) {
        TransformAxisSpec& t = joint.transform[k];
        if (k >= 3) t.axis = Vec3d{k == 3 ? 1.0 : 0.0, k == 4 ? 1.0 : 0.0, k == 5 ? 1.0 : 0.0};
        if (v) t.where = problems_.loc(v->keyMark);
        const Value* function = nullptr;
        if (entries[k]) {
            t.where = problems_.loc(entries[k]->keyMark);
            const Fields e(problems_, *entries[k], element, {"axis", "coordinate", "function"});
            if (const Value* axis = e.find("axis")) {
                parse(problems_, *axis, element, t.axis);
                if (k < 3) rotationGiven[k] = true;
            }
            e.optional("coordinate", t.coordinate);
            function = e.find("function");
            // After the coordinate: its motion decides the units of the function's argument.
            if (function)
                parse(problems_, *function, element, t.function, transformAxisScales(joint, k, angleFactor_));
        }
        if (!function) {
            t.function = t.coordinate.empty() ? FunctionSpec::constant(0) : FunctionSpec::identity();
            t.function.where = t.where;
        }
    }
    completeRotationAxes(joint.transform, rotationGiven);
}

CouplingSpec ModelReader::readCoupling(const Value& v, size_t index, const ModelSpec& spec) {
    CouplingSpec c;
    c.where = problems_.loc(v.mark);
    const Fields f =
        elementFields(problems_, v, "coupling", index, {"name", "dependent", "independent", "function"});
    if (!f.ok()) return c;
    f.required("name", c.name);
    f.required("dependent", c.dependent);
    f.required("independent", c.independent);
    f.required("function", c.function, couplingScales(spec, c, angleFactor_));
    return c;
}

NamedCurveSpec ModelReader::readCurve(const Value& v, size_t index) {
    NamedCurveSpec c;
    c.where = problems_.loc(v.mark);
    const Fields f = elementFields(problems_, v, "curve", index, {"name", "function"});
    if (!f.ok()) return c;
    f.required("name", c.name);
    f.required("function", c.function, functionScales(false, false, angleFactor_));
    return c;
}

MuscleSpec ModelReader::readMuscle(const Value& v, size_t index, const ModelSpec& spec) {
    MuscleSpec m;
    m.where = problems_.loc(v.mark);
    std::vector<std::string> allowed = {"name", "model", "rigid_tendon", "curves", "path", "wraps"};
    for (const auto& p : knownMuscleParameters()) allowed.push_back(p.name);
    const Fields f = elementFields(problems_, v, "muscle", index, allowed);
    if (!f.ok()) return m;
    f.required("name", m.name);
    f.optional("model", m.model);
    f.optional("rigid_tendon", m.rigidTendon);
    for (const auto& p : knownMuscleParameters()) {
        const Value* value = f.find(p.name);
        if (!value) continue;
        double x = 0;
        // A bad value is kept as NaN rather than dropped: validation would
        // otherwise also call a required parameter missing.
        if (!parse(problems_, *value, f.element(), x,
                   angleScale(p.dimension == ParameterDimension::Angle, angleFactor_)))
            x = std::numeric_limits<double>::quiet_NaN();
        m.parameters[p.name] = x;
        m.parameterWhere[p.name] = problems_.loc(value->mark);
    }
    if (const Value* curves = f.find("curves")) {
        const Fields c(problems_, *curves, f.element(), {});
        for (const auto& [key, value] : c.entries()) {
            MuscleCurveSpec& curve = m.curves[key];
            curve.function.where = problems_.loc(value.mark);
            if (value.node.IsScalar())
                parse(problems_, value, f.element(), curve.ref);
            else if (value.node.IsMap())
                parse(problems_, value, f.element(), curve.function, functionScales(false, false, angleFactor_));
            else
                problems_.add(value.mark, f.element(),
                              value.path + ": expected a curve name or a function, got " + describe(value.node));
        }
    }
    if (const Value* path = f.require("path")) {
        size_t i = 0;
        for (const Value& p : items(problems_, *path, f.element()))
            m.path.push_back(readPathPoint(p, f.element(), i++, spec));
    }
    if (const Value* wraps = f.find("wraps")) {
        size_t i = 0;
        for (const Value& w : items(problems_, *wraps, f.element())) m.wraps.push_back(readPathWrap(w, f.element(), i++));
    }
    return m;
}

WrapSurfaceSpec ModelReader::readWrapSurface(const Value& v, size_t index) {
    WrapSurfaceSpec w;
    w.where = problems_.loc(v.mark);
    const Fields f = elementFields(problems_, v, "wrap surface", index,
                                   {"name", "type", "segment", "frame", "radius", "length", "dimensions",
                                    "inner_radius", "outer_radius", "quadrant", "active"});
    if (!f.ok()) return w;
    f.required("name", w.name);
    std::string type;
    bool known = false;
    if (const Value* t = f.require("type"); t && parse(problems_, *t, f.element(), type)) {
        known = true;
        if (type == "cylinder") w.kind = WrapSurfaceKind::Cylinder;
        else if (type == "sphere") w.kind = WrapSurfaceKind::Sphere;
        else if (type == "ellipsoid") w.kind = WrapSurfaceKind::Ellipsoid;
        else if (type == "torus") w.kind = WrapSurfaceKind::Torus;
        else {
            known = false;
            problems_.add(t->mark, f.element(),
                          "type: expected cylinder, sphere, ellipsoid or torus, got '" + type + "'");
        }
    }
    f.required("segment", w.segment);
    if (const Value* frame = f.find("frame")) readFrame(*frame, f.element(), w.frame);
    if (known) {
        // Each type's own dimensions; another type's are refused.
        const WrapSurfaceKind k = w.kind;
        const std::pair<const char*, bool> keys[] = {
            {"radius", k == WrapSurfaceKind::Cylinder || k == WrapSurfaceKind::Sphere},
            {"length", k == WrapSurfaceKind::Cylinder},
            {"dimensions", k == WrapSurfaceKind::Ellipsoid},
            {"inner_radius", k == WrapSurfaceKind::Torus},
            {"outer_radius", k == WrapSurfaceKind::Torus}};
        for (const auto& [key, has] : keys)
            if (const Value* x = f.find(key); x && !has)
                problems_.add(x->mark, f.element(), std::string(key) + ": a " + type + " has none");
        if (k == WrapSurfaceKind::Cylinder || k == WrapSurfaceKind::Sphere) f.required("radius", w.radius);
        if (k == WrapSurfaceKind::Cylinder) f.required("length", w.length);
        if (k == WrapSurfaceKind::Ellipsoid) f.required("dimensions", w.dimensions);
        if (k == WrapSurfaceKind::Torus) {
            f.required("inner_radius", w.innerRadius);
            f.required("outer_radius", w.outerRadius);
        }
    }
    f.optional("quadrant", w.quadrant);
    f.optional("active", w.active);
    return w;
}

PathWrapSpec ModelReader::readPathWrap(const Value& v, const std::string& muscle, size_t index) {
    PathWrapSpec w;
    w.where = problems_.loc(v.mark);
    const Fields f(problems_, ownElement(v), muscle + " wrap #" + std::to_string(index + 1), {"surface", "range"});
    if (!f.ok()) return w;
    f.required("surface", w.surface);
    std::array<double, 2> range{-1, -1};
    f.optional("range", range);
    for (int k = 0; k < 2; ++k) {
        // Compared before the cast: converting .inf or 1e300 to int is undefined.
        const bool whole = std::fabs(range[k]) < 1e9 && range[k] == std::floor(range[k]);
        if (!whole) problems_.add(v.mark, f.element(), "range: expected whole point numbers (or -1)");
        (k == 0 ? w.rangeBegin : w.rangeEnd) = whole ? static_cast<int>(range[k]) : -1;
    }
    return w;
}

PathPointSpec ModelReader::readPathPoint(const Value& v, const std::string& muscle, size_t index,
                                         const ModelSpec& spec) {
    PathPointSpec p;
    p.where = problems_.loc(v.mark);
    const Fields f(problems_, ownElement(v), muscle + " " + label("point", peekText(v.node, "name"), index),
                   {"name", "segment", "location", "active_when", "moving"});
    if (!f.ok()) return p;
    f.required("name", p.name);
    f.required("segment", p.segment);
    const Value* activeWhen = f.find("active_when");
    const Value* moving = f.find("moving");
    if (activeWhen && moving)
        problems_.add(v.mark, f.element(), "a point is either conditional (active_when) or moving, not both");

    if (moving) {
        p.kind = PathPointKind::Moving;
        if (const Value* location = f.find("location"))
            problems_.add(location->mark, f.element(), "location: a moving point has none; moving.x, .y, .z give it");
        const Fields m(problems_, *moving, f.element(), {"coordinate", "x", "y", "z"});
        m.required("coordinate", p.coordinate);
        const FunctionScales scales = movingPointScales(spec, p, angleFactor_);
        const char* axes[3] = {"x", "y", "z"};
        for (size_t k = 0; k < 3; ++k) m.required(axes[k], p.moving[k], scales);
        return p;
    }
    f.required("location", p.location);
    if (activeWhen) {
        p.kind = PathPointKind::Conditional;
        const Fields a(problems_, *activeWhen, f.element(), {"coordinate", "range"});
        a.required("coordinate", p.coordinate);
        std::array<double, 2> range{0, 0};
        a.required("range", range, coordinateScale(spec.findCoordinate(p.coordinate), angleFactor_));
        p.rangeMin = range[0];
        p.rangeMax = range[1];
    }
    return p;
}

LandmarkSpec ModelReader::readLandmark(const Value& v, size_t index) {
    LandmarkSpec l;
    l.where = problems_.loc(v.mark);
    const Fields f = elementFields(problems_, v, "landmark", index, {"name", "segment", "location"});
    if (!f.ok()) return l;
    f.required("name", l.name);
    f.required("segment", l.segment);
    f.required("location", l.location);
    return l;
}

// A motion-capture marker: like a landmark, plus OpenSim's <fixed> ("do not
// move when placing markers"), false unless given.
MarkerSpec ModelReader::readMarker(const Value& v, size_t index) {
    MarkerSpec m;
    m.where = problems_.loc(v.mark);
    const Fields f = elementFields(problems_, v, "marker", index, {"name", "segment", "location", "fixed"});
    if (!f.ok()) return m;
    f.required("name", m.name);
    f.required("segment", m.segment);
    f.required("location", m.location);
    f.optional("fixed", m.fixed);
    return m;
}

MuscleGroupSpec ModelReader::readGroup(const Value& v, size_t index) {
    MuscleGroupSpec g;
    g.where = problems_.loc(v.mark);
    const Fields f = elementFields(problems_, v, "group", index, {"name", "muscles"});
    if (!f.ok()) return g;
    f.required("name", g.name);
    f.required("muscles", g.muscles);
    return g;
}

// A reader problem often leaves a default behind (an empty name, a NaN), and
// validation would repeat it on the same line; keep only the reader's words.
void addValidationProblems(Found& found, const std::string& path, const ModelError& validation) {
    for (const auto& d : validation.diagnostics())
        if (d.where.line == 0 || d.where.file != path || !found.hasLine(d.where.line)) found.add(d);
    found.addUnreported(validation.unreported());
}

}  // namespace

namespace {
ModelSpec readFile(const std::string& path, const ImportOptions& outer, ModelSpec* base) {
    ImportOptions options = outer;
    options.filesBeingRead.push_back(path);
    Found found(path);
    Problems problems(path, found);
    ModelSpec spec;
    bool complete = false;
    try {
        Document document;
        DocumentProblem problem;
        if (document.load(path, problem)) {
            ModelReader reader(problems, options, base);
            spec = reader.read(document.root());
            complete = reader.complete();
        } else {
            problems.add(problem.mark, "", problem.message);
        }
    } catch (const YAML::BadFile&) {
        problems.add(YAML::Mark::null_mark(), "", "cannot open model file");  // line 0: the file itself
    } catch (const YAML::Exception& e) {  // ParserException
        problems.add(e.mark, "", "malformed YAML: " + e.msg);
    }
    if (complete) {
        try {
            validateModelSpec(spec);
        } catch (const ModelError& e) {
            addValidationProblems(found, path, e);
        }
    }
    if (!found.empty()) found.raise();
    return spec;
}
}  // namespace

ModelSpec readModel(const std::string& path, const ImportOptions& options) { return readFile(path, options, nullptr); }

ModelSpec readOverlay(const std::string& path, ModelSpec base, const ImportOptions& options) {
    return readFile(path, options, &base);
}

}  // namespace sinew::yamlmodel
