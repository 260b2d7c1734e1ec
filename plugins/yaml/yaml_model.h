// The yaml plugin's two halves; register.cpp wires them into the registry.
#pragma once

#include <iosfwd>
#include <string>

#include "spec/model_spec.h"

namespace sinew::yamlmodel {

/// Parses and validates a model file (docs/model-format.md).
/// @throws ModelError with every problem found, each with file and line.
ModelSpec readModel(const std::string& path);

/// Writes `spec` as model-format text, angles in degrees, numbers exact.
void writeModel(const ModelSpec& spec, std::ostream& out);

}  // namespace sinew::yamlmodel
