// Path-point locations changed in place on a built Model, without rebuilding
// its Simbody system: fixed and conditional points (also on a driven segment
// such as the patella), and the functions of moving points. The contract is
// that of every in-place parameter change (engine/model/joint_function_parameters.h):
// between evaluations only, checked as the readers check, Model::spec() kept
// in step, results exactly those of a Model built from the changed spec.
#pragma once

#include "model/joint_function_parameters.h"

namespace sinew {

class Model;

/// Moves path point `point` (index into the muscle's MuscleSpec::path) of
/// muscle `muscle` to `location` (m, in its segment's frame). Throws ModelError
/// naming muscle and point for an index out of range, a non-finite location,
/// or a moving point (its location is a function of its coordinate:
/// setMovingPathPointKnots).
void setPathPointLocation(Model& model, int muscle, int point, const Vec3d& location);

/// Changes the knots of coordinate `axis` (0 x, 1 y, 2 z) of a moving path
/// point's location function. Throws ModelError for a point that is not
/// moving, an axis outside 0..2, or bad knots (withKnots).
void setMovingPathPointKnots(Model& model, int muscle, int point, int axis, const FunctionKnots& knots);

/// Compiles path point `point` of `muscle` again from Model::spec() (its
/// location, or its moving functions), for the setters of this floor and above.
void recompilePathPoint(Model& model, int muscle, int point);

}  // namespace sinew
