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

class MusculotendonForce final : public SimTK::Force::Custom::Implementation {
public:
    MusculotendonForce(const Model::Impl& model, int muscle, const MuscleModel& muscleModel,
                       const SimTK::GeneralForceSubsystem& forces);

    /// Activation in [0, 1], held in the state (a discrete variable, default 1).
    void setActivation(SimTK::State& state, double a) const;
    double getActivation(const SimTK::State& state) const;
    /// Tendon force (N) at the state's pose and activation (state realized to Position).
    double calcTendonForce(const SimTK::State& state) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
    void realizeTopology(SimTK::State& state) const override;

private:
    const Model::Impl& model_;
    int muscle_;
    const MuscleModel& muscleModel_;
    const SimTK::GeneralForceSubsystem& forces_;
    mutable SimTK::DiscreteVariableIndex activation_;
};

}  // namespace sinew
