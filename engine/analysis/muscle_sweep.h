// The muscle sweep (the 1990 paper's "plot maker"): at every pose of a grid,
// each muscle's isometric equilibrium at activation a, its force, and its
// moment about every coordinate; and the totals over the selected muscles.
#pragma once

#include <vector>

#include "analysis/geometry_sweep.h"
#include "analysis/parallel.h"
#include "analysis/pose_grid.h"
#include "table/table.h"

namespace sinew {

class Model;
struct MuscleState;
struct MuscleEquilibrium;

struct MuscleSweepOptions {
    double activation = 1.0;      ///< in [0, 1], the same for every muscle
    bool totals = false;          ///< also compute the totals table
    int threads = 0;              ///< <= 0: all hardware threads
    ProgressCallback progress;    ///< optional
};

struct MuscleSweep {
    /// One row per (pose, muscle): the geometry columns of sweepGeometry, then
    /// fiber_length (m), normalized_fiber_length, pennation_angle (deg),
    /// tendon_length (m), active_fiber_force, passive_fiber_force,
    /// tendon_force (N), and moment:<coord> (N m) = tendon_force x moment arm
    /// for every independent coordinate (calcMuscleState). Units per column
    /// as Table::Column::unit says: coordinates in rad or m.
    Table muscles;
    /// With options.totals, one row per pose: pose, the coordinates, then for
    /// each coordinate moment:<c>, active_moment:<c>, passive_moment:<c>, summed
    /// over the selected muscles. The passive moment is the moment at
    /// activation 0; the active moment is the moment at activation a minus the
    /// passive moment, as experiments measure it (docs/analyses.md).
    Table totals;
};

/// @pre model built with ModelOptions::muscleForces. Throws ModelError for an
/// activation outside [0, 1] (bad input).
MuscleSweep sweepMuscles(const Model& model, const PoseGrid& grid, const std::vector<int>& muscles,
                         const MuscleSweepOptions& options);

/// The force columns sweepMuscles adds after the geometry columns, with their units.
std::vector<SweepColumn> muscleSweepColumns(const Model& model);

/// Writes a state's muscleSweepColumns cells, in their order and units (needs
/// a state computed with moment arms and forces).
void fillMuscleStateCells(const MuscleState& state, double* cells);
/// The first seven of those cells alone: the equilibrium (pennation in degrees).
void fillEquilibriumCells(const MuscleEquilibrium& equilibrium, double* cells);

}  // namespace sinew
