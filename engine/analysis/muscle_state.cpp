#include "analysis/muscle_state.h"

#include <stdexcept>
#include <string>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

void calcMuscleState(const Model& model, GeometryWorkspace& ws, int muscle, const MuscleStateOptions& options,
                     MuscleState& state) {
    if (muscle < 0 || muscle >= model.numMuscles())
        throw std::invalid_argument("calcMuscleState: muscle index " + std::to_string(muscle) + " is not in [0, " +
                                    std::to_string(model.numMuscles()) + ")");
    if (&ws.model() != &model) throw std::invalid_argument("calcMuscleState: the workspace belongs to another model");
    const double a = options.activation;
    // A bad activation is bad input (a user chose it), not a caller's mistake:
    // a ModelError, as in sweepMuscles and analyzeMotion (docs/architecture.md).
    if (!(a >= 0.0 && a <= 1.0))
        throw ModelError(SourceLocation{}, "", "activation must lie in [0, 1], got " + std::to_string(a));
    const size_t nc = model.coordinates().size();

    if (options.momentArms) {
        state.momentArms.resize(nc);
        state.musculotendonLength = ws.lengthAndMomentArms(muscle, state.momentArms.data());
    } else {
        state.momentArms.clear();
        state.musculotendonLength = ws.length(muscle);
    }
    state.equilibrium = MuscleEquilibrium{};
    state.passiveTendonForce = 0.0;
    state.moments.clear();
    state.passiveMoments.clear();
    state.activeMoments.clear();
    if (!options.forces) return;

    const MuscleModel& mm = model.muscleModel(muscle);
    const double lMT = state.musculotendonLength;
    state.equilibrium = mm.equilibrium(lMT, a);
    const double force = state.equilibrium.tendonForce;
    if (options.momentArms) {
        state.moments.resize(nc);
        for (size_t c = 0; c < nc; ++c) state.moments[c] = force * state.momentArms[c];
    }
    if (!options.passiveMoments) return;
    // The moment at activation 0 needs its own equilibrium: with a compliant
    // tendon the fiber length changes with a.
    state.passiveTendonForce = a == 0.0 ? force : mm.equilibrium(lMT, 0.0).tendonForce;
    if (!options.momentArms) return;
    state.passiveMoments.resize(nc);
    state.activeMoments.resize(nc);
    for (size_t c = 0; c < nc; ++c) {
        state.passiveMoments[c] = state.passiveTendonForce * state.momentArms[c];
        state.activeMoments[c] = state.moments[c] - state.passiveMoments[c];
    }
}

MuscleState calcMuscleState(const Model& model, GeometryWorkspace& ws, int muscle,
                            const MuscleStateOptions& options) {
    MuscleState state;
    calcMuscleState(model, ws, muscle, options, state);
    return state;
}

}  // namespace sinew
