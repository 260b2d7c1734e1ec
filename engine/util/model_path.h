// Finding models and their meshes on disk.
#pragma once

#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew {

/// A model argument as users give it: a model file, a folder holding
/// model.yaml, or the name of a shipped model (`delp1990`), looked up in
/// SINEW_MODEL_PATH and then in the project's models/ folder.
/// Throws ModelError naming what was tried.
std::string resolveModelPath(const std::string& argument);

/// Folders searched for a model's meshes: <model folder>/geometry, the model
/// folder, then each folder of SINEW_GEOMETRY_PATH.
std::vector<std::string> geometrySearchPath(const ModelSpec& spec);

/// Mesh file names of the spec that are found in none of geometrySearchPath().
std::vector<std::string> missingMeshes(const ModelSpec& spec);

}  // namespace sinew
