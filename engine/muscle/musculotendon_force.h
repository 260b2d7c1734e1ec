// A musculotendon actuator as a Simbody force element.
//
// At each evaluation it finds the path's active points from the state, finds
// the tendon force T (the isometric equilibrium at the activation stored in the
// state; with dynamics, the muscle model's fiber dynamics at the activation and
// fiber-length states), and pulls every point along its two path segments with
// T: force -T g_i on point i, plus -T g_i . ds_i/dq on the coordinate that moves a
// moving or patella-driven point. The generalized forces are therefore exactly
// T times the moment arms (tests/engine/musculotendon_force_test.cpp). For
// dynamics, MusculotendonForceSet evaluates every muscle in one pass over the
// state's body poses (the same code per muscle).
#pragma once

#include "model/model_impl.h"
#include "path/path_points.h"

namespace sinew {

class MuscleModel;
class ScalarFunction;
struct MuscleDynamics;

/// What every muscle's path needs from a state: coordinates, body poses and
/// driven-frame poses (and, for path speeds, body velocities).
struct PathPoses {
    std::vector<double> q;
    std::vector<SimTK::Mat33> R;
    std::vector<SimTK::Vec3> p;
    std::vector<DrivenPose> driven;
    std::vector<SimTK::SpatialVec> V;   ///< filled only when path speeds are needed
    void update(const Model::Impl& m, const SimTK::State& s, bool velocities);
};

/// The scratch of the force elements' path evaluations: body poses found for
/// one evaluation and one path's points and directions. Simbody calls the
/// elements const from its realize loop, with nothing but the State; so the
/// scratch is a cache entry of the State (its own arena, one per State and so
/// per thread), not a thread_local global nor a mutable member.
struct MuscleScratch {
    PathPoses poses;
    PathScratch path;
};

class MusculotendonForce final : public SimTK::Force::Custom::Implementation {
public:
    /// Static use: activation is a discrete variable (default 1), the force the
    /// isometric equilibrium's. With `dynamics`, activation and, unless the
    /// tendon is rigid, the fiber length are continuous states (Simbody z)
    /// excited by `excitation` (null: u = 0; the State's default, which
    /// setExcitation() changes per run); the element is then evaluated by a
    /// MusculotendonForceSet rather than added to the system itself.
    MusculotendonForce(const Model::Impl& model, int muscle, const MuscleModel& muscleModel,
                       const SimTK::GeneralForceSubsystem& forces, bool dynamics = false,
                       std::shared_ptr<const ScalarFunction> excitation = nullptr);

    /// Activation in [0, 1], held in the state.
    void setActivation(SimTK::State& state, double a) const;
    double getActivation(const SimTK::State& state) const;
    bool hasFiberState() const { return dynamics_ && !rigidTendon_; }
    /// True if built for forward dynamics.
    bool isDynamic() const { return dynamics_; }
    bool rigidTendon() const { return rigidTendon_; }
    /// Fiber length state (m); only with hasFiberState().
    void setFiberLength(SimTK::State& state, double lM) const;
    double getFiberLength(const SimTK::State& state) const;
    double getExcitation(const SimTK::State& state) const;
    /// With dynamics: the excitation u(t) in the state (null: u = 0), a
    /// per-run input rather than part of the Model. Invalidates Stage::Dynamics.
    void setExcitation(SimTK::State& state, std::shared_ptr<const ScalarFunction> excitation) const;
    const std::shared_ptr<const ScalarFunction>& findExcitation(const SimTK::State& state) const;
    /// Tendon force (N) at the state's pose and activation (state realized to Position;
    /// to Velocity with dynamics and a rigid tendon).
    double calcTendonForce(const SimTK::State& state) const;
    /// Musculotendon length (m) at the state's pose.
    double calcLength(const SimTK::State& state) const;
    /// With dynamics: everything about the muscle at the state (realized to Velocity).
    MuscleDynamics calcDynamics(const SimTK::State& state) const;
    /// The same at poses already found for this state (with velocities for a
    /// rigid tendon), with the path's points left in `path`.
    MuscleDynamics calcDynamics(const SimTK::State& state, const PathPoses& poses, PathScratch& path) const;
    /// With dynamics, at poses already found: applies the tendon force and returns the muscle's state.
    MuscleDynamics applyDynamics(const SimTK::State& state, const PathPoses& poses, PathScratch& path,
                                 SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector& mobilityForces) const;
    /// With dynamics: da/dt (and dlM/dt, given the fiber velocity found with the
    /// force) into zdot, at the excitation u.
    void setStateDerivatives(const SimTK::State& state, double excitation, double fiberVelocity,
                             SimTK::Vector& zdot) const;
    /// With dynamics, the state realized to Dynamics: the muscle's state as the
    /// force evaluation found it, read from the cache (no recomputation; a
    /// `get`, as Simbody's getters of realized quantities).
    const MuscleDynamics& getDynamics(const SimTK::State& state) const;
    /// d(da/dt)/da at the state (1/s): -1/tau of the active time constant.
    double calcActivationRateSlope(const SimTK::State& state) const;
    /// Simbody z indices of the activation and (hasFiberState()) fiber-length states.
    SimTK::ZIndex activationZ() const { return activationZ_; }
    SimTK::ZIndex fiberLengthZ() const { return fiberZ_; }

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
    void realizeTopology(SimTK::State& state) const override;

private:
    // The path's length and (with `speed`) lengthening speed at `poses`; leaves
    // the active points and their directions in `path`.
    double pathAt(const SimTK::State& state, const PathPoses& poses, PathScratch& path, double* speed) const;
    void applyTension(double T, const PathPoses& poses, const PathScratch& path,
                      SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector& mobilityForces) const;
    // The scratch cache entry of the state (static: muscle 0's; dynamics: the set's).
    MuscleScratch& scratch(const SimTK::State& state) const;
    // Static use: the poses of a state, found once per pose for all muscles.
    const PathPoses& cachedPathPoses(const SimTK::State& state) const;

    const Model::Impl& model_;
    int muscle_;
    const MuscleModel& muscleModel_;
    const SimTK::GeneralForceSubsystem& forces_;
    bool dynamics_, rigidTendon_;
    std::shared_ptr<const ScalarFunction> excitation_;  ///< the State's default excitation
    // Indices of this element's state variables and cache entries in every
    // State of the system. Simbody hands them out only in realizeTopology,
    // which it declares const (Force::Custom::Implementation); they are set
    // once, when the Model realizes its topology, and are the same for every
    // State, so they are the element's topology, not per-evaluation caches
    // (Simbody's own force elements keep their indices the same way).
    mutable SimTK::DiscreteVariableIndex activation_;
    mutable SimTK::ZIndex activationZ_, fiberZ_;
    // Static use, muscle 0 only: the shared Position-stage poses and the scratch.
    mutable SimTK::CacheEntryIndex posesCache_, scratchCache_;
    // Set by the MusculotendonForceSet: where it keeps every muscle's
    // MuscleDynamics of an evaluation, the scratch, and the excitations.
    friend class MusculotendonForceSet;
    mutable SimTK::CacheEntryIndex dynamicsCache_;
    mutable SimTK::DiscreteVariableIndex excitations_;
};

/// Every muscle of a model built for dynamics, as one force element: the body
/// poses are found once per evaluation, not once per muscle.
class MusculotendonForceSet final : public SimTK::Force::Custom::Implementation {
public:
    MusculotendonForceSet(const Model::Impl& model, const SimTK::GeneralForceSubsystem& forces,
                          std::vector<std::unique_ptr<MusculotendonForce>> muscles);
    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
    void realizeTopology(SimTK::State& state) const override;
    /// Sets every muscle's da/dt and dlM/dt.
    void realizeAcceleration(const SimTK::State& state) const override;

private:
    const Model::Impl& model_;
    const SimTK::GeneralForceSubsystem& forces_;
    std::vector<std::unique_ptr<MusculotendonForce>> muscles_;
    bool needVelocities_ = false;
    // Topology indices (allocated in realizeTopology, see MusculotendonForce):
    // every muscle's MuscleDynamics, found with the forces; the evaluation's
    // MuscleScratch; and the excitations, one u(t) per muscle, a discrete
    // variable so that each run sets its own on the State.
    mutable SimTK::CacheEntryIndex dynamics_, scratch_;
    mutable SimTK::DiscreteVariableIndex excitations_;
};

}  // namespace sinew
