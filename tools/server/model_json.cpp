#include "model_json.h"

#include <set>

#include <cmath>

#include "mesh.h"

namespace sinew::server {

namespace {
constexpr double kDegrees = 180.0 / M_PI;
// Beyond this a value is a slip of the mouse, not a body (m).
constexpr double kMaxLocation = 10.0;

Json vec(const Vec3d& v) { return Json::array({v[0], v[1], v[2]}); }

const char* pathKind(PathPointKind k) {
    switch (k) {
    case PathPointKind::Fixed: return "fixed";
    case PathPointKind::Conditional: return "conditional";
    case PathPointKind::Moving: return "moving";
    }
    return "fixed";
}

Json scaled(const std::vector<double>& v, double s) {
    Json out = Json::array();
    for (double x : v) out.push_back(x * s);
    return out;
}

double parameterScale(const std::string& name) {
    const MuscleParameterInfo* info = findMuscleParameter(name);
    return info && info->dimension == ParameterDimension::Angle ? kDegrees : 1.0;
}
}  // namespace

bool hasKnots(FunctionKind k) {
    return k == FunctionKind::Spline || k == FunctionKind::PiecewiseLinear || k == FunctionKind::NaturalSpline;
}

const char* kindName(FunctionKind k) { return functionKindName(k); }

Json functionJson(const FunctionSpec& f, double xScale, double yScale) {
    Json j = {{"kind", kindName(f.kind)}, {"editable", hasKnots(f.kind)}};
    j["x"] = hasKnots(f.kind) ? scaled(f.x, xScale) : Json::array();
    j["y"] = hasKnots(f.kind) ? scaled(f.y, yScale) : Json::array();
    switch (f.kind) {
    case FunctionKind::Constant: j["value"] = f.value * yScale; break;
    case FunctionKind::Linear:
        j["slope"] = f.slope * yScale / xScale;
        j["intercept"] = f.intercept * yScale;
        break;
    case FunctionKind::NaturalSpline: j["degree"] = f.degree; break;
    case FunctionKind::Polynomial: j["coefficients_si"] = f.coefficients; break;  // of x in rad or m
    case FunctionKind::Multiplier:
        j["scale"] = f.scale;
        if (!f.inner.empty()) j["inner"] = functionJson(f.inner[0], xScale, yScale);
        break;
    default: break;
    }
    return j;
}

double displayScale(const ModelSpec& spec, const std::string& coordinate, const std::string& what) {
    if (coordinate.empty()) return 1.0;
    const CoordinateSpec* c = spec.findCoordinate(coordinate);
    if (!c) throw badRequest(what + ": unknown coordinate '" + coordinate + "'");
    return c->motion == MotionType::Rotational ? kDegrees : 1.0;
}

Json muscleJson(const ModelSpec& spec, const MuscleSpec& m, double activation) {
    Json params = Json::object();
    for (const auto& [name, value] : m.parameters) params[name] = value * parameterScale(name);
    Json groups = Json::array();
    for (const auto& g : spec.groups)
        for (const auto& name : g.muscles)
            if (name == m.name) groups.push_back(g.name);
    Json path = Json::array();
    for (const auto& p : m.path) {
        Json j = {{"name", p.name}, {"kind", pathKind(p.kind)}, {"segment", p.segment}};
        if (p.kind != PathPointKind::Moving) j["location"] = vec(p.location);
        if (p.kind != PathPointKind::Fixed) j["coordinate"] = p.coordinate;
        const double s = p.coordinate.empty() || !spec.findCoordinate(p.coordinate)
                             ? 1.0
                             : displayScale(spec, p.coordinate, "muscle '" + m.name + "'");
        if (p.kind == PathPointKind::Conditional) j["range"] = {p.rangeMin * s, p.rangeMax * s};
        if (p.kind == PathPointKind::Moving)
            j["moving"] = {functionJson(p.moving[0], s, 1), functionJson(p.moving[1], s, 1),
                           functionJson(p.moving[2], s, 1)};
        path.push_back(j);
    }
    Json wraps = Json::array();
    for (const auto& w : m.wraps) wraps.push_back(w.surface);
    return {{"name", m.name},           {"model", m.model},   {"rigid_tendon", m.rigidTendon},
            {"groups", groups},         {"parameters", params}, {"activation", activation},
            {"path", path},             {"wraps", wraps},
            {"units", {{"lengths", "m"}, {"forces", "N"}, {"angles", "deg"}}}};
}

Json jointJson(const ModelSpec& spec, const JointSpec& joint) {
    Json coords = Json::array();
    for (const auto& c : joint.coordinates) coords.push_back(c.name);
    Json functions = Json::array();
    for (int i = 0; i < 6; ++i) {
        const TransformAxisSpec& t = joint.transform[i];
        const bool rotation = i < 3;
        const double xs = t.coordinate.empty() || !spec.findCoordinate(t.coordinate)
                              ? 1.0
                              : displayScale(spec, t.coordinate, "joint '" + joint.name + "'");
        Json f = functionJson(t.function, xs, rotation ? kDegrees : 1.0);
        f["index"] = i;
        f["type"] = rotation ? "rotation" : "translation";
        f["axis"] = vec(t.axis);
        f["coordinate"] = t.coordinate;
        f["x_unit"] = t.coordinate.empty() ? "" : (xs == 1.0 ? "m" : "deg");
        f["y_unit"] = rotation ? "deg" : "m";
        f["editable"] = !t.coordinate.empty() && hasKnots(t.function.kind);
        functions.push_back(f);
    }
    return {{"name", joint.name}, {"parent", joint.parent}, {"child", joint.child},
            {"coordinates", coords}, {"functions", functions}};
}

Json modelJson(const Session& session, MeshCache& meshes, const ModelListing& listing) {
    const ModelSpec& spec = session.current;
    const Model& model = *session.model;
    Json segments = Json::array();
    for (const auto& s : spec.segments) {
        Json parent = nullptr, jointName = nullptr;
        for (const auto& j : spec.joints)
            if (j.child == s.name) {
                if (j.parent != "ground") parent = j.parent;
                jointName = j.name;
            }
        Json meshList = Json::array();
        for (const auto& file : s.meshes) {
            const bool plain = file.find('/') == std::string::npos && file.find('\\') == std::string::npos;
            meshList.push_back({{"file", file}, {"available", plain && isMeshFileName(file) && !meshes.locate(file).empty()}});
        }
        segments.push_back({{"name", s.name}, {"parent", parent}, {"joint", jointName}, {"meshes", meshList},
                            {"mass", s.mass}});
    }
    Json joints = Json::array();
    for (const auto& j : spec.joints) joints.push_back(jointJson(spec, j));
    Json coordinates = Json::array();
    for (const auto& c : model.coordinates())
        coordinates.push_back({{"name", c.name},
                               {"joint", c.joint},
                               {"unit", displayUnit(c.motion)},
                               {"default", toDisplayUnits(c.motion, c.defaultValue)},
                               {"min", toDisplayUnits(c.motion, c.rangeMin)},
                               {"max", toDisplayUnits(c.motion, c.rangeMax)},
                               {"clamped", c.clamped},
                               {"locked", c.locked}});
    Json muscles = Json::array();
    for (const auto& m : spec.muscles) muscles.push_back(muscleJson(spec, m, session.activationOf(m.name)));
    Json groups = Json::array();
    for (const auto& g : spec.groups) groups.push_back({{"name", g.name}, {"muscles", g.muscles}});
    Json markers = Json::array();
    for (const auto& k : spec.markers)
        markers.push_back({{"name", k.name}, {"segment", k.segment}, {"location", vec(k.location)}, {"fixed", k.fixed}});
    return {{"name", spec.name},         {"segments", segments},   {"joints", joints},
            {"coordinates", coordinates}, {"muscles", muscles},    {"groups", groups},
            {"markers", markers},
            {"surgeries", listing.surgeries}, {"motions", listing.motions}, {"marker_files", listing.markerFiles},
            {"postop", session.postop != nullptr}};
}

void applyMusclePatch(const ModelSpec& spec, MuscleSpec& muscle, const Json& patch) {
    const std::string what = "muscle '" + muscle.name + "'";
    checkKeys(patch, {"parameters", "activation", "path", "rigid_tendon"}, what);
    if (patch.contains("parameters")) {
        const Json& p = patch["parameters"];
        if (!p.is_object()) throw badRequest(what + ": 'parameters' must be an object of name: number");
        for (auto it = p.begin(); it != p.end(); ++it) {
            if (!findMuscleParameter(it.key()))
                throw badRequest(what + ": unknown parameter '" + it.key() + "'");
            const double v = toFiniteNumber(it.value(), what + ": " + it.key());
            muscle.parameters[it.key()] = v / parameterScale(it.key());
            // Messages about the value must name the edit, not the file's line.
            muscle.parameterWhere[it.key()] = SourceLocation{"edit", 0};
        }
    }
    if (patch.contains("rigid_tendon")) muscle.rigidTendon = toBool(patch["rigid_tendon"], what + ": rigid_tendon");
    if (patch.contains("path")) muscle.path = pathFromJson(spec, muscle, patch["path"], what);
}

std::vector<PathPointSpec> pathFromJson(const ModelSpec& spec, const MuscleSpec& previous, const Json& path,
                                        const std::string& what) {
    if (!path.is_array()) throw badRequest(what + ": 'path' must be an array of points");
    if (path.size() < 2 || path.size() > 100) throw badRequest(what + ": a path has 2 to 100 points, got " + std::to_string(path.size()));
    std::vector<PathPointSpec> out;
    for (size_t i = 0; i < path.size(); ++i) {
        const Json& j = path[i];
        const std::string at = what + ": path point " + std::to_string(i);
        if (!j.is_object()) throw badRequest(at + ": expected an object");
        checkKeys(j, {"name", "kind", "segment", "location", "coordinate", "range", "moving"}, at);
        PathPointSpec p;
        p.where = SourceLocation{"edit", 0};
        if (j.contains("name")) p.name = toText(j["name"], at + ": name");  // unnamed: named below
        const std::string kind = j.contains("kind") ? toText(j["kind"], at + ": kind") : "fixed";
        p.segment = toText(requireField(j, "segment", at), at + ": segment");
        if (!spec.findSegment(p.segment) && p.segment != "ground")
            throw badRequest(at + ": unknown segment '" + p.segment + "'");
        if (kind == "fixed" || kind == "conditional") {
            const auto loc = toNumberArray(requireField(j, "location", at), at + ": location");
            if (loc.size() != 3) throw badRequest(at + ": location needs 3 numbers (m)");
            for (double v : loc)
                if (std::abs(v) > kMaxLocation) throw badRequest(at + ": location is more than 10 m from the segment's origin");
            p.location = {loc[0], loc[1], loc[2]};
            p.kind = kind == "fixed" ? PathPointKind::Fixed : PathPointKind::Conditional;
        } else if (kind == "moving") {
            p.kind = PathPointKind::Moving;
        } else {
            throw badRequest(at + ": kind must be fixed, conditional or moving, got '" + kind + "'");
        }
        if (p.kind != PathPointKind::Fixed) {
            p.coordinate = toText(requireField(j, "coordinate", at), at + ": coordinate");
            const double s = displayScale(spec, p.coordinate, at);
            if (p.kind == PathPointKind::Conditional) {
                const auto r = toNumberArray(requireField(j, "range", at), at + ": range");
                if (r.size() != 2) throw badRequest(at + ": range needs 2 numbers");
                p.rangeMin = r[0] / s;
                p.rangeMax = r[1] / s;
            } else {
                const PathPointSpec* old = nullptr;
                for (const auto& q : previous.path)
                    if (q.name == p.name && q.kind == PathPointKind::Moving) old = &q;
                if (!old) throw badRequest(at + ": a new moving point needs functions; only existing ones can be kept");
                if (p.coordinate != old->coordinate)
                    throw badRequest(at + ": a moving point keeps its coordinate '" + old->coordinate + "'");
                // The path as GET /api/model gave it may come back whole: unchanged
                // functions are fine, changed ones are refused rather than ignored.
                if (j.contains("moving")) {
                    const Json& f = j["moving"];
                    for (int k = 0; k < 3; ++k)
                        if (!f.is_array() || f.size() != 3 || f[k] != functionJson(old->moving[k], s, 1))
                            throw badRequest(at + ": moving functions cannot be edited here; send them unchanged or leave out 'moving'");
                }
                p.moving = old->moving;
            }
        }
        out.push_back(std::move(p));
    }
    // A point added without a name gets NAME-P<k>, k from its position upwards, skipping every name the
    // path already uses: a point inserted before others must not take a later point's name.
    std::set<std::string> used;
    for (const auto& p : out)
        if (!p.name.empty()) used.insert(p.name);
    for (size_t i = 0; i < out.size(); ++i) {
        if (!out[i].name.empty()) continue;
        for (size_t k = i + 1;; ++k) {
            std::string name = previous.name + "-P" + std::to_string(k);
            if (used.insert(name).second) {
                out[i].name = std::move(name);
                break;
            }
        }
    }
    return out;
}

}  // namespace sinew::server
