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
};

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

private:
    hill::HillMuscle muscle_;
};

class Millard2012Factory final : public MuscleModelFactory {
public:
    std::string description() const override;
    std::unique_ptr<MuscleModel> create(const MuscleSpec& muscle, bool rigidTendon) const override;
    std::vector<OpenSimMuscleClass> openSimClasses() const override;
};

/// The three curves from the parameters: fl(lM/l0), fp(lM/l0), ft(lT/lTs).
struct Curves {
    std::shared_ptr<QuinticBezierCurve> active, passive, tendon;
};
Curves makeCurves(const CurveParameters& p);

}  // namespace sinew::millard2012
