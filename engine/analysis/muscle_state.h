// One musculotendon actuator at one pose: its path length and moment arms and
// its isometric equilibrium (OpenSim's MuscleAnalysis quantities). The one
// place where the sweeps, the motion analysis and the server's pose answer
// assemble a muscle's state.
#pragma once

#include <vector>

#include "muscle/muscle_model.h"

namespace sinew {

class Model;
class GeometryWorkspace;

/// What calcMuscleState computes.
struct MuscleStateOptions {
    double activation = 1.0;   ///< in [0, 1]
    /// Also the moment arms and moments. Without them the length comes from the
    /// cheaper GeometryWorkspace::length (the server's pose answer needs no arms).
    bool momentArms = true;
    /// The isometric equilibrium at `activation` (needs ModelOptions::muscleForces).
    bool forces = true;
    /// Also the equilibrium at activation 0 and the passive and active moments.
    bool passiveMoments = false;
};

/// A muscle's state, SI: lengths in m, angles in rad, forces in N, moments in
/// N m about rotational coordinates (N along translational ones).
struct MuscleState {
    double musculotendonLength = 0.0;   ///< lMT, the path through the active points
    /// Fiber and tendon in isometric equilibrium at the activation: fiber length,
    /// normalized fiber length, pennation angle, tendon length, active and passive
    /// fiber force, tendon force. All 0 without MuscleStateOptions::forces.
    MuscleEquilibrium equilibrium;
    /// The tendon force at activation 0 (with passiveMoments).
    double passiveTendonForce = 0.0;
    /// r_c = -dL/dq_c for every independent coordinate (m per rad, dimensionless
    /// for translations; exactly 0 where the muscle does not span c). With momentArms.
    std::vector<double> momentArms;
    /// tendon force x r_c (with momentArms and forces).
    std::vector<double> moments;
    /// passiveTendonForce x r_c: the moment of the relaxed muscle, and
    /// moments - passiveMoments, the active moment as experiments measure it
    /// (docs/analyses.md, totals). With passiveMoments.
    std::vector<double> passiveMoments, activeMoments;
};

/// The state of `muscle` at the workspace's current pose (GeometryWorkspace::setPose).
/// Fills `state`, reusing its vectors (a sweep keeps one per worker); vectors
/// the options do not ask for are emptied.
/// @throws std::invalid_argument for a muscle index out of range, a workspace of
/// another model, or an activation outside [0, 1]; std::logic_error for forces
/// on a model built without ModelOptions::muscleForces.
void calcMuscleState(const Model& model, GeometryWorkspace& workspace, int muscle,
                     const MuscleStateOptions& options, MuscleState& state);

/// Where the per-coordinate values go when the caller holds them (a sweep
/// writes straight into its table rows): each points to one cell per
/// independent coordinate. momentArms and moments are needed exactly when
/// calcMuscleState would fill the MuscleState vector of the same name;
/// passiveMoments and activeMoments may both be null (with passiveMoments
/// options the scalar passiveTendonForce is still computed), for a caller that
/// sums passiveTendonForce x r_c itself (a sweep's totals) without storing them.
struct MuscleStateCells {
    double* momentArms = nullptr;
    double* moments = nullptr;
    double* passiveMoments = nullptr;
    double* activeMoments = nullptr;
};

/// The same assembly, the scalars into `state` (its vectors untouched) and the
/// per-coordinate values into `cells`; std::invalid_argument for a cell
/// pointer the options need that is null (or only one of passiveMoments and
/// activeMoments given). The vector form above calls it.
void calcMuscleState(const Model& model, GeometryWorkspace& workspace, int muscle,
                     const MuscleStateOptions& options, MuscleState& state, const MuscleStateCells& cells);

/// The same, returning a new MuscleState.
MuscleState calcMuscleState(const Model& model, GeometryWorkspace& workspace, int muscle,
                            const MuscleStateOptions& options);

}  // namespace sinew
