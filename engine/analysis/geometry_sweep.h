// The geometry sweep (the 1990 paper's "plot maker", geometric part):
// musculotendon length and moment arms of chosen muscles over a grid of poses.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/parallel.h"
#include "analysis/pose_grid.h"
#include "table/table.h"

namespace sinew {

class Model;
class GeometryWorkspace;

/// One row per (pose, muscle), poses outermost, with the columns
///   pose, <every independent coordinate> (deg or m), muscle, mt_length (m),
///   moment_arm:<coord> (m) for every independent coordinate, 0 where not spanned.
/// `threads` <= 0 means all hardware threads. Results do not depend on it.
Table sweepGeometry(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles, int threads = 1);

/// The sweep table layout shared by the sweeps: the geometry columns above,
/// then `extraColumns` (numbers), with every row allocated and the muscle
/// names filled in. Number cells of a row are, in order: pose, the
/// coordinates, mt_length, the moment arms, the extra columns.
Table makeSweepTable(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles,
                     const std::vector<std::string>& extraColumns);

/// Writes pose number `p` and its coordinate values (display units) into a row.
void fillPoseCells(const Model& model, size_t p, const std::vector<double>& pose, double* row);

/// The loop every sweep shares: on `threads` threads (parallelFor), each with
/// its own GeometryWorkspace, sets each pose of the grid and calls
/// visit(p, workspace, poseCells), poseCells holding fillPoseCells' 1 + nc cells.
using PoseVisitor = std::function<void(size_t p, GeometryWorkspace& ws, const std::vector<double>& poseCells)>;
void forEachPose(const Model& model, const PoseGrid& grid, int threads, const ProgressCallback& progress,
                 const PoseVisitor& visit);

}  // namespace sinew
