// A musculotendon actuator as a Simbody force element.
//
// At each evaluation it finds the path's active points from the state, solves
// the muscle model's isometric equilibrium at the path length and the
// activation stored in the state, and pulls every point along its two path
// segments with the tendon force T: force -T g_i on point i, plus -T g_i . ds_i/dq
// on the coordinate that moves a moving or patella-driven point. The
// generalized forces are therefore exactly T times the moment arms
// (tests/engine/musculotendon_force_test.cpp), and dynamics uses this same code.
#pragma once

#include "model/model_impl.h"

namespace sinew {

class MuscleModel;
class ScalarFunction;
struct MuscleDynamics;

class MusculotendonForce final : public SimTK::Force::Custom::Implementation {
public:
    /// Static use: activation is a discrete variable (default 1), the force the
    /// isometric equilibrium's. With `excitation` (dynamics; may be null for
    /// u = 0) activation, and the fiber length unless the tendon is rigid, are
    /// continuous states (Simbody z) whose derivatives this element sets.
    MusculotendonForce(const Model::Impl& model, int muscle, const MuscleModel& muscleModel,
                       const SimTK::GeneralForceSubsystem& forces, bool dynamics = false,
                       std::shared_ptr<const ScalarFunction> excitation = nullptr);

    /// Activation in [0, 1], held in the state.
    void setActivation(SimTK::State& state, double a) const;
    double getActivation(const SimTK::State& state) const;
    bool hasFiberState() const { return dynamics_ && !rigidTendon_; }
    /// Fiber length state (m); only with hasFiberState().
    void setFiberLength(SimTK::State& state, double lM) const;
    double getFiberLength(const SimTK::State& state) const;
    double getExcitation(const SimTK::State& state) const;
    /// Tendon force (N) at the state's pose and activation (state realized to Position;
    /// to Velocity with dynamics and a rigid tendon).
    double calcTendonForce(const SimTK::State& state) const;
    /// Musculotendon length (m) at the state's pose.
    double calcLength(const SimTK::State& state) const;
    /// With dynamics: everything about the muscle at the state (realized to Velocity).
    MuscleDynamics calcDynamics(const SimTK::State& state) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
    void realizeTopology(SimTK::State& state) const override;
    /// With dynamics: sets da/dt and dlM/dt.
    void realizeAcceleration(const SimTK::State& state) const override;

private:
    // The path's length, lengthening speed (with `speed`), active points and their directions.
    double pathAt(const SimTK::State& state, double* speed) const;

    const Model::Impl& model_;
    int muscle_;
    const MuscleModel& muscleModel_;
    const SimTK::GeneralForceSubsystem& forces_;
    bool dynamics_, rigidTendon_;
    std::shared_ptr<const ScalarFunction> excitation_;
    mutable SimTK::DiscreteVariableIndex activation_;
    mutable SimTK::ZIndex activationZ_, fiberZ_;
    mutable SimTK::CacheEntryIndex fiberVelocity_;  // dlM/dt found with the force, for realizeAcceleration
};

}  // namespace sinew
