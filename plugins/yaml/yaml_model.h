// The yaml plugin's two halves; register.cpp wires them into the registry.
#pragma once

#include <iosfwd>
#include <string>

#include "plugin/registry.h"
#include "spec/model_spec.h"

namespace sinew::yamlmodel {

/// Parses and validates a model file (docs/model-format.md). A `skeleton:`
/// key reads that file first, with its own importer and `options`; `include:`
/// adds the muscle overlays it lists.
/// @throws ModelError with every problem found, each with file and line.
ModelSpec readModel(const std::string& path, const ImportOptions& options = {});

/// Parses a muscle overlay (curves, muscles, landmarks, markers, groups that reference
/// `base` by name), adds it to `base` and validates the result.
/// @throws ModelError with every problem found, each with file and line.
ModelSpec readOverlay(const std::string& path, ModelSpec base, const ImportOptions& options = {});

/// Writes `spec` as model-format text, angles in degrees, numbers exact.
void writeModel(const ModelSpec& spec, std::ostream& out);

}  // namespace sinew::yamlmodel
