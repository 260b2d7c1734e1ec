// Millard et al. (2012/2013) equilibrium musculotendon, as OpenSim's
// Millard2012EquilibriumMuscle, in static equilibrium: the "millard2012" muscle model (README.md).
#pragma once

#include <memory>

#include "fixed_width_equilibrium.h"
#include "quintic_bezier_curve.h"

namespace sinew::millard2012 {

/// OpenSim's curve properties and their defaults (ActiveForceLengthCurve,
/// FiberForceLengthCurve, TendonForceLengthCurve); MuscleSpec parameter names in comments.
struct CurveParameters {
    double activeMinNormFiberLength = 0.47 - 0.0259;   ///< active_min_norm_fiber_length
    double activeTransitionNormFiberLength = 0.73;     ///< active_transition_norm_fiber_length
    double activeMaxNormFiberLength = 1.8123;          ///< active_max_norm_fiber_length
    double activeShallowAscendingSlope = 0.8616;       ///< active_shallow_ascending_slope
    double activeMinimumValue = 0.1;                   ///< active_minimum_value
    double passiveStrainAtZeroForce = 0.0;             ///< passive_strain_at_zero_force
    double passiveStrainAtOneNormForce = 0.7;          ///< passive_strain_at_one_norm_force
    /// passive_stiffness_at_low_force, passive_stiffness_at_one_norm_force, passive_curviness:
    /// all given or none (then 0.2, 2 / (e1 - e0), 0.75, OpenSim's rule).
    double passiveStiffnessAtLowForce = 0, passiveStiffnessAtOneNormForce = 0, passiveCurviness = 0;
    bool passiveFitted = true;
    double tendonStrainAtOneNormForce = 0.049;         ///< tendon_strain_at_one_norm_force
    /// tendon_stiffness_at_one_norm_force, tendon_norm_force_at_toe_end, tendon_curviness:
    /// all given or none (then 1.375 / e0, 2/3, 0.5).
    double tendonStiffnessAtOneNormForce = 0, tendonNormForceAtToeEnd = 0, tendonCurviness = 0;
    bool tendonFitted = true;
    /// force_velocity_* (ForceVelocityCurve): the fv curve as the muscle uses it.
    ForceVelocityShape forceVelocity;
};

/// What Millard2012EquilibriumMuscle::extendFinalizeFromProperties makes of the
/// file's curve properties before it builds the curves: with fiber damping or
/// a rigid tendon (`singularityFree`) the active curve's floor is 0 and the fv
/// curve's slopes at +-vmax are 0; otherwise (the classic Hill model, an
/// elastic tendon without damping) the floor is at least 0.1 and the slopes at
/// +-vmax at least half those near vmax, so that fv can be inverted.
CurveParameters asOpenSimFinalizes(CurveParameters p, bool singularityFree);

/// The five curves from the parameters: fl(lM/l0), fp(lM/l0), ft(lT/lTs),
/// fv(v) and the inverse v(fv) (ForceVelocityInverseCurve: its end slopes are
/// 1 / (half the near-vmax slopes), whatever fv's are).
struct Curves {
    std::shared_ptr<const QuinticBezierCurve> active, passive, tendon, forceVelocity, forceVelocityInverse;
};
Curves makeCurves(const CurveParameters& p);

class Millard2012Muscle final : public MuscleModel {
public:
    /// Throws ModelError naming the muscle for missing or inconsistent parameters.
    Millard2012Muscle(const MuscleSpec& muscle, bool rigidTendon);
    MuscleEquilibrium equilibrium(double lMT, double a) const override;
    // A new object from the changed spec, then assigned: as create() would
    // build it, and nothing changes if the constructor throws.
    void setParameters(const MuscleSpec& muscle) override { *this = Millard2012Muscle(muscle, muscle_.rigidTendon); }
    std::unique_ptr<MuscleModel> withParameters(const MuscleSpec& muscle) const override {
        return std::make_unique<Millard2012Muscle>(muscle, muscle_.rigidTendon);
    }
    bool rigidTendon() const override { return muscle_.rigidTendon; }

    // Forward dynamics (millard2012_dynamics.cpp).
    bool supportsDynamics() const override { return true; }
    double activationRate(double excitation, double activation) const override;
    MuscleDynamics fiberDynamics(double lMT, double lM, double a) const override;
    MuscleDynamics rigidTendonDynamics(double lMT, double vMT, double a) const override;
    double minimumFiberLength() const override { return minimumFiberLength_; }

    /// The curves as this muscle uses them (after asOpenSimFinalizes).
    const Curves& curves() const { return curves_; }
    /// The damped model (fiber_damping >= 0.001, OpenSim's switch), else the classic one.
    bool damped() const { return damping_ > 0; }
    double fiberDamping() const { return damping_; }
    double minimumActivation() const { return minimumActivation_; }
    /// OpenSim's MuscleFixedWidthPennationModel::calcPennationAngle.
    double pennationAngle(double fiberLength) const;

private:
    // Activation within [minimum_activation, 1], as OpenSim's clampActivation.
    double clampActivation(double a) const;
    // Everything but the fiber velocity at fiber length lM (>= the minimum).
    struct Geometry {
        double fiberLength, cosPennation, pennation, tendonLength;
    };
    Geometry geometryAt(double lMT, double lM) const;

    hill::HillMuscle muscle_;  // scaling and curves for the static equilibrium
    Curves curves_;
    double maxIsometricForce_ = 0, optimalFiberLength_ = 0, tendonSlackLength_ = 0;
    double inverseOptimalFiberLength_ = 0, inverseTendonSlackLength_ = 0;
    double width_ = 0;                 // l0 sin(alpha0), the parallelogram height (m)
    bool pennated_ = false;            // alpha0 > eps (OpenSim: else the angle is 0 at any length)
    double maximumPennation_ = 0, sinMaximumPennation_ = 0;
    double minimumFiberLength_ = 0, minimumFiberLengthAlongTendon_ = 0;
    double maxVelocity_ = 0;           // vmax l0 (m/s)
    double damping_ = 0.1;             // beta (0: the classic model)
    double minimumActivation_ = 0.01;
    double activationTime_ = 0.01, deactivationTime_ = 0.04;
};

class Millard2012Factory final : public MuscleModelFactory {
public:
    std::string description() const override;
    std::unique_ptr<MuscleModel> create(const MuscleSpec& muscle, bool rigidTendon) const override;
    std::vector<OpenSimMuscleClass> openSimClasses() const override;
};

}  // namespace sinew::millard2012
