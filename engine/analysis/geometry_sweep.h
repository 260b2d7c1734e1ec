// The geometry sweep (the 1990 paper's "plot maker", geometric part):
// musculotendon length and moment arms of chosen muscles over a grid of poses.
#pragma once

#include <vector>

#include "analysis/pose_grid.h"
#include "table/table.h"

namespace sinew {

class Model;

/// One row per (pose, muscle), poses outermost, with the columns
///   pose, <every independent coordinate> (deg or m), muscle, mt_length (m),
///   moment_arm:<coord> (m) for every independent coordinate, 0 where not spanned.
/// `threads` <= 0 means all hardware threads. Results do not depend on it.
Table sweepGeometry(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles, int threads = 1);

/// The number of hardware threads (at least 1).
int hardwareThreads();

}  // namespace sinew
