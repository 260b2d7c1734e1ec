// URDF test inputs: temporary files written from text, and the reference
// files of ../shared/reference/urdf (read in place, never copied).
#pragma once

#include <string>

namespace sinew::test {

/// Writes `text` to a new file NAME in a new temporary folder; returns its path.
std::string writeTempFile(const std::string& name, const std::string& text);

/// The PR2 description of urdfdom's tests, repaired so that it can be built:
/// its two camera-mount inertias break the triangle inequality and its gripper
/// tip frames are massless leaves on prismatic joints (urdf/README.md). The
/// repair gives them physical values; everything kinematic is unchanged.
std::string repairedPr2(const std::string& referenceFolder);

}  // namespace sinew::test
