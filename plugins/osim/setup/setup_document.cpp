#include "setup_document.h"

#include <cstring>

#include "scaling/scale_setup.h"
#include "util/xml_text.h"

namespace sinew::osim {

void openSetupDocument(const std::string& path, const std::string& kind, const char* tag, SetupDocument& out) {
    const XmlText xml = readXmlText(path, kind);
    out.doc.Parse(xml.text.c_str(), xml.text.size());
    if (out.doc.Error())
        throw ModelError({path, out.doc.ErrorLineNum()}, "", std::string("malformed XML: ") + out.doc.ErrorName());
    out.ctx = std::make_unique<Context>(path);
    for (const Diagnostic& w : xml.warnings) out.ctx->warn(w.where.line, w.element, w.message);
    const XMLElement* root = out.doc.RootElement();
    if (!root) throw ModelError({path, 1}, "", "not an OpenSim " + kind + ": the file holds no element");
    if (std::strcmp(root->Name(), tag) == 0) out.top = root;
    else if (std::strcmp(root->Name(), "OpenSimDocument") == 0) out.top = child(root, tag);
    if (!out.top)
        throw ModelError(out.ctx->at(root), "",
                         "not an OpenSim " + kind + ": expected <OpenSimDocument> holding a <" + tag + ">, got <" +
                             root->Name() + ">" +
                             (std::strcmp(root->Name(), "OpenSimDocument") == 0 ? " without one" : ""));
}

std::vector<const XMLElement*> setItems(const XMLElement* parent, const char* setTag, const char* itemTag) {
    std::vector<const XMLElement*> out;
    const XMLElement* objects = child(child(parent, setTag), "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement(itemTag) : nullptr; e;
         e = e->NextSiblingElement(itemTag))
        out.push_back(e);
    return out;
}

std::string setupPath(const std::string& setupFile, const std::string& value) {
    return isUnassignedFile(value) ? "" : resolveRelativeTo(setupFile, value);
}

void reportWarnings(const Context& ctx, const DiagnosticPolicy& diagnostics) {
    for (const Diagnostic& d : ctx.warnings()) diagnostics.warning(d);
}

}  // namespace sinew::osim
