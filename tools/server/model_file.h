// The text of a model file, for downloads: native YAML (the yaml plugin) or
// OpenSim .osim (the osim plugin).
#pragma once

#include <string>

#include "spec/model_spec.h"

namespace sinew::server {

/// Writes `spec` with the yaml importer plugin into a private temporary
/// folder and returns the file's text; the folder is removed.
std::string modelYamlText(const ModelSpec& spec);
/// The same with the writer `extension` selects (".yaml", ".osim"); throws
/// ModelError (a model OpenSim's vocabulary cannot hold) as the writer does.
std::string modelFileText(const ModelSpec& spec, const std::string& extension);

/// A private temporary folder, removed with everything in it on destruction.
class TemporaryFolder {
public:
    TemporaryFolder();
    ~TemporaryFolder();
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

}  // namespace sinew::server
