// The geometry sweep (the 1990 paper's "plot maker", geometric part):
// musculotendon length and moment arms of chosen muscles over a grid of poses.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "analysis/parallel.h"
#include "analysis/pose_grid.h"
#include "spec/model_spec.h"
#include "table/table.h"

namespace sinew {

class Model;
class GeometryWorkspace;

/// The SI unit of a coordinate's values ("rad" or "m"), of a moment arm about
/// it ("m", i.e. m per rad, or "" for a translation: m per m), and of a moment
/// about it ("N m", or "N" along a translation): the units of the sweep columns.
const char* coordinateUnit(MotionType motion);
const char* momentArmUnit(MotionType motion);
const char* momentUnit(MotionType motion);

/// A number column to add to a table: its name and the SI unit of its numbers.
struct SweepColumn {
    std::string name;
    std::string unit;
};

/// One row per (pose, muscle), poses outermost, with the columns
///   pose, <every independent coordinate> (rad or m), muscle, mt_length (m),
///   moment_arm:<coord> (m) for every independent coordinate, 0 where not spanned.
/// Each number column carries its unit (Table::Column::unit); writers show
/// radians as degrees. `threads` <= 0 means all hardware threads. Results do not depend on it.
Table sweepGeometry(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles, int threads = 1);

/// The sweep table layout shared by the sweeps: the geometry columns above,
/// then `extraColumns` (numbers), with every row allocated and the muscle
/// names filled in. Number cells of a row are, in order: pose, the
/// coordinates, mt_length, the moment arms, the extra columns.
Table makeSweepTable(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles,
                     const std::vector<SweepColumn>& extraColumns);

/// Writes pose number `p` and its coordinate values (SI: rad or m) into a row.
void fillPoseCells(const Model& model, size_t p, const std::vector<double>& pose, double* row);

/// The loop every sweep shares: on `threads` threads (parallelFor), each with
/// its own GeometryWorkspace, sets each pose of the grid and calls
/// visit(p, workspace, poseCells), poseCells holding fillPoseCells' 1 + nc cells.
using PoseVisitor = std::function<void(size_t p, GeometryWorkspace& ws, const std::vector<double>& poseCells)>;
void forEachPose(const Model& model, const PoseGrid& grid, int threads, const ProgressCallback& progress,
                 const PoseVisitor& visit);

}  // namespace sinew
