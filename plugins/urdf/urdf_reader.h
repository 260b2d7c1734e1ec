// A URDF file as a ModelSpec (docs/urdf.md).
#pragma once

#include <string>

#include "plugin/registry.h"
#include "spec/model_spec.h"

namespace sinew::urdf {

/// Reads and validates a URDF skeleton: links become segments, joints become
/// joints with one coordinate per degree of freedom (named after the joint),
/// mimic joints become couplings; the root is welded to ground, or free with
/// ImportOptions::floatingBase. Warnings (its own and urdfdom's) go to
/// options.policy(), each with file, line and element.
/// @throws ModelError naming file, line and link or joint, with every problem
///         found, including urdfdom's own messages.
ModelSpec readUrdf(const std::string& path, const ImportOptions& options);

}  // namespace sinew::urdf
