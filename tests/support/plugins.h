// Loads the build's plugins once per test process.
#pragma once

#include <string>

#include "spec/model_spec.h"

namespace sinew::test {
void loadBuildPlugins();
/// models/<name>/model.yaml in the source tree.
std::string shippedModel(const std::string& name);
/// The shipped delp1990 model, read once (plugins loaded).
const ModelSpec& delp1990Spec();
/// The ModelError text from reading the model file `path` (plugins loaded), "" if it reads.
std::string modelErrorOf(const std::string& path);
/// True and the folder if ../shared/reference/<sub> exists.
bool referenceDir(const std::string& sub, std::string& dir);
}  // namespace sinew::test
