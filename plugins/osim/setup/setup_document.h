// Opening an OpenSim XML document that is not a model (setup files, marker
// sets, ExternalLoads): its bytes checked, parsed by tinyxml2, errors located;
// the paths it names resolved. Shared by every reader in plugins/osim/setup.
#pragma once

#include <memory>
#include <string>

#include <tinyxml2.h>

#include "../xml_values.h"

namespace sinew::osim {

/// A parsed document and the Context that locates its problems.
struct SetupDocument {
    tinyxml2::XMLDocument doc;
    std::unique_ptr<Context> ctx;
    /// The root <OpenSimDocument>'s child named `tag`, or (for a file whose
    /// root is that element) the root itself.
    const XMLElement* top = nullptr;
};

/// Reads `path` (`kind` names the format in messages, e.g. "ScaleTool setup")
/// and finds its `tag` element.
/// @throws ModelError naming file and line: unreadable or malformed, no `tag`.
void openSetupDocument(const std::string& path, const std::string& kind, const char* tag, SetupDocument& out);

/// The items of a set property: parent/<setTag>/objects/<itemTag>... (itemTag
/// nullptr: every element).
std::vector<const XMLElement*> setItems(const XMLElement* parent, const char* setTag, const char* itemTag);

/// A file name from a setup, relative to the setup's folder unless absolute
/// (resolveRelativeTo); "" for an empty or "Unassigned" value.
std::string setupPath(const std::string& setupFile, const std::string& value);

/// Hands the context's warnings to `diagnostics`.
void reportWarnings(const Context& ctx, const DiagnosticPolicy& diagnostics);

}  // namespace sinew::osim
