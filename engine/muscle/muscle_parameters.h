// Muscle parameters changed in place on a built Model, without rebuilding its
// Simbody system: each muscle model precomputes again from its changed
// MuscleSpec (MuscleModel::setParameters), and the force elements, which refer
// to that object, evaluate the new values. The contract is that of every
// in-place parameter change (engine/model/joint_function_parameters.h):
// between evaluations only, checked as the readers check (ModelError naming
// file, line and muscle), Model::spec() kept in step, results exactly those of
// a Model built from the changed spec.
//
// Activation is not a parameter of the Model: it lives in each State
// (MusculotendonForce::setActivation) and changes without any of this.
#pragma once

#include <string>

#include "spec/model_spec.h"

namespace sinew {

class Model;

/// The parameters every muscle model reads, by MuscleSpec::parameters key.
enum class MuscleParameter {
    MaxIsometricForce,         ///< max_isometric_force: F0 (N)
    OptimalFiberLength,        ///< optimal_fiber_length: l0 (m)
    TendonSlackLength,         ///< tendon_slack_length: lTs (m)
    PennationAngle,            ///< pennation_angle: alpha0 at l0 (rad)
    MaxContractionVelocity,    ///< max_contraction_velocity (l0 per s)
    ActivationTimeConstant,    ///< activation_time_constant (s)
    DeactivationTimeConstant,  ///< deactivation_time_constant (s)
};

/// The MuscleSpec::parameters key of `parameter` ("tendon_slack_length").
const char* muscleParameterKey(MuscleParameter parameter);

/// Sets `parameter` of muscle `muscle` (index into the model's muscles) to
/// `value` (SI). Throws ModelError for an index out of range, a value the
/// readers refuse (not finite, <= 0, a pennation outside [0, 90) degrees), a
/// value the muscle model refuses, or, in a Model built for dynamics with
/// ModelOptions::rigidTendonBelowRatio, a change that would switch the
/// muscle's tendon variant (its states differ: build a new Model).
void setMuscleParameter(Model& model, int muscle, MuscleParameter parameter, double value);
/// The same for any known parameter key (knownMuscleParameters(): the curve
/// shapes of thelen2003 and millard2012, fiber_damping, ...); an unknown key
/// is refused listing the known ones.
void setMuscleParameter(Model& model, int muscle, const std::string& key, double value);

/// Makes muscle `muscle` of `model` equal to `edited` in place, if `edited`
/// differs from it only in parameter values (the same keys), path-point
/// locations and moving-point knots (the same counts). Returns false, changing
/// nothing, if it differs in anything else (name, model, tendon variant,
/// curves, point names, kinds, segments or coordinates, wraps): then build a
/// new Model. Throws ModelError, changing nothing, for values that are refused.
bool setMuscleInPlace(Model& model, int muscle, const MuscleSpec& edited);

}  // namespace sinew
