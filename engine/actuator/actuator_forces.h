// The non-muscle actuators of a model built for dynamics (spec/actuator_spec.h)
// as one Simbody force element: OpenSim's CoordinateActuator, PointActuator and
// TorqueActuator (OpenSim/Actuators/*.cpp), each applying optimal_force x
// control. The controls are u(t) held in a discrete variable of the State, as
// the muscles' excitations are (engine/muscle/musculotendon_force.h), so that one
// Model runs any number of simulations with different controls.
#pragma once

#include <memory>
#include <vector>

#include "math/scalar_function.h"
#include "model/skeleton.h"

namespace sinew {

class ActuatorForceSet final : public SimTK::Force::Custom::Implementation {
public:
    /// Binds every actuator of `m.spec` to its coordinate or bodies. Throws
    /// ModelError (naming file, line and actuator) for a coordinate that is not
    /// independent (coupled) and a body that is a driven frame (the patella).
    ActuatorForceSet(const Skeleton& m, const SimTK::GeneralForceSubsystem& forces);

    int size() const { return static_cast<int>(actuators_.size()); }
    const ActuatorSpec& spec(int i) const { return m_.spec.actuators[actuators_.at(i).spec]; }

    /// The per-run controls u(t), one per actuator (null: 0), before clamping.
    /// Invalidates Stage::Dynamics.
    void setControls(SimTK::State& state, std::vector<std::shared_ptr<const ScalarFunction>> controls) const;
    /// The control at the state's time, clamped to [min_control, max_control].
    double getControl(const SimTK::State& state, int i) const;
    /// optimal_force x control (N m or N).
    double getActuation(const SimTK::State& state, int i) const { return spec(i).optimalForce * getControl(state, i); }
    /// The control function of actuator i in the state (null: u = 0).
    const std::shared_ptr<const ScalarFunction>& findControl(const SimTK::State& state, int i) const;

    void calcForce(const SimTK::State& state, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                   SimTK::Vector_<SimTK::Vec3>& particleForces, SimTK::Vector& mobilityForces) const override;
    SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0.0; }
    void realizeTopology(SimTK::State& state) const override;

private:
    struct Bound {
        size_t spec;
        int coordinate = -1;                       // Coordinate: the independent coordinate
        SimTK::MobilizedBodyIndex bodyA, bodyB;    // Point: bodyA; Torque: bodyA, bodyB (invalid: none)
        SimTK::Vec3 unit{0};                       // Point: direction; Torque: axis (unit)
    };
    using Controls = std::vector<std::shared_ptr<const ScalarFunction>>;

    const Skeleton& m_;
    const SimTK::GeneralForceSubsystem& forces_;
    std::vector<Bound> actuators_;
    // The index of the controls' discrete variable, the same in every State:
    // topology, handed out by Simbody in the (const) realizeTopology.
    mutable SimTK::DiscreteVariableIndex controls_;
};

/// Adds the model's actuators to its system as one ActuatorForceSet (none
/// when the spec has no actuators); call before closeTopology. Returns it, or null.
const ActuatorForceSet* addActuatorForces(Skeleton& m);

}  // namespace sinew
