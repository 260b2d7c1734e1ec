#include "analysis/muscle_state.h"

#include <stdexcept>
#include <string>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

void calcMuscleState(const Model& model, GeometryWorkspace& ws, int muscle, const MuscleStateOptions& options,
                     MuscleState& state, const MuscleStateCells& cells) {
    if (muscle < 0 || muscle >= model.numMuscles())
        throw std::invalid_argument("calcMuscleState: muscle index " + std::to_string(muscle) + " is not in [0, " +
                                    std::to_string(model.numMuscles()) + ")");
    if (&ws.model() != &model) throw std::invalid_argument("calcMuscleState: the workspace belongs to another model");
    const double a = options.activation;
    // A bad activation is bad input (a user chose it), not a caller's mistake:
    // a ModelError, as in sweepMuscles and analyzeMotion (docs/architecture.md).
    if (!(a >= 0.0 && a <= 1.0))
        throw ModelError(SourceLocation{}, "", "activation must lie in [0, 1], got " + std::to_string(a));
    const bool moments = options.forces && options.momentArms;
    const bool passive = moments && options.passiveMoments;
    if ((options.momentArms && !cells.momentArms) || (moments && !cells.moments) ||
        (!cells.passiveMoments != !cells.activeMoments))
        throw std::invalid_argument("calcMuscleState: a cell pointer these options fill is null");

    state.musculotendonLength =
        options.momentArms ? ws.lengthAndMomentArms(muscle, cells.momentArms) : ws.length(muscle);
    state.equilibrium = MuscleEquilibrium{};
    state.passiveTendonForce = 0.0;
    if (!options.forces) return;

    const MuscleModel& mm = model.muscleModel(muscle);
    const double lMT = state.musculotendonLength;
    state.equilibrium = mm.equilibrium(lMT, a);
    const double force = state.equilibrium.tendonForce;
    if (options.passiveMoments)
        // The moment at activation 0 needs its own equilibrium: with a compliant
        // tendon the fiber length changes with a.
        state.passiveTendonForce = a == 0.0 ? force : mm.equilibrium(lMT, 0.0).tendonForce;
    if (!moments) return;
    const size_t nc = model.coordinates().size();
    const double* arms = cells.momentArms;
    double* moment = cells.moments;
    if (!passive || !cells.passiveMoments) {
        for (size_t c = 0; c < nc; ++c) moment[c] = force * arms[c];
        return;
    }
    const double passiveForce = state.passiveTendonForce;
    for (size_t c = 0; c < nc; ++c) {
        moment[c] = force * arms[c];
        cells.passiveMoments[c] = passiveForce * arms[c];
        cells.activeMoments[c] = moment[c] - cells.passiveMoments[c];
    }
}

void calcMuscleState(const Model& model, GeometryWorkspace& ws, int muscle, const MuscleStateOptions& options,
                     MuscleState& state) {
    // Each vector is sized to what these options fill (nc or 0): a caller that
    // reuses one MuscleState pays nothing for it after the first muscle.
    const size_t nc = model.coordinates().size();
    const bool moments = options.forces && options.momentArms;
    const bool passive = moments && options.passiveMoments;
    state.momentArms.resize(options.momentArms ? nc : 0);
    state.moments.resize(moments ? nc : 0);
    state.passiveMoments.resize(passive ? nc : 0);
    state.activeMoments.resize(passive ? nc : 0);
    calcMuscleState(model, ws, muscle, options, state,
                    {state.momentArms.data(), state.moments.data(), state.passiveMoments.data(),
                     state.activeMoments.data()});
}

MuscleState calcMuscleState(const Model& model, GeometryWorkspace& ws, int muscle,
                            const MuscleStateOptions& options) {
    MuscleState state;
    calcMuscleState(model, ws, muscle, options, state);
    return state;
}

}  // namespace sinew
