// The muscle-model interface: force from musculotendon length and activation.
//
// A muscle model knows curves and equilibrium, not geometry; a path knows
// geometry, not force; the force element (musculotendon_force.h) joins them.
// Implementations live in plugins (plugins/zajac) and are created by name
// through the registry (PluginKind::MuscleModel).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew {

/// The state of a musculotendon actuator in static (isometric) equilibrium.
/// Forces are in N, lengths in m, angles in rad.
struct MuscleEquilibrium {
    double fiberLength = 0.0;            ///< lM
    double normalizedFiberLength = 0.0;  ///< lM / l0
    double pennationAngle = 0.0;         ///< alpha, from l sin(alpha) = l0 sin(alpha0)
    double tendonLength = 0.0;           ///< lT = lMT - lM cos(alpha)
    double activeFiberForce = 0.0;       ///< a * fl(lM/l0) * F0, along the fiber
    double passiveFiberForce = 0.0;      ///< fp(lM/l0) * F0, along the fiber
    double tendonForce = 0.0;            ///< along the tendon (the musculotendon force)
    double residual = 0.0;               ///< tendon force - fiber force * cos(alpha) at the solution (N)
};

/// A musculotendon actuator in motion (forward dynamics). Forces in N, lengths
/// in m, velocities in m/s, angles in rad.
struct MuscleDynamics {
    double fiberLength = 0.0;
    double fiberVelocity = 0.0;          ///< dlM/dt, lengthening > 0
    double pennationAngle = 0.0;
    double tendonLength = 0.0;
    double activeFiberForce = 0.0;       ///< a * fl * fv * F0, along the fiber
    double passiveFiberForce = 0.0;      ///< (fp + damping) * F0, along the fiber
    double tendonForce = 0.0;
    /// Rigid tendon: dT/dvMT, the tendon force's slope in the path's lengthening
    /// speed at fixed length and activation (N s/m, >= 0): the muscle's damping,
    /// for linearly implicit integrators. 0 if unknown.
    double tendonForcePerPathSpeed = 0.0;
    /// Compliant tendon: d(dlM/dt)/dlM at fixed path length and activation (1/s,
    /// <= 0): the fiber state's own rate of decay, for linearly implicit
    /// integrators. 0 if unknown.
    double fiberVelocityPerFiberLength = 0.0;
};

/// One muscle's force model, built once per muscle from its MuscleSpec.
/// Thread-safe: equilibrium() is const and keeps no state. Its parameters
/// change only through setParameters(), between evaluations (the Model that
/// owns it is then not being evaluated: engine/muscle/muscle_parameters.h).
class MuscleModel {
public:
    virtual ~MuscleModel() = default;
    /// Precomputes again from `muscle`'s parameters and curves, in place (the
    /// force elements that refer to this object then use the new values),
    /// keeping this instance's tendon variant (rigidTendon()). The result is
    /// exactly that of the factory's create() with the same variant. Strong
    /// guarantee: throws ModelError naming the muscle, as create() does, and
    /// then changes nothing. The default throws std::logic_error (a model
    /// that cannot change its parameters: its Model must be rebuilt).
    virtual void setParameters(const MuscleSpec& muscle);
    /// A new instance from `muscle` with this instance's tendon variant (for
    /// analyses that compare a changed muscle with a model they may not
    /// change). Throws as setParameters() does.
    virtual std::unique_ptr<MuscleModel> withParameters(const MuscleSpec& muscle) const;
    /// Isometric equilibrium at musculotendon length `lMT` (m) and activation
    /// `a` in [0, 1]. Never throws for a finite lMT > 0: a slack tendon gives
    /// zero force. Throws std::invalid_argument for a non-finite lMT or a outside [0, 1].
    virtual MuscleEquilibrium equilibrium(double lMT, double a) const = 0;
    /// True if this instance treats the tendon as rigid (lT = lTs).
    virtual bool rigidTendon() const = 0;

    // Forward dynamics. A model that cannot move says so: supportsDynamics()
    // false, and the three calls below throw std::logic_error.
    virtual bool supportsDynamics() const { return false; }
    /// da/dt (1/s) at excitation u and activation a, both in [0, 1].
    virtual double activationRate(double excitation, double activation) const;
    /// Compliant tendon: the fiber velocity that balances tendon and fiber force
    /// at path length lMT, fiber length lM (the state) and activation a.
    virtual MuscleDynamics fiberDynamics(double lMT, double lM, double a) const;
    /// Rigid tendon: the forces at path length lMT, lengthening speed vMT (m/s), activation a.
    virtual MuscleDynamics rigidTendonDynamics(double lMT, double vMT, double a) const;
    /// The shortest fiber length the state may take (m): fiberDynamics() does
    /// not let the fiber shorten below it.
    virtual double minimumFiberLength() const { return 0.0; }
};

/// An OpenSim muscle class a muscle model reproduces, and how the .osim
/// importer reads it: so that supporting a new OpenSim class is one new plugin.
/// Every class also has OpenSim's Muscle properties max_isometric_force,
/// optimal_fiber_length, tendon_slack_length, pennation_angle_at_optimal and
/// max_contraction_velocity, which the importer reads itself.
struct OpenSimMuscleClass {
    std::string type;                    ///< the XML element, e.g. "Thelen2003Muscle"
    bool rigidTendon = false;            ///< the class has no tendon compliance
    std::string rigidTendonFlag;         ///< a property that, when true, selects the rigid tendon ("" none)
    struct Property {
        std::string holder;              ///< child element holding it ("" : the muscle itself)
        std::string property;            ///< OpenSim's name
        std::string key;                 ///< MuscleSpec::parameters key
    };
    std::vector<Property> parameters;
    struct Curve {
        std::string element;             ///< a property holding a Function, e.g. "active_force_length_curve"
        std::string key;                 ///< MuscleSpec::curves key
    };
    std::vector<Curve> curves;
};

/// Creates MuscleModels; registered by a plugin under the model name that
/// MuscleSpec::model refers to ("zajac").
class MuscleModelFactory {
public:
    virtual ~MuscleModelFactory() = default;
    virtual std::string description() const = 0;
    /// @param rigidTendon  force the rigid-tendon variant (else the muscle's own choice)
    /// Throws ModelError (naming the muscle) if the muscle's parameters or curves do not suit this model.
    virtual std::unique_ptr<MuscleModel> create(const MuscleSpec& muscle, bool rigidTendon) const = 0;
    /// The OpenSim muscle classes this model reproduces (none by default).
    virtual std::vector<OpenSimMuscleClass> openSimClasses() const { return {}; }
};

}  // namespace sinew
