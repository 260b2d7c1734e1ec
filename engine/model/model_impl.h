// Model internals: the skeleton (model/skeleton.h) and what the floors above
// attach to it. It pulls in Simbody; include it from engine code at or above
// the floor `model` (docs/architecture.md), and from tests.
//
// The members after the skeleton belong to the floors above (paths: engine/path,
// muscles: engine/muscle) and are filled by the assembly (engine/assembly/model.cpp),
// which also owns Model's construction and destruction. Here their types are only
// declared, so that this floor neither includes nor builds them.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "model/skeleton.h"

namespace sinew {

class ActuatorForceSet;
class MuscleModel;
class MusculotendonForce;
struct MusculotendonPath;

struct Model::Impl : Skeleton {
    // Paths (engine/path/musculotendon_path.h), compiled by compileMusculotendonPaths.
    std::vector<MusculotendonPath> paths;     ///< one per muscle, in spec order
    std::vector<std::vector<int>> spanned;    ///< per muscle
    std::map<std::string, int> muscleByName;

    // Muscles (engine/muscle), created with ModelOptions::muscleForces.
    std::vector<std::unique_ptr<MuscleModel>> muscleModels;  ///< per muscle
    std::vector<const MusculotendonForce*> muscleForces;     ///< owned by the force subsystem (or its MusculotendonForceSet)
    std::vector<SimTK::ForceIndex> muscleForceIndex;

    // Non-muscle actuators (engine/actuator), with ModelOptions::dynamics; null without any.
    const ActuatorForceSet* actuatorForces = nullptr;  ///< owned by the force subsystem

    /// What the model was built with (an in-place parameter change keeps each
    /// muscle's tendon variant and refuses one that would change it).
    ModelOptions options;
};

}  // namespace sinew
