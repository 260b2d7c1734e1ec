#include <cstring>
#include <memory>
#include <sstream>

#include "model/model.h"
#include "osim_forces.h"
#include "osim_model.h"
#include "osim_actuators.h"
#include "osim_reader.h"
#include "spec/validate.h"
#include "util/xml_text.h"

namespace sinew::osim {
namespace {

void readMeshes(Context& ctx, const XMLElement* body, SegmentSpec& s) {
    const std::string element = describe(body);
    // Sinew keeps one mesh scale per segment (what scaling gives every mesh
    // of a body); a body whose meshes are scaled differently keeps the first's.
    bool scaled = false;
    auto scaleOf = [&](const XMLElement* holder) {
        if (!child(holder, "scale_factors")) return;
        const Vec3d f = childVec3(ctx, holder, "scale_factors", element, {1, 1, 1});
        if (!scaled) {
            s.meshScale = f;
            scaled = true;
        } else if (f != s.meshScale) {
            ctx.warn(holder->GetLineNum(), element,
                     "meshes scaled differently (" + std::to_string(f[0]) + " " + std::to_string(f[1]) + " " +
                         std::to_string(f[2]) + "): every mesh of the segment gets the first one's scale");
        }
    };
    // 4.x: attached_geometry/Mesh/mesh_file.
    for (const XMLElement* m = child(child(body, "attached_geometry"), "Mesh"); m; m = m->NextSiblingElement("Mesh"))
        if (!childText(m, "mesh_file").empty()) {
            s.meshes.push_back(childText(m, "mesh_file"));
            scaleOf(m);
        }
    // 3.x: VisibleObject/GeometrySet/objects/DisplayGeometry/geometry_file; 2.x: VisibleObject/geometry_files.
    const XMLElement* visible = child(body, "VisibleObject");
    for (const XMLElement* d = child(child(child(visible, "GeometrySet"), "objects"), "DisplayGeometry"); d;
         d = d->NextSiblingElement("DisplayGeometry"))
        if (!childText(d, "geometry_file").empty()) {
            s.meshes.push_back(childText(d, "geometry_file"));
            scaleOf(d);
        }
    for (const std::string& f : words(childText(visible, "geometry_files"))) s.meshes.push_back(f);
    // 2.x/3.x: the VisibleObject's own factors scale all its geometry.
    if (visible && child(visible, "scale_factors") && !s.meshes.empty()) {
        const Vec3d f = childVec3(ctx, visible, "scale_factors", element, {1, 1, 1});
        for (int k = 0; k < 3; ++k) s.meshScale[k] *= f[k];
    }
}

// A list's entries that Sinew does not carry over, named in the warning.
void listNotImported(Context& ctx, const XMLElement* model, const char* set) {
    const XMLElement* objects = child(child(model, set), "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement() : nullptr; e; e = e->NextSiblingElement())
        ctx.notImported(std::string(set) + ": " + describe(e));
}

// OpenSim's markers become ModelSpec::markers (what IK fits and scaling
// measures), with <fixed> ("do not move when placing markers").
void readMarkers(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames, ModelSpec& spec) {
    const XMLElement* objects = child(child(model, "MarkerSet"), "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement("Marker") : nullptr; e;
         e = e->NextSiblingElement("Marker")) {
        MarkerSpec m;
        m.name = nameOf(e);
        m.where = ctx.at(e);
        m.fixed = childFlag(ctx, e, "fixed", describe(e), false);
        const Vec3d location = childVec3(ctx, e, "location", describe(e));
        if (layout == Layout::JointsInBodies) {
            m.segment = childText(e, "body");
            m.location = location;
        } else {
            const XMLElement* s = child(e, "socket_parent_frame");
            Placement where;
            if (!s || !frames->resolve(textOf(s), "/", s, describe(e), where)) {
                if (!s) ctx.error(e, describe(e), "Marker has no <socket_parent_frame>");
                continue;
            }
            m.segment = where.segment;
            m.location = transformPoint(where.frame, location);
        }
        spec.markers.push_back(std::move(m));
    }
}

// Landmarks: the PhysicalOffsetFrames a body (or ground) holds among its
// <components> that carry no geometry, frames that only mark "another location
// of interest on the Body" (OpenSim's description of PhysicalOffsetFrames in
// 4.x files); the .osim writer writes Sinew's landmarks so. Frames with attached geometry (as a mesh's
// offset) are not landmarks.
void readLandmarks(Context& ctx, const XMLElement* model, const FrameResolver& frames, ModelSpec& spec) {
    std::vector<std::pair<const XMLElement*, std::string>> holders;
    if (const XMLElement* g = child(model, "Ground")) holders.push_back({g, "/ground"});
    for (const XMLElement* b = child(child(child(model, "BodySet"), "objects"), "Body"); b;
         b = b->NextSiblingElement("Body"))
        holders.push_back({b, "/bodyset/" + nameOf(b)});
    for (const auto& [holder, path] : holders)
        for (const XMLElement* f = child(child(holder, "components"), "PhysicalOffsetFrame"); f;
             f = f->NextSiblingElement("PhysicalOffsetFrame")) {
            if (child(f, "attached_geometry") && child(child(f, "attached_geometry"), "Mesh")) continue;
            Placement where;
            if (!frames.resolve(path + "/" + nameOf(f), "/", f, describe(f), where)) continue;
            LandmarkSpec l;
            l.name = nameOf(f);
            l.segment = where.segment;
            l.location = where.frame.translation;
            l.where = ctx.at(f);
            spec.landmarks.push_back(std::move(l));
        }
}

}  // namespace

namespace {
std::string inertiaText(const std::array<double, 6>& I) {
    std::ostringstream values;
    for (size_t k = 0; k < I.size(); ++k) values << (k ? " " : "") << I[k];
    return values.str();
}

// An inertia no rigid body can have, as OpenSim 4 treats it (Body::getInertia,
// OpenSim/Simulation/SimbodyEngine/Body.cpp):
// - on a massless body, OpenSim warns and resets it to zero: so does Sinew;
// - otherwise OpenSim hands it to SimTK::Inertia, whose triangle-inequality test
//   (Inertia_::errChk) runs only in builds without NDEBUG: OpenSim's released
//   builds simulate with the inertia as written, its debug builds catch the throw
//   and put a sphere of diagonal |diag|/sqrt(3) in its place ("we have models we
//   have released with bad inertias", the toes of the gait2354 family: 0 0 Izz).
//   Sinew's Simbody checks (Debian builds it without NDEBUG), so Sinew keeps the
//   largest principal moment and its axis and raises the two smaller ones just
//   enough (raiseToTriangleInequality): a spin about the largest axis has the
//   file's inertia, as in OpenSim's released builds, and about the others
//   (c-a-b)/2 more (docs/osim.md gives the toes' figures).
// - a negative principal moment has no nearby physical inertia (the kinetic
//   energy of a spin about that axis is negative): kept, warned about, and
//   refused for forward dynamics (engine/model/skeleton.cpp makeBody).
void adoptInertiaAsOpenSim(Context& ctx, const std::string& element, SegmentSpec& s) {
    if (hasPhysicalInertia(s)) return;
    const std::string given = inertiaText(s.inertia);
    if (s.mass == 0) {
        s.inertia = {0, 0, 0, 0, 0, 0};
        ctx.warn(s.where.line, element,
                 "massless body with a nonzero inertia (Ixx Iyy Izz Ixy Ixz Iyz: " + given +
                     "): the inertia is reset to zero, as OpenSim does (Body::getInertia)");
        return;
    }
    std::array<double, 6> raised;
    if (raiseToTriangleInequality(s.inertia, raised)) {
        const std::array<double, 3> before = principalMoments(s.inertia), after = principalMoments(raised);
        s.inertia = raised;
        std::ostringstream m;
        m << "inertia breaks the triangle inequality (Ixx Iyy Izz Ixy Ixz Iyz: " << given << "; principal moments "
          << before[0] << " " << before[1] << " " << before[2] << "): the two smaller principal moments are raised to "
          << after[0] << " " << after[1] << " so that the largest, kept with its axis, is their sum (now " << inertiaText(raised)
          << "); OpenSim's released builds pass the inertia to Simbody as written, unchecked, which this Simbody "
             "refuses: about the largest principal axis the two agree, about the others Sinew's is larger by "
          << (after[0] - std::max(before[0], 0.0)) << " kg m^2";
        ctx.warn(s.where.line, element, m.str());
        return;
    }
    ctx.warn(s.where.line, element,
             "inertia is not physical (Ixx Iyy Izz Ixy Ixz Iyz: " + given + "): " + inertiaProblem(s) +
                 ", with a negative principal moment (a spin about that axis would have negative kinetic energy); "
                 "kinematic and static analyses use a point mass here, forward dynamics of this model is refused");
}
}  // namespace

void readBodies(Context& ctx, const XMLElement* model, Layout layout, ModelSpec& spec) {
    const XMLElement* objects = child(child(model, "BodySet"), "objects");
    for (const XMLElement* b = objects ? objects->FirstChildElement() : nullptr; b; b = b->NextSiblingElement()) {
        const std::string element = describe(b);
        if (std::strcmp(b->Name(), "Body") != 0) {
            ctx.error(b, element, std::string("body type ") + b->Name() + " is not supported");
            continue;
        }
        // The old layout lists ground as a body.
        if (layout == Layout::JointsInBodies && nameOf(b) == "ground") continue;
        if (nameOf(b) == "ground") {
            // OpenSim 4 tells them apart by path (/ground, /bodyset/ground);
            // Sinew's segments and joints name frames by name only.
            ctx.error(b, element,
                      "a Body named 'ground' beside the model's <Ground>: 'ground' is the name of the fixed frame "
                      "(/ground), so sockets could not tell them apart in Sinew; rename the body");
            continue;
        }
        SegmentSpec s;
        s.name = nameOf(b);
        s.where = ctx.at(b);
        s.mass = childNumber(ctx, b, "mass", element, 0.0);
        s.massCenter = childVec3(ctx, b, "mass_center", element);
        if (const XMLElement* inertia = child(b, "inertia")) {
            // 4.x: Ixx Iyy Izz Ixy Ixz Iyz about the mass center, as Sinew's.
            std::vector<double> v;
            if (emptyProperty(ctx, inertia, element)) {
                // OpenSim's default: no inertia.
            } else if (readNumbers(ctx, inertia, element, v)) {
                if (v.size() == 6) std::copy(v.begin(), v.end(), s.inertia.begin());
                else ctx.error(inertia, element, "<inertia>: expected 6 numbers, got " + std::to_string(v.size()));
            }
        } else {
            const char* tags[6] = {"inertia_xx", "inertia_yy", "inertia_zz", "inertia_xy", "inertia_xz", "inertia_yz"};
            for (int k = 0; k < 6; ++k) s.inertia[k] = childNumber(ctx, b, tags[k], element, 0.0);
        }
        adoptInertiaAsOpenSim(ctx, element, s);
        readMeshes(ctx, b, s);
        spec.segments.push_back(std::move(s));
    }
}

ModelSpec readModel(const std::string& path, const DiagnosticPolicy& diagnostics) {
    const XmlText xml = readXmlText(path, "OpenSim model");
    tinyxml2::XMLDocument doc;
    doc.Parse(xml.text.c_str(), xml.text.size());
    // tinyxml2 stops at TINYXML2_MAX_ELEMENT_DEPTH instead of recursing on
    // (OpenSim's deepest documents are about 12 levels).
    if (doc.ErrorID() == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED)
        throw ModelError({path, doc.ErrorLineNum()}, "",
                         "malformed XML: elements are nested more than " +
                             std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) + " deep");
    if (doc.Error()) throw ModelError({path, doc.ErrorLineNum()}, "", std::string("malformed XML: ") + doc.ErrorName());

    Context ctx(path);
    for (const Diagnostic& w : xml.warnings) ctx.warn(w.where.line, w.element, w.message);
    const XMLElement* root = doc.RootElement();
    if (!root)
        throw ModelError({path, 1}, "",
                         "not an OpenSim model: the file holds no element (only a declaration, comments or a "
                         "<!DOCTYPE>); expected <OpenSimDocument> holding a <Model>");
    const XMLElement* model = std::strcmp(root->Name(), "OpenSimDocument") == 0 ? child(root, "Model") : nullptr;
    if (!model)
        throw ModelError(ctx.at(root), "",
                         std::string("not an OpenSim model: expected <OpenSimDocument> holding a <Model>, got <") +
                             root->Name() + ">" + (std::strcmp(root->Name(), "OpenSimDocument") == 0 ? " without one" : ""));
    const int version = root->IntAttribute("Version", 0);
    // 4.x files (document version 30500 and later) have a JointSet and sockets.
    const Layout layout = child(model, "JointSet") ? Layout::Sockets : Layout::JointsInBodies;
    if (layout == Layout::Sockets && version > 0 && version < 30500)
        ctx.warn(root->GetLineNum(), "", "document version " + std::to_string(version) +
                                             " with a JointSet: read as the 4.x layout");

    ModelSpec spec;
    spec.name = nameOf(model);
    spec.sourceFile = path;
    spec.credits = childText(model, "credits");
    spec.gravity = childVec3(ctx, model, "gravity", describe(model), spec.gravity);
    // OpenSim reads "meters", "METERS", "m" and "M" as meters (Units.cpp); its own
    // example bouncing_block.osim writes "m".
    const std::string lengthUnits = childText(model, "length_units");
    if (!lengthUnits.empty() && lengthUnits != "meters" && lengthUnits != "METERS" && lengthUnits != "m" &&
        lengthUnits != "M")
        ctx.error(child(model, "length_units"), describe(model), "length_units must be meters, got '" + lengthUnits + "'");

    std::unique_ptr<FrameResolver> frames;
    if (layout == Layout::Sockets) frames = std::make_unique<FrameResolver>(ctx, model);
    readBodies(ctx, model, layout, spec);
    readJoints(ctx, model, layout, frames.get(), spec);
    readConstraints(ctx, model, spec);
    readForces(ctx, model, layout, frames.get(), spec);
    readMarkers(ctx, model, layout, frames.get(), spec);
    readContactGeometry(ctx, model, layout, frames.get(), spec);
    readPointOnLineConstraints(ctx, model, layout, frames.get(), spec);
    if (frames) readLandmarks(ctx, model, *frames, spec);
    readControllers(ctx, model, spec);  // osim_actuators.cpp
    for (const char* set : {"ProbeSet", "ComponentSet"})
        listNotImported(ctx, model, set);
    ctx.throwIfErrors();

    validateModelSpec(spec);
    // Only a model that is read has its warnings reported, as before.
    ctx.report(diagnostics, spec);
    return spec;
}

}  // namespace sinew::osim
