// Muscles: the path (PathPoint, ConditionalPathPoint, MovingPathPoint), the
// parameters every OpenSim muscle shares, and what each class adds, as the
// muscle-model plugin that reproduces the class declares it (docs/osim.md).
#include <cstring>
#include <map>
#include <set>

#include "muscle/muscle_model.h"
#include "osim_actuators.h"
#include "osim_forces.h"
#include "osim_functions.h"
#include "osim_reader.h"
#include "plugin/registry.h"

namespace sinew::osim {
namespace {

// The OpenSim muscle classes the loaded muscle-model plugins reproduce
// (MuscleModelFactory::openSimClasses): a new class is a new plugin.
struct MuscleClass {
    std::string model;
    OpenSimMuscleClass reads;
};

std::map<std::string, MuscleClass> knownMuscleClasses() {
    std::map<std::string, MuscleClass> out;
    for (const PluginEntry& e : PluginRegistry::instance().entries())
        if (e.kind == PluginKind::MuscleModel && e.muscleModel)
            for (const OpenSimMuscleClass& c : e.muscleModel->openSimClasses())
                out.emplace(c.type, MuscleClass{e.name, c});
    return out;
}

// A socket naming a coordinate ("/jointset/knee_r/knee_angle_r" in 4.x) or the
// 3.x element holding its name.
std::string coordinateRef(const XMLElement* point, const char* socket, const char* old) {
    const std::string s = childText(point, socket);
    return s.empty() ? childText(point, old) : lastComponent(s);
}

class PathReader {
public:
    PathReader(Context& ctx, Layout layout, const FrameResolver* frames) : ctx_(ctx), layout_(layout), frames_(frames) {}

    // The body a point sits on and its location there.
    bool place(const XMLElement* p, const std::string& element, PathPointSpec& out, bool needsLocation) {
        const Vec3d location = childVec3(ctx_, p, "location", element);
        if (layout_ == Layout::JointsInBodies) {
            out.segment = childText(p, "body");
            out.location = location;
            if (out.segment.empty()) ctx_.error(p, element, describe(p) + " has no <body>");
            return !out.segment.empty();
        }
        const XMLElement* s = child(p, "socket_parent_frame");
        if (!s) {
            ctx_.error(p, element, describe(p) + " has no <socket_parent_frame>");
            return false;
        }
        Placement where;
        if (!frames_->resolve(textOf(s), "/", s, element, where)) return false;
        out.segment = where.segment;
        out.location = transformPoint(where.frame, location);
        if (!needsLocation && !isIdentity(where.frame)) {
            ctx_.error(p, element, "a MovingPathPoint on an offset frame is not supported; attach it to the body");
            return false;
        }
        return true;
    }

    void read(const XMLElement* muscle, MuscleSpec& m) {
        const std::string element = "muscle '" + m.name + "'";
        const XMLElement* path = child(muscle, "GeometryPath");
        const XMLElement* set = child(child(path, "PathPointSet"), "objects");
        for (const XMLElement* p = set ? set->FirstChildElement() : nullptr; p; p = p->NextSiblingElement()) {
            PathPointSpec point;
            point.name = nameOf(p);
            point.where = ctx_.at(p);
            const std::string type = p->Name();
            const std::string pointElement = element + " " + describe(p);
            if (type == "PathPoint") {
                if (place(p, pointElement, point, true)) m.path.push_back(point);
            } else if (type == "ConditionalPathPoint") {
                point.kind = PathPointKind::Conditional;
                point.coordinate = coordinateRef(p, "socket_coordinate", "coordinate");
                std::vector<double> r;
                if (emptyProperty(ctx_, child(p, "range"), pointElement)) {
                    // OpenSim's default range for a ConditionalPathPoint: 0 0.
                    point.rangeMin = point.rangeMax = 0.0;
                } else if (readNumbers(ctx_, child(p, "range"), pointElement, r) && r.size() != 2)
                    ctx_.error(p, pointElement, "<range>: expected 2 numbers, got " + std::to_string(r.size()));
                else if (r.size() == 2)
                    point.rangeMin = r[0], point.rangeMax = r[1];
                if (point.coordinate.empty()) ctx_.error(p, pointElement, "ConditionalPathPoint names no coordinate");
                if (place(p, pointElement, point, true)) m.path.push_back(point);
            } else if (type == "MovingPathPoint") {
                point.kind = PathPointKind::Moving;
                const char* axes[3] = {"x", "y", "z"};
                std::set<std::string> coordinates;
                for (int k = 0; k < 3; ++k) {
                    const std::string a = axes[k];
                    const XMLElement* f = findFunction(child(p, (a + "_location").c_str()));
                    const std::string c =
                        coordinateRef(p, ("socket_" + a + "_coordinate").c_str(), (a + "_coordinate").c_str());
                    if (!f) {
                        // OpenSim: a missing location function leaves that component at 0.
                        point.moving[k] = FunctionSpec::constant(0.0);
                        point.moving[k].where = ctx_.at(p);
                        continue;
                    }
                    point.moving[k] = readFunction(ctx_, f, pointElement + " " + a + "_location");
                    if (!c.empty()) coordinates.insert(c);
                }
                if (coordinates.size() != 1) {
                    ctx_.error(p, pointElement,
                               coordinates.empty() ? "MovingPathPoint names no coordinate"
                                                   : "a MovingPathPoint whose x, y and z follow different coordinates "
                                                     "is not supported");
                    continue;
                }
                point.coordinate = *coordinates.begin();
                if (place(p, pointElement, point, false)) m.path.push_back(point);
            } else {
                ctx_.error(p, pointElement, "path point type " + type +
                                                " is not supported (supported: PathPoint, ConditionalPathPoint, "
                                                "MovingPathPoint)");
            }
        }
        const XMLElement* wraps = child(child(path, "PathWrapSet"), "objects");
        for (const XMLElement* w = wraps ? wraps->FirstChildElement("PathWrap") : nullptr; w;
             w = w->NextSiblingElement("PathWrap")) {
            PathWrapSpec pw;
            pw.surface = childText(w, "wrap_object");
            pw.where = ctx_.at(w);
            std::vector<double> r;
            if (readNumbers(ctx_, child(w, "range"), element, r) && r.size() == 2)
                pw.rangeBegin = static_cast<int>(r[0]), pw.rangeEnd = static_cast<int>(r[1]);
            else if (child(w, "range"))
                ctx_.error(w, element, "<range>: expected 2 point numbers");
            m.wraps.push_back(pw);
        }
    }

private:
    Context& ctx_;
    Layout layout_;
    const FrameResolver* frames_;
};

// OpenSim's Muscle properties, which every class has.
const std::pair<const char*, const char*> kMuscleProperties[] = {
    {"max_isometric_force", "max_isometric_force"},
    {"optimal_fiber_length", "optimal_fiber_length"},
    {"tendon_slack_length", "tendon_slack_length"},
    {"pennation_angle_at_optimal", "pennation_angle"},
    {"max_contraction_velocity", "max_contraction_velocity"},
};

void parameter(Context& ctx, const XMLElement* e, const char* tag, const char* key, MuscleSpec& m) {
    const XMLElement* p = e ? child(e, tag) : nullptr;
    // Empty: not given, so the muscle model's default applies (OpenSim's rule).
    if (!p || emptyProperty(ctx, p, "muscle '" + m.name + "'")) return;
    m.parameters[key] = childNumber(ctx, e, tag, "muscle '" + m.name + "'", 0.0);
    m.parameterWhere[key] = ctx.at(p);
}

// A curve given as a function (Schutte1993, Delp1990, RigidTendonMuscle).
// False when the file gives no such curve (the model's default curve is then used).
bool curve(Context& ctx, const XMLElement* e, const char* tag, const char* key, MuscleSpec& m) {
    const XMLElement* f = findFunction(child(e, tag));
    if (f) m.curves[key].function = readFunction(ctx, f, "muscle '" + m.name + "' <" + tag + ">");
    return f != nullptr;
}

// OpenSim's quadrant ("x" is "+x"; WrapObject.cpp also takes "X", "ALL",
// "All", and "Unassigned" for all) in Sinew's words.
std::string quadrantOf(Context& ctx, const XMLElement* w) {
    std::string q = childText(w, "quadrant");
    if (q.empty() || q == "all" || q == "ALL" || q == "All" || q == "Unassigned") return "all";
    if (q.size() == 1) q = "+" + q;
    if (q.size() == 2 && q[1] >= 'X' && q[1] <= 'Z') q[1] = static_cast<char>(q[1] - 'X' + 'x');
    if (q.size() != 2 || (q[0] != '+' && q[0] != '-') || q[1] < 'x' || q[1] > 'z') {
        ctx.error(child(w, "quadrant"), describe(w), "<quadrant>: expected all, x, y, z, +x, ..., -z, got '" + q + "'");
        return "all";
    }
    return q;
}

// Every wrap object of the bodies' (and ground's) WrapObjectSets: cylinders,
// spheres, ellipsoids and tori into the spec; the type of every one by name,
// for the warnings about any other.
std::map<std::string, std::string> readWrapSurfaces(Context& ctx, const XMLElement* model, ModelSpec& spec) {
    std::map<std::string, std::string> types;
    std::vector<std::pair<const XMLElement*, std::string>> holders;
    if (const XMLElement* g = child(model, "Ground")) holders.push_back({g, "ground"});
    for (const XMLElement* b = child(child(child(model, "BodySet"), "objects"), "Body"); b;
         b = b->NextSiblingElement("Body"))
        holders.push_back({b, nameOf(b)});
    for (const auto& [holder, segment] : holders) {
        const XMLElement* objects = child(child(holder, "WrapObjectSet"), "objects");
        for (const XMLElement* w = objects ? objects->FirstChildElement() : nullptr; w; w = w->NextSiblingElement()) {
            const std::string type = w->Name();
            types[nameOf(w)] = type;
            WrapSurfaceSpec s;
            if (type == "WrapCylinder") s.kind = WrapSurfaceKind::Cylinder;
            else if (type == "WrapSphere") s.kind = WrapSurfaceKind::Sphere;
            else if (type == "WrapEllipsoid") s.kind = WrapSurfaceKind::Ellipsoid;
            else if (type == "WrapTorus") s.kind = WrapSurfaceKind::Torus;
            else continue;
            s.name = nameOf(w);
            s.where = ctx.at(w);
            s.segment = segment;
            s.frame.translation = childVec3(ctx, w, "translation", describe(w));
            s.frame.orientation = childVec3(ctx, w, "xyz_body_rotation", describe(w));
            if (s.kind == WrapSurfaceKind::Cylinder || s.kind == WrapSurfaceKind::Sphere)
                s.radius = childNumber(ctx, w, "radius", describe(w), 0.0);
            if (s.kind == WrapSurfaceKind::Cylinder) s.length = childNumber(ctx, w, "length", describe(w), 0.0);
            // OpenSim's defaults: WrapEllipsoid dimensions 0.05 0.05 0.05; WrapTorus inner 0.01, outer 0.05.
            if (s.kind == WrapSurfaceKind::Ellipsoid)
                s.dimensions = childVec3(ctx, w, "dimensions", describe(w), {0.05, 0.05, 0.05});
            if (s.kind == WrapSurfaceKind::Torus) {
                s.innerRadius = childNumber(ctx, w, "inner_radius", describe(w), 0.01);
                s.outerRadius = childNumber(ctx, w, "outer_radius", describe(w), 0.05);
            }
            s.quadrant = quadrantOf(ctx, w);
            s.active = childFlag(ctx, w, "active", describe(w), true);
            spec.wrapSurfaces.push_back(std::move(s));
        }
    }
    return types;
}

}  // namespace

void readForces(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames, ModelSpec& spec) {
    const XMLElement* forceSet = child(model, "ForceSet");
    const XMLElement* objects = child(forceSet, "objects");
    PathReader paths(ctx, layout, frames);
    const std::map<std::string, std::string> types = readWrapSurfaces(ctx, model, spec);
    const std::map<std::string, MuscleClass> classes = knownMuscleClasses();
    // Curves a class takes from the file but a muscle does not give: said once per curve.
    std::map<std::string, std::set<std::string>> defaulted;
    for (const XMLElement* e = objects ? objects->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
        const auto cls = classes.find(e->Name());
        if (cls == classes.end()) {
            if (readActuator(ctx, e, spec)) continue;  // osim_actuators.cpp
            // Contact and passive force elements (osim_forces.cpp); any other kind is listed.
            if (!readForceElement(ctx, e, layout, frames, spec)) ctx.notImported("ForceSet: " + describe(e));
            continue;
        }
        const OpenSimMuscleClass& reads = cls->second.reads;
        MuscleSpec m;
        m.name = nameOf(e);
        m.where = ctx.at(e);
        m.model = cls->second.model;
        m.rigidTendon = reads.rigidTendon;
        for (const auto& [property, key] : kMuscleProperties) parameter(ctx, e, property, key, m);
        for (const auto& p : reads.parameters)
            parameter(ctx, p.holder.empty() ? e : child(e, p.holder.c_str()), p.property.c_str(), p.key.c_str(), m);
        if (!reads.rigidTendonFlag.empty() && childFlag(ctx, e, reads.rigidTendonFlag.c_str(), describe(e), false))
            m.rigidTendon = true;
        for (const auto& c : reads.curves)
            if (!curve(ctx, e, c.element.c_str(), c.key.c_str(), m))
                defaulted[std::string(e->Name()) + " <" + c.element + ">"].insert(m.name);
        paths.read(e, m);
        spec.muscles.push_back(std::move(m));
    }

    for (const auto& [what, muscles] : defaulted) {
        std::string line = what + " is not given; the muscle model's default curve is used for: ";
        size_t i = 0;
        for (const auto& name : muscles) line += (i++ ? ", " : "") + name;
        ctx.warn(line);
    }
    // Wraps over surfaces Sinew does not have yet are dropped, naming every muscle they would change.
    std::map<std::string, std::set<std::string>> dropped;
    for (MuscleSpec& m : spec.muscles) {
        std::vector<PathWrapSpec> kept;
        for (const PathWrapSpec& w : m.wraps) {
            const auto t = types.find(w.surface);
            if (t == types.end())
                ctx.error(w.where, "muscle '" + m.name + "'", "wraps over unknown wrap object '" + w.surface + "'");
            else if (spec.findWrapSurface(w.surface))
                kept.push_back(w);
            else
                dropped[t->second].insert(m.name);
        }
        m.wraps = kept;
    }
    for (const auto& [type, muscles] : dropped) {
        std::string line = type + " wrapping is not applied (these paths go straight through the surface): ";
        size_t i = 0;
        for (const auto& m : muscles) line += (i++ ? ", " : "") + m;
        ctx.warn(line);
    }

    // Muscle groups (ObjectGroups of the ForceSet), keeping the muscles only.
    std::set<std::string> muscles;
    for (const auto& m : spec.muscles) muscles.insert(m.name);
    // A name given twice: OpenSim keeps both ObjectGroups in the Set, but every
    // look-up by name (Set::getGroup, ArrayPtrs::getIndex in OpenSim/Common) finds the
    // first, so the first is the group; the later one is dropped with a warning.
    std::map<std::string, int> firstLine;
    const XMLElement* groups = child(forceSet, "groups");
    for (const XMLElement* g = groups ? groups->FirstChildElement("ObjectGroup") : nullptr; g;
         g = g->NextSiblingElement("ObjectGroup")) {
        MuscleGroupSpec group;
        group.name = nameOf(g);
        group.where = ctx.at(g);
        if (const auto [it, first] = firstLine.emplace(group.name, g->GetLineNum()); !first) {
            ctx.warn(g->GetLineNum(), "group '" + group.name + "'",
                     "duplicate name (first defined at line " + std::to_string(it->second) +
                         "); OpenSim finds the first group of a name, so this one is ignored");
            continue;
        }
        for (const std::string& member : words(childText(g, "members")))
            if (muscles.count(member)) group.muscles.push_back(member);
        if (!group.muscles.empty()) spec.groups.push_back(std::move(group));
    }
}

}  // namespace sinew::osim
