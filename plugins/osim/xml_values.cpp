#include "xml_values.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

namespace sinew::osim {

std::vector<Diagnostic> Context::warnings() const {
    std::vector<Diagnostic> out;
    if (!notImported_.empty()) {
        std::string line = "not imported (Sinew has no counterpart yet): ";
        for (size_t i = 0; i < notImported_.size(); ++i) line += (i ? "; " : "") + notImported_[i];
        out.push_back({{file_, 0}, "", line});
    }
    out.insert(out.end(), warnings_.begin(), warnings_.end());
    return out;
}

void Context::report(const DiagnosticPolicy& diagnostics, ModelSpec& spec) const {
    for (const Diagnostic& d : warnings()) {
        std::string text = d.where.line > 0 ? "line " + std::to_string(d.where.line) + ": " : "";
        if (!d.element.empty()) text += d.element + ": ";
        spec.importWarnings.push_back(text + d.message);
        diagnostics.warning(d);
    }
}

std::string nameOf(const XMLElement* e) {
    const char* n = e ? e->Attribute("name") : nullptr;
    return n ? n : "";
}

std::string describe(const XMLElement* e) {
    if (!e) return "";
    const std::string n = nameOf(e);
    return n.empty() ? std::string(e->Name()) : std::string(e->Name()) + " '" + n + "'";
}

std::string textOf(const XMLElement* e) {
    const char* t = e ? e->GetText() : nullptr;
    if (!t) return "";
    std::string s(t);
    const size_t a = s.find_first_not_of(" \t\r\n");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r\n") - a + 1);
}

const XMLElement* child(const XMLElement* e, const char* tag) { return e ? e->FirstChildElement(tag) : nullptr; }

std::string childText(const XMLElement* e, const char* tag) { return textOf(child(e, tag)); }

std::vector<std::string> words(const std::string& text) {
    std::vector<std::string> out;
    size_t i = 0;
    while (i < text.size()) {
        while (i < text.size() && std::strchr(" \t\r\n", text[i])) ++i;
        const size_t start = i;
        while (i < text.size() && !std::strchr(" \t\r\n", text[i])) ++i;
        if (i > start) out.push_back(text.substr(start, i - start));
    }
    return out;
}

bool readNumbers(Context& ctx, const XMLElement* e, const std::string& element, std::vector<double>& out) {
    out.clear();
    for (const std::string& w : words(textOf(e))) {
        errno = 0;
        char* end = nullptr;
        const double v = std::strtod(w.c_str(), &end);
        if (end != w.c_str() + w.size() || errno == ERANGE || !std::isfinite(v)) {
            ctx.error(e, element, std::string("<") + e->Name() + ">: expected numbers, got '" + w + "'");
            return false;
        }
        out.push_back(v);
    }
    return true;
}

bool emptyProperty(Context& ctx, const XMLElement* e, const std::string& element) {
    if (!e || !textOf(e).empty() || e->FirstChildElement()) return false;
    ctx.warn(e->GetLineNum(), element, std::string("<") + e->Name() + "> is empty; its default is used, as OpenSim does");
    return true;
}

namespace {
// The child's numbers, exactly `count` of them; false (an error if malformed) otherwise.
// An empty child is as if absent (OpenSim's Property::readFromXMLElement keeps the
// default when a property holds fewer values than it needs), with a warning.
bool childNumbers(Context& ctx, const XMLElement* parent, const char* tag, const std::string& element, size_t count,
                  std::vector<double>& v) {
    const XMLElement* e = child(parent, tag);
    if (!e || emptyProperty(ctx, e, element) || !readNumbers(ctx, e, element, v)) return false;
    if (v.size() == count) return true;
    ctx.error(e, element, std::string("<") + tag + ">: expected " + (count == 1 ? std::string("one number") : std::to_string(count) + " numbers") +
                              ", got " + std::to_string(v.size()));
    return false;
}
}  // namespace

double childNumber(Context& ctx, const XMLElement* parent, const char* tag, const std::string& element,
                   double fallback) {
    std::vector<double> v;
    return childNumbers(ctx, parent, tag, element, 1, v) ? v[0] : fallback;
}

Vec3d childVec3(Context& ctx, const XMLElement* parent, const char* tag, const std::string& element,
                const Vec3d& fallback) {
    std::vector<double> v;
    return childNumbers(ctx, parent, tag, element, 3, v) ? Vec3d{v[0], v[1], v[2]} : fallback;
}

bool childFlag(Context& ctx, const XMLElement* parent, const char* tag, const std::string& element, bool fallback) {
    const XMLElement* e = child(parent, tag);
    if (!e) return fallback;
    const std::string t = textOf(e);
    if (t == "true" || t == "1") return true;
    if (t == "false" || t == "0") return false;
    ctx.error(e, element, std::string("<") + tag + ">: expected true or false, got '" + t + "'");
    return fallback;
}

std::string lastComponent(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

}  // namespace sinew::osim
