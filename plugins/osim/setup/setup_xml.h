// What the OpenSim setup readers share (external loads, inverse dynamics):
// opening an OpenSimDocument and resolving the paths it names.
#pragma once

#include <memory>
#include <string>

#include <tinyxml2.h>

#include "spec/model_error.h"

namespace sinew::osim {

/// A parsed XML file and the element under <OpenSimDocument> (or the root)
/// named `tag`. @throws ModelError naming file and line: unreadable, malformed,
/// no such element.
struct SetupDocument {
    std::string file;
    std::unique_ptr<tinyxml2::XMLDocument> doc;
    const tinyxml2::XMLElement* element = nullptr;
    int version = 0;   ///< OpenSimDocument's Version attribute (20302, 40000, ...)
};
SetupDocument openSetupDocument(const std::string& path, const char* tag, const char* kind);

/// A file name from a setup, relative to the setup's folder unless absolute;
/// "" for an empty or "Unassigned" value.
std::string setupPath(const std::string& setupFile, const std::string& value);

}  // namespace sinew::osim
