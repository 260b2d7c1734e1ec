// The command line's pose grammar (sinew sweep, surgery, sensitivity --set):
// `--vary COORD=FROM:TO:STEP` or `COORD=V1,V2,...`, `--set COORD=VALUE`, in
// display units (degrees for rotational coordinates, metres otherwise). The
// grid itself is built and checked by the engine's PoseGridBuilder (SI).
#pragma once

#include <string>
#include <vector>

#include "analysis/pose_grid.h"

namespace sinew {

/// Builds a grid from command-line style specs, in display units: `vary` items
/// "COORD=FROM:TO:STEP" (or "COORD=V1,V2,..."), `set` items "COORD=VALUE".
/// Throws ModelError for unknown or locked coordinates, malformed values, too
/// many poses and unreachable poses.
PoseGrid makePoseGrid(const Model& model, const std::vector<std::string>& vary, const std::vector<std::string>& set);

}  // namespace sinew
