// Reading values out of an OpenSim XML document, every problem located by file and line.
#pragma once

#include <string>
#include <vector>

#include <tinyxml2.h>

#include "spec/diagnostics.h"
#include "spec/model_error.h"
#include "spec/model_spec.h"

namespace sinew::osim {

using tinyxml2::XMLElement;

/// What the whole import shares: the file, the problems found so far, and the
/// warnings to report once the file has been read (the elements read but not
/// carried over go in one of them).
class Context {
public:
    explicit Context(std::string file) : file_(std::move(file)) {}

    const std::string& file() const { return file_; }
    SourceLocation at(const XMLElement* e) const { return {file_, e ? e->GetLineNum() : 0}; }
    /// An error: the import fails, with every error found.
    void error(const XMLElement* e, const std::string& element, const std::string& message) {
        errors_.add(at(e), element, message);
    }
    void error(const SourceLocation& where, const std::string& element, const std::string& message) {
        errors_.add(where, element, message);
    }
    /// Something read but not used, e.g. "ConstraintSet: WeldConstraint 'w'"; one warning lists all.
    void notImported(const std::string& what) { notImported_.push_back(what); }
    /// A warning, reported by report() if the import succeeds. `line` 0: about the whole file.
    void warn(int line, const std::string& element, const std::string& message) {
        warnings_.push_back({{file_, line}, element, message});
    }
    void warn(const std::string& message) { warn(0, "", message); }

    void throwIfErrors() const { errors_.throwIfAny(); }
    /// The warnings, the not-imported list first.
    std::vector<Diagnostic> warnings() const;
    /// Hands every warning to `diagnostics` and lists it in spec.importWarnings
    /// as "line N: ELEMENT: MESSAGE" (without the file, which the spec names).
    void report(const DiagnosticPolicy& diagnostics, ModelSpec& spec) const;

private:
    std::string file_;
    DiagnosticList errors_;
    std::vector<std::string> notImported_;
    std::vector<Diagnostic> warnings_;
};

/// "CustomJoint 'knee_r'": how messages name an element.
std::string describe(const XMLElement* e);
std::string nameOf(const XMLElement* e);
/// The element's text without surrounding white space ("" for none).
std::string textOf(const XMLElement* e);
/// Child element by tag, or nullptr.
const XMLElement* child(const XMLElement* e, const char* tag);
/// The child's text; "" when absent.
std::string childText(const XMLElement* e, const char* tag);
/// Whitespace-separated names (OpenSim's list properties).
std::vector<std::string> words(const std::string& text);

/// Numbers of `e`'s text; an error (and false) for a token that is not a finite number.
bool readNumbers(Context& ctx, const XMLElement* e, const std::string& element, std::vector<double>& out);
/// True (with a warning naming the line) when `e` is present but empty, as
/// `<curviness></curviness>`: OpenSim then keeps the property's default, so the
/// caller treats it as absent.
bool emptyProperty(Context& ctx, const XMLElement* e, const std::string& element);
/// A child holding one number; `fallback` when absent or empty (a warning). An error if malformed.
double childNumber(Context& ctx, const XMLElement* parent, const char* tag, const std::string& element,
                   double fallback);
/// A child holding exactly three numbers; `fallback` when absent or empty (a warning).
Vec3d childVec3(Context& ctx, const XMLElement* parent, const char* tag, const std::string& element,
                const Vec3d& fallback = {0, 0, 0});
/// A child holding true or false; `fallback` when absent.
bool childFlag(Context& ctx, const XMLElement* parent, const char* tag, const std::string& element, bool fallback);
/// The last component of a socket path ("/jointset/knee_r/knee_angle_r" -> "knee_angle_r").
std::string lastComponent(const std::string& path);

}  // namespace sinew::osim
