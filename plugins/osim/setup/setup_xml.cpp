#include "setup/setup_xml.h"

#include <cstring>

#include "util/xml_text.h"
#include "xml_values.h"

namespace sinew::osim {

SetupDocument openSetupDocument(const std::string& path, const char* tag, const char* kind) {
    const XmlText xml = readXmlText(path, kind);
    SetupDocument d;
    d.file = path;
    d.doc = std::make_unique<tinyxml2::XMLDocument>();
    d.doc->Parse(xml.text.c_str(), xml.text.size());
    if (d.doc->Error())
        throw ModelError({path, d.doc->ErrorLineNum()}, "", std::string("malformed XML: ") + d.doc->ErrorName());
    const XMLElement* root = d.doc->RootElement();
    if (!root) throw ModelError({path, 1}, "", std::string("the file holds no element; expected <") + tag + ">");
    if (std::strcmp(root->Name(), "OpenSimDocument") == 0) {
        d.version = root->IntAttribute("Version", 0);
        d.element = child(root, tag);
    } else if (std::strcmp(root->Name(), tag) == 0) {
        d.element = root;
    }
    if (!d.element)
        throw ModelError({path, root->GetLineNum()}, describe(root),
                         std::string("not an OpenSim ") + kind + ": expected <" + tag + "> (in <OpenSimDocument>)");
    return d;
}

std::string setupPath(const std::string& setupFile, const std::string& value) {
    if (value.empty() || value == "Unassigned") return "";
    if (value[0] == '/') return value;
    const size_t slash = setupFile.find_last_of('/');
    return slash == std::string::npos ? value : setupFile.substr(0, slash + 1) + value;
}

}  // namespace sinew::osim
