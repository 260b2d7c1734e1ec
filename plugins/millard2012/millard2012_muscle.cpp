#include "millard2012_muscle.h"

#include <cmath>

#include "spec/model_error.h"

namespace sinew::millard2012 {

Curves makeCurves(const CurveParameters& p) {
    Curves c;
    // ActiveForceLengthCurve::createSimTKFunction: x2 = 1, curviness 1.
    c.active = std::make_shared<QuinticBezierCurve>(activeForceLengthCurve(
        p.activeMinNormFiberLength, p.activeTransitionNormFiberLength, 1.0, p.activeMaxNormFiberLength,
        p.activeMinimumValue, p.activeShallowAscendingSlope, 1.0));
    // FiberForceLengthCurve::ensureCurveUpToDate: the fitted defaults.
    const double e0 = p.passiveStrainAtZeroForce, e1 = p.passiveStrainAtOneNormForce;
    c.passive = std::make_shared<QuinticBezierCurve>(
        p.passiveFitted ? fiberForceLengthCurve(e0, e1, 0.2, 2.0 / (e1 - e0), 0.75)
                        : fiberForceLengthCurve(e0, e1, p.passiveStiffnessAtLowForce, p.passiveStiffnessAtOneNormForce,
                                                p.passiveCurviness));
    // TendonForceLengthCurve::ensureCurveUpToDate: the fitted defaults.
    const double eT = p.tendonStrainAtOneNormForce;
    c.tendon = std::make_shared<QuinticBezierCurve>(
        p.tendonFitted ? tendonForceLengthCurve(eT, 1.375 / eT, 2.0 / 3.0, 0.5)
                       : tendonForceLengthCurve(eT, p.tendonStiffnessAtOneNormForce, p.tendonNormForceAtToeEnd,
                                                p.tendonCurviness));
    return c;
}

Millard2012Muscle::Millard2012Muscle(const MuscleSpec& m, bool rigidTendon) {
    const std::string element = "muscle '" + m.name + "'";
    DiagnosticList problems;
    auto value = [&](const char* key, double& out) {
        const auto it = m.parameters.find(key);
        if (it == m.parameters.end()) return false;
        out = it->second;
        return true;
    };
    auto required = [&](const char* key, double& out) {
        if (!value(key, out)) problems.add(m.where, element, std::string("missing parameter ") + key + " (the millard2012 model needs it)");
        else if (!(out > 0)) problems.add(m.where, element, std::string(key) + " must be > 0");
    };
    muscle_.name = m.name;
    required("max_isometric_force", muscle_.maxIsometricForce);
    required("optimal_fiber_length", muscle_.optimalFiberLength);
    required("tendon_slack_length", muscle_.tendonSlackLength);
    value("pennation_angle", muscle_.pennationAngle);
    CurveParameters p;
    value("active_min_norm_fiber_length", p.activeMinNormFiberLength);
    value("active_transition_norm_fiber_length", p.activeTransitionNormFiberLength);
    value("active_max_norm_fiber_length", p.activeMaxNormFiberLength);
    value("active_shallow_ascending_slope", p.activeShallowAscendingSlope);
    value("active_minimum_value", p.activeMinimumValue);
    value("passive_strain_at_zero_force", p.passiveStrainAtZeroForce);
    value("passive_strain_at_one_norm_force", p.passiveStrainAtOneNormForce);
    value("tendon_strain_at_one_norm_force", p.tendonStrainAtOneNormForce);
    // OpenSim: the optional shape properties of a curve are all given or none.
    const int passive = value("passive_stiffness_at_low_force", p.passiveStiffnessAtLowForce) +
                        value("passive_stiffness_at_one_norm_force", p.passiveStiffnessAtOneNormForce) +
                        value("passive_curviness", p.passiveCurviness);
    const int tendon = value("tendon_stiffness_at_one_norm_force", p.tendonStiffnessAtOneNormForce) +
                       value("tendon_norm_force_at_toe_end", p.tendonNormForceAtToeEnd) +
                       value("tendon_curviness", p.tendonCurviness);
    if (passive % 3)
        problems.add(m.where, element,
                     "passive_stiffness_at_low_force, passive_stiffness_at_one_norm_force and passive_curviness must "
                     "all be given or none");
    if (tendon % 3)
        problems.add(m.where, element,
                     "tendon_stiffness_at_one_norm_force, tendon_norm_force_at_toe_end and tendon_curviness must all "
                     "be given or none");
    p.passiveFitted = passive == 0;
    p.tendonFitted = tendon == 0;
    // The checks OpenSim's curve factory makes, so a bad curve is a message, not a failed construction.
    const double x0 = p.activeMinNormFiberLength, x1 = p.activeTransitionNormFiberLength, x3 = p.activeMaxNormFiberLength;
    if (!(x0 >= 0 && x1 > x0 && 1.0 > x1 && x3 > 1.0))
        problems.add(m.where, element, "active force-length lengths must satisfy 0 <= min < transition < 1 < max");
    if (!(p.passiveStrainAtOneNormForce > p.passiveStrainAtZeroForce))
        problems.add(m.where, element, "passive_strain_at_one_norm_force must exceed passive_strain_at_zero_force");
    if (!(p.tendonStrainAtOneNormForce > 0)) problems.add(m.where, element, "tendon_strain_at_one_norm_force must be > 0");
    for (const auto& [key, curve] : m.curves)
        problems.add(m.where, element, "the millard2012 model builds its own curves; curve '" + key + "' cannot replace one");
    problems.throwIfAny();

    const Curves c = makeCurves(p);
    muscle_.rigidTendon = rigidTendon || m.rigidTendon;
    muscle_.activeForceLength = [f = c.active](double l) { return f->value(l); };
    muscle_.passiveForceLength = [f = c.passive](double l) { return f->value(l); };
    // The tendon curve is a function of normalized length lT / lTs = 1 + strain.
    muscle_.tendonForceStrain = [f = c.tendon](double strain) { return f->value(1.0 + strain); };
}

MuscleEquilibrium Millard2012Muscle::equilibrium(double lMT, double a) const {
    return hill::solveEquilibrium(muscle_, lMT, a);
}

std::vector<OpenSimMuscleClass> Millard2012Factory::openSimClasses() const {
    // The curve objects' properties where the file gives them (OpenSim's defaults otherwise).
    const char* const A = "ActiveForceLengthCurve";
    const char* const P = "FiberForceLengthCurve";
    const char* const T = "TendonForceLengthCurve";
    return {{"Millard2012EquilibriumMuscle",
             false,
             "ignore_tendon_compliance",
             {{"", "activation_time_constant", "activation_time_constant"},
              {"", "deactivation_time_constant", "deactivation_time_constant"},
              // Read (and written back by the .osim writer), not used: zero at zero fiber velocity.
              {"", "fiber_damping", "fiber_damping"},
              {A, "min_norm_active_fiber_length", "active_min_norm_fiber_length"},
              {A, "transition_norm_fiber_length", "active_transition_norm_fiber_length"},
              {A, "max_norm_active_fiber_length", "active_max_norm_fiber_length"},
              {A, "shallow_ascending_slope", "active_shallow_ascending_slope"},
              {A, "minimum_value", "active_minimum_value"},
              {P, "strain_at_zero_force", "passive_strain_at_zero_force"},
              {P, "strain_at_one_norm_force", "passive_strain_at_one_norm_force"},
              {P, "stiffness_at_low_force", "passive_stiffness_at_low_force"},
              {P, "stiffness_at_one_norm_force", "passive_stiffness_at_one_norm_force"},
              {P, "curviness", "passive_curviness"},
              {T, "strain_at_one_norm_force", "tendon_strain_at_one_norm_force"},
              {T, "stiffness_at_one_norm_force", "tendon_stiffness_at_one_norm_force"},
              {T, "norm_force_at_toe_end", "tendon_norm_force_at_toe_end"},
              {T, "curviness", "tendon_curviness"}},
             {}}};
}

std::string Millard2012Factory::description() const {
    return "Millard 2012 equilibrium musculotendon (OpenSim Millard2012EquilibriumMuscle quintic Bezier curves), "
           "constant-width pennation, isometric equilibrium";
}

std::unique_ptr<MuscleModel> Millard2012Factory::create(const MuscleSpec& muscle, bool rigidTendon) const {
    return std::make_unique<Millard2012Muscle>(muscle, rigidTendon);
}

}  // namespace sinew::millard2012
