// OpenSim marker-set files (gait2354_Scale_MarkerSet.xml): markers that replace
// or join a model's, as OpenSim's Model::updateMarkerSet does.
#include <set>

#include "scaling/scale_setup.h"
#include "setup_document.h"

namespace sinew {

using namespace osim;

namespace {

// The body a 4.x <socket_parent_frame> names. A marker-set file stands
// outside any model, so only paths to a body (or ground) can be resolved:
// "/bodyset/NAME", "NAME", "/ground".
bool bodyOfSocket(const std::string& path, std::string& body) {
    std::string p = path;
    while (p.rfind("../", 0) == 0) p = p.substr(3);
    if (!p.empty() && p[0] == '/') p = p.substr(1);
    if (p.rfind("bodyset/", 0) == 0) p = p.substr(8);
    if (p.empty() || p.find('/') != std::string::npos) return false;
    body = p;
    return true;
}

}  // namespace

void readMarkerSetFile(const std::string& path, ModelSpec& spec, const DiagnosticPolicy& diagnostics) {
    SetupDocument d;
    openSetupDocument(path, "marker set", "MarkerSet", d);
    Context& ctx = *d.ctx;
    std::vector<MarkerSpec> read;
    std::set<std::string> names;
    const XMLElement* objects = child(d.top, "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
        const std::string element = describe(e);
        if (std::string(e->Name()) != "Marker") {
            ctx.warn(e->GetLineNum(), element, "not a <Marker>: left out");
            continue;
        }
        MarkerSpec m;
        m.name = nameOf(e);
        m.where = ctx.at(e);
        if (m.name.empty()) {
            ctx.error(e, element, "a marker needs a name");
            continue;
        }
        if (!names.insert(m.name).second) ctx.error(e, element, "a second marker named '" + m.name + "' in this file");
        if (!child(e, "location")) ctx.error(e, element, "a marker needs a <location>");
        m.location = childVec3(ctx, e, "location", element);
        m.fixed = childFlag(ctx, e, "fixed", element, false);
        const XMLElement* socket = child(e, "socket_parent_frame");
        const XMLElement* body = child(e, "body");
        if (socket) {
            if (!bodyOfSocket(textOf(socket), m.segment)) {
                ctx.error(socket, element,
                          "<socket_parent_frame> '" + textOf(socket) +
                              "': a marker-set file can name a body only (/bodyset/NAME or /ground), not a frame "
                              "inside the model");
                continue;
            }
        } else if (body) {
            m.segment = textOf(body);
        } else {
            ctx.error(e, element, "a marker needs a <body> (2.x/3.x) or a <socket_parent_frame> (4.x)");
            continue;
        }
        if (m.segment != "ground" && !spec.findSegment(m.segment)) {
            std::string known;
            for (const SegmentSpec& s : spec.segments) known += (known.empty() ? "" : ", ") + s.name;
            ctx.error(socket ? socket : body, element,
                      "marker on body '" + m.segment + "', which model '" + spec.name + "' does not have (bodies: " +
                          known + ")");
            continue;
        }
        read.push_back(std::move(m));
    }
    if (!objects) ctx.error(d.top, describe(d.top), "a <MarkerSet> needs <objects>");
    ctx.throwIfErrors();
    reportWarnings(ctx, diagnostics);
    for (MarkerSpec& m : read) {
        bool replaced = false;
        for (MarkerSpec& old : spec.markers)
            if (old.name == m.name) {
                old = m;
                replaced = true;
            }
        if (!replaced) spec.markers.push_back(std::move(m));
    }
}

}  // namespace sinew
