// What `sinew analyze` and `sinew surgery --motion` share: a motion file's
// frames as poses of a model, by the rules of docs/analyses.md ("Motions").
#pragma once

#include <set>
#include <vector>

#include "model/model.h"
#include "motion/motion_file.h"

namespace sinew {

/// The motion's frames as poses of the model (rad or m, Model::coordinates()
/// order). Columns that name no independent coordinate (speeds, coupled
/// coordinates, other models') are listed once in a warning; coordinates the
/// motion lacks keep their defaults (also a warning). Throws ModelError when no
/// column names a coordinate, or for a frame outside a clamped range (naming the
/// file, the frame's line, the column and the frame's time).
std::vector<std::vector<double>> motionPoses(const Model& model, const MotionTable& motion);

/// The coordinates some of `muscles` span (from the path topology), in model
/// order: those OpenSim's MuscleAnalysis is told to report moment arms about.
std::set<int> spannedByAny(const Model& model, const std::vector<int>& muscles);

}  // namespace sinew
