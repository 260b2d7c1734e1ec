// OpenSim's MuscleAnalysis over a motion: at every frame, each muscle's length,
// moment arms and (optionally) isometric equilibrium, force and moments.
#pragma once

#include <string>
#include <vector>

#include "table/table.h"

namespace sinew {

class Model;

struct MotionAnalysisOptions {
    double activation = 1.0;  ///< in [0, 1], every muscle
    bool forces = true;       ///< false: lengths and moment arms only (no muscle models needed)
};

/// One row per (frame, muscle), frames in order: `time` (s), then the columns of
/// sweepGeometry (pose = frame index, coordinates in rad or m, muscle,
/// mt_length, moment_arm:<c>, exactly 0 for coordinates the muscle does not span)
/// and, with options.forces, those of sweepMuscles (fiber_length ... moment:<c>).
/// @param poses every independent coordinate per frame (rad or m), Model::coordinates() order
/// @pre with forces, the model is built with ModelOptions::muscleForces.
/// @throws ModelError for an activation outside [0, 1] (bad input); std::invalid_argument
///         for a frame of the wrong size or not one time per frame (a caller's defect).
Table analyzeMotion(const Model& model, const std::vector<double>& times, const std::vector<std::vector<double>>& poses,
                    const std::vector<int>& muscles, const MotionAnalysisOptions& options);

/// What compareMotionAnalyses puts side by side.
struct MotionComparisonOptions {
    /// Number columns of analyzeMotion's table ("mt_length", "moment_arm:knee_angle_r",
    /// "fiber_length", ...), each compared, in this order.
    std::vector<std::string> quantities;
    /// Optional, one per frame: the frame's place in the gait cycle (percent),
    /// written as a `gait_cycle_percent` column after `time`.
    std::vector<double> cyclePercent;
};

/// A plan's effect over a motion: the pre- and post-operative analyzeMotion
/// tables of the same frames and muscles side by side. One row per (frame,
/// muscle), in their order: `time` (s), [`gait_cycle_percent`], `frame` (from 0),
/// `muscle`, then for each quantity q: `pre_q`, `post_q` and `change_q` = post -
/// pre, in q's unit.
/// @throws std::invalid_argument when the two tables differ in rows, times or
///         muscles, a quantity is not a number column of both, or cyclePercent
///         is neither empty nor one per frame (a caller's defect).
Table compareMotionAnalyses(const Table& before, const Table& after, const MotionComparisonOptions& options);

}  // namespace sinew
