// The native YAML text of a model, for downloads (written by the yaml plugin).
#pragma once

#include <string>

#include "spec/model_spec.h"

namespace sinew::server {

/// Writes `spec` with the yaml importer plugin into a private temporary
/// folder and returns the file's text; the folder is removed.
std::string modelYamlText(const ModelSpec& spec);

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
