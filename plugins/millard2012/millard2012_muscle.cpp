#include "millard2012_muscle.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <stdexcept>

#include "spec/model_error.h"

namespace sinew::millard2012 {

CurveParameters asOpenSimFinalizes(CurveParameters p, bool singularityFree) {
    // Millard2012EquilibriumMuscle.cpp, extendFinalizeFromProperties.
    ForceVelocityShape& f = p.forceVelocity;
    if (singularityFree) {
        p.activeMinimumValue = std::min(p.activeMinimumValue, 0.0);
        f.concentricSlopeAtVmax = std::min(f.concentricSlopeAtVmax, 0.0);
        f.eccentricSlopeAtVmax = std::min(f.eccentricSlopeAtVmax, 0.0);
    } else {
        p.activeMinimumValue = std::max(p.activeMinimumValue, 0.1);
        f.concentricSlopeAtVmax = std::max(f.concentricSlopeAtVmax, 0.5 * f.concentricSlopeNearVmax);
        f.eccentricSlopeAtVmax = std::max(f.eccentricSlopeAtVmax, 0.5 * f.eccentricSlopeNearVmax);
    }
    return p;
}

namespace {

// One curve object per distinct shape, shared by every muscle that has it (a
// model's muscles mostly have OpenSim's default curves): less memory, and the
// curves a simulation evaluates stay in cache. Keyed by the curve's kind and
// defining numbers; held weakly, so a curve lives as long as a muscle uses it.
template <class Build>
std::shared_ptr<const QuinticBezierCurve> sharedCurve(int kind, const std::vector<double>& shape, Build build) {
    static std::mutex mutex;
    static std::map<std::pair<int, std::vector<double>>, std::weak_ptr<const QuinticBezierCurve>> curves;
    std::lock_guard<std::mutex> lock(mutex);
    std::weak_ptr<const QuinticBezierCurve>& kept = curves[{kind, shape}];
    if (auto curve = kept.lock()) return curve;
    auto curve = std::make_shared<const QuinticBezierCurve>(build());
    kept = curve;
    return curve;
}

}  // namespace

Curves makeCurves(const CurveParameters& p) {
    Curves c;
    // ActiveForceLengthCurve::createSimTKFunction: x2 = 1, curviness 1.
    c.active = sharedCurve(0,
                           {p.activeMinNormFiberLength, p.activeTransitionNormFiberLength, p.activeMaxNormFiberLength,
                            p.activeMinimumValue, p.activeShallowAscendingSlope},
                           [&] {
                               return activeForceLengthCurve(p.activeMinNormFiberLength,
                                                             p.activeTransitionNormFiberLength, 1.0,
                                                             p.activeMaxNormFiberLength, p.activeMinimumValue,
                                                             p.activeShallowAscendingSlope, 1.0);
                           });
    // FiberForceLengthCurve::ensureCurveUpToDate: the fitted defaults.
    const double e0 = p.passiveStrainAtZeroForce, e1 = p.passiveStrainAtOneNormForce;
    const double kLow = p.passiveFitted ? 0.2 : p.passiveStiffnessAtLowForce;
    const double kIso = p.passiveFitted ? 2.0 / (e1 - e0) : p.passiveStiffnessAtOneNormForce;
    const double cP = p.passiveFitted ? 0.75 : p.passiveCurviness;
    c.passive = sharedCurve(1, {e0, e1, kLow, kIso, cP}, [&] { return fiberForceLengthCurve(e0, e1, kLow, kIso, cP); });
    // TendonForceLengthCurve::ensureCurveUpToDate: the fitted defaults.
    const double eT = p.tendonStrainAtOneNormForce;
    const double kT = p.tendonFitted ? 1.375 / eT : p.tendonStiffnessAtOneNormForce;
    const double fToe = p.tendonFitted ? 2.0 / 3.0 : p.tendonNormForceAtToeEnd;
    const double cT = p.tendonFitted ? 0.5 : p.tendonCurviness;
    c.tendon = sharedCurve(2, {eT, kT, fToe, cT}, [&] { return tendonForceLengthCurve(eT, kT, fToe, cT); });
    const auto shapeOf = [](const ForceVelocityShape& f) {
        return std::vector<double>{f.concentricSlopeAtVmax, f.concentricSlopeNearVmax, f.isometricSlope,
                                   f.eccentricSlopeAtVmax,  f.eccentricSlopeNearVmax,  f.maxEccentricForce,
                                   f.concentricCurviness,   f.eccentricCurviness};
    };
    c.forceVelocity = sharedCurve(3, shapeOf(p.forceVelocity), [&] { return forceVelocityCurve(p.forceVelocity); });
    // Millard2012EquilibriumMuscle::extendFinalizeFromProperties: the inverse's
    // slopes at vmax are half those near vmax, so that it stays finite.
    ForceVelocityShape inverse = p.forceVelocity;
    inverse.concentricSlopeAtVmax = 0.5 * inverse.concentricSlopeNearVmax;
    inverse.eccentricSlopeAtVmax = 0.5 * inverse.eccentricSlopeNearVmax;
    c.forceVelocityInverse = sharedCurve(4, shapeOf(inverse), [&] { return forceVelocityInverseCurve(inverse); });
    return c;
}

namespace {
// Below it, OpenSim switches to the classic (undamped) model (Millard2012EquilibriumMuscle.cpp).
constexpr double kMinNonzeroDamping = 0.001;
// SimTK::SignificantReal (eps^(7/8)), OpenSim's threshold for "not zero".
const double kSignificantReal = std::pow(std::numeric_limits<double>::epsilon(), 0.875);
}  // namespace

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
    auto check = [&](bool ok, const std::string& message) {
        if (!ok) problems.add(m.where, element, message);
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
    ForceVelocityShape& fv = p.forceVelocity;
    value("force_velocity_concentric_slope_at_vmax", fv.concentricSlopeAtVmax);
    value("force_velocity_concentric_slope_near_vmax", fv.concentricSlopeNearVmax);
    value("force_velocity_isometric_slope", fv.isometricSlope);
    value("force_velocity_eccentric_slope_at_vmax", fv.eccentricSlopeAtVmax);
    value("force_velocity_eccentric_slope_near_vmax", fv.eccentricSlopeNearVmax);
    value("force_velocity_max_eccentric_multiplier", fv.maxEccentricForce);
    value("force_velocity_concentric_curviness", fv.concentricCurviness);
    value("force_velocity_eccentric_curviness", fv.eccentricCurviness);
    // Dynamics (Millard2012EquilibriumMuscle::constructProperties defaults).
    double vmax = 10.0;
    value("max_contraction_velocity", vmax);
    value("fiber_damping", damping_);
    value("minimum_activation", minimumActivation_);
    value("activation_time_constant", activationTime_);
    value("deactivation_time_constant", deactivationTime_);
    maximumPennation_ = std::acos(0.1);
    value("maximum_pennation_angle", maximumPennation_);
    muscle_.rigidTendon = rigidTendon || m.rigidTendon;
    // OpenSim: fiber_damping below 0.001 is the classic model, without damping.
    if (damping_ < kMinNonzeroDamping) damping_ = 0.0;
    const bool classic = !muscle_.rigidTendon && damping_ == 0.0;

    // The checks OpenSim's curve factory makes, so a bad curve is a message, not a failed construction.
    const double x0 = p.activeMinNormFiberLength, x1 = p.activeTransitionNormFiberLength, x3 = p.activeMaxNormFiberLength;
    check(x0 >= 0 && x1 > x0 && 1.0 > x1 && x3 > 1.0,
          "active force-length lengths must satisfy 0 <= min < transition < 1 < max");
    // FiberForceLengthCurve (SmoothSegmentedFunctionFactory::createFiberForceLengthCurve):
    // the passive curve may start before the optimal length (a negative
    // strain_at_zero_force), it must only rise to F0 after it starts.
    const double span = p.passiveStrainAtOneNormForce - p.passiveStrainAtZeroForce;
    check(span > 0, "passive_strain_at_one_norm_force must exceed passive_strain_at_zero_force");
    if (span > 0 && !p.passiveFitted) {
        check(p.passiveStiffnessAtOneNormForce > 1.0 / span,
              "passive_stiffness_at_one_norm_force must exceed 1 / (strain at one norm force - strain at zero force)");
        check(p.passiveStiffnessAtLowForce > 0 && p.passiveStiffnessAtLowForce < 1.0 / span,
              "passive_stiffness_at_low_force must be in (0, 1 / (strain at one norm force - strain at zero force))");
        check(p.passiveCurviness >= 0 && p.passiveCurviness <= 1, "passive_curviness must be in [0, 1]");
    }
    if (span > 0 && p.passiveFitted) check(0.2 < 1.0 / span, "the fitted passive curve needs a strain span below 5");
    check(p.tendonStrainAtOneNormForce > 0, "tendon_strain_at_one_norm_force must be > 0");
    if (p.tendonStrainAtOneNormForce > 0 && !p.tendonFitted) {
        check(p.tendonStiffnessAtOneNormForce > 1.0 / p.tendonStrainAtOneNormForce,
              "tendon_stiffness_at_one_norm_force must exceed 1 / tendon_strain_at_one_norm_force");
        check(p.tendonNormForceAtToeEnd > 0 && p.tendonNormForceAtToeEnd < 1, "tendon_norm_force_at_toe_end must be in (0, 1)");
        check(p.tendonCurviness >= 0 && p.tendonCurviness <= 1, "tendon_curviness must be in [0, 1]");
    }
    // ForceVelocityCurve as OpenSim finalizes it (near-vmax slopes at least sqrt(eps)),
    // and createFiberForceVelocityCurve's rules on what it then builds.
    const CurveParameters used = asOpenSimFinalizes(p, !classic);
    const ForceVelocityShape& f = used.forceVelocity;
    check(fv.concentricSlopeNearVmax >= 1.4901161193847656e-08 && fv.eccentricSlopeNearVmax >= 1.4901161193847656e-08,
          "force_velocity_concentric_slope_near_vmax and force_velocity_eccentric_slope_near_vmax must be >= 1.49e-8");
    check(f.maxEccentricForce > 1, "force_velocity_max_eccentric_multiplier must be > 1");
    check(f.concentricSlopeAtVmax >= 0 && f.concentricSlopeAtVmax < 1 && f.concentricSlopeNearVmax > f.concentricSlopeAtVmax &&
              f.concentricSlopeNearVmax < 1,
          "force-velocity concentric slopes must satisfy 0 <= at vmax < near vmax < 1");
    check(f.isometricSlope > 1, "force_velocity_isometric_slope must be > 1");
    check(f.eccentricSlopeAtVmax >= 0 && f.eccentricSlopeNearVmax >= f.eccentricSlopeAtVmax &&
              f.eccentricSlopeNearVmax < f.maxEccentricForce - 1,
          "force-velocity eccentric slopes must satisfy 0 <= at vmax <= near vmax < max eccentric multiplier - 1");
    check(f.concentricCurviness >= 0 && f.concentricCurviness <= 1 && f.eccentricCurviness >= 0 &&
              f.eccentricCurviness <= 1,
          "force_velocity_concentric_curviness and force_velocity_eccentric_curviness must be in [0, 1]");
    // MuscleFirstOrderActivationDynamicModel, MuscleFixedWidthPennationModel.
    check(activationTime_ > 0 && deactivationTime_ > 0, "activation and deactivation time constants must be > 0");
    check(vmax > 0, "max_contraction_velocity must be > 0");
    check(minimumActivation_ >= 0 && minimumActivation_ < 1, "minimum_activation must be in [0, 1)");
    if (classic)
        check(minimumActivation_ >= 0.01,
              "minimum_activation must be >= 0.01 without fiber damping and with an elastic tendon (OpenSim's rule: "
              "the classic Hill model is singular at activation 0)");
    check(maximumPennation_ >= 0 && maximumPennation_ <= M_PI / 2, "maximum_pennation_angle must be in [0, 90] degrees");
    for (const auto& [key, curve] : m.curves)
        problems.add(m.where, element, "the millard2012 model builds its own curves; curve '" + key + "' cannot replace one");
    problems.throwIfAny();

    try {
        curves_ = makeCurves(used);
    } catch (const std::invalid_argument& e) {
        throw ModelError(m.where, element, std::string("its curves cannot be built: ") + e.what());
    }
    muscle_.activeForceLength = [f = curves_.active](double l) { return f->value(l); };
    muscle_.passiveForceLength = [f = curves_.passive](double l) { return f->value(l); };
    // The tendon curve is a function of normalized length lT / lTs = 1 + strain.
    muscle_.tendonForceStrain = [f = curves_.tendon](double strain) { return f->value(1.0 + strain); };

    maxIsometricForce_ = muscle_.maxIsometricForce;
    optimalFiberLength_ = muscle_.optimalFiberLength;
    tendonSlackLength_ = muscle_.tendonSlackLength;
    inverseOptimalFiberLength_ = 1.0 / optimalFiberLength_;
    inverseTendonSlackLength_ = 1.0 / tendonSlackLength_;
    maxVelocity_ = vmax * optimalFiberLength_;
    // MuscleFixedWidthPennationModel::extendFinalizeFromProperties.
    width_ = optimalFiberLength_ * std::sin(muscle_.pennationAngle);
    pennated_ = muscle_.pennationAngle > std::numeric_limits<double>::epsilon();
    sinMaximumPennation_ = std::sin(maximumPennation_);
    const double shortestPennated =
        maximumPennation_ > kSignificantReal ? width_ / sinMaximumPennation_ : 0.01 * optimalFiberLength_;
    // Millard2012EquilibriumMuscle: the longer of the active curve's start and the pennation limit.
    minimumFiberLength_ = std::max(kSignificantReal, std::max(p.activeMinNormFiberLength * optimalFiberLength_, shortestPennated));
    minimumFiberLengthAlongTendon_ = minimumFiberLength_ * std::cos(pennationAngle(minimumFiberLength_));
}

double Millard2012Muscle::pennationAngle(double lM) const {
    // MuscleFixedWidthPennationModel::calcPennationAngle: the maximum at and
    // below the minimum fiber length.
    if (!pennated_) return 0.0;
    if (!(lM > minimumFiberLength_)) return maximumPennation_;
    const double s = width_ / lM;
    return s < sinMaximumPennation_ ? std::asin(s) : maximumPennation_;
}

MuscleEquilibrium Millard2012Muscle::equilibrium(double lMT, double a) const {
    return hill::solveEquilibrium(muscle_, lMT, a);
}

std::vector<OpenSimMuscleClass> Millard2012Factory::openSimClasses() const {
    // The curve objects' properties where the file gives them (OpenSim's defaults otherwise).
    const char* const A = "ActiveForceLengthCurve";
    const char* const P = "FiberForceLengthCurve";
    const char* const T = "TendonForceLengthCurve";
    const char* const V = "ForceVelocityCurve";
    return {{"Millard2012EquilibriumMuscle",
             false,
             "ignore_tendon_compliance",
             {{"", "activation_time_constant", "activation_time_constant"},
              {"", "deactivation_time_constant", "deactivation_time_constant"},
              {"", "fiber_damping", "fiber_damping"},
              {"", "minimum_activation", "minimum_activation"},
              {"", "maximum_pennation_angle", "maximum_pennation_angle"},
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
              {T, "curviness", "tendon_curviness"},
              {V, "concentric_slope_at_vmax", "force_velocity_concentric_slope_at_vmax"},
              {V, "concentric_slope_near_vmax", "force_velocity_concentric_slope_near_vmax"},
              {V, "isometric_slope", "force_velocity_isometric_slope"},
              {V, "eccentric_slope_at_vmax", "force_velocity_eccentric_slope_at_vmax"},
              {V, "eccentric_slope_near_vmax", "force_velocity_eccentric_slope_near_vmax"},
              {V, "max_eccentric_velocity_force_multiplier", "force_velocity_max_eccentric_multiplier"},
              {V, "concentric_curviness", "force_velocity_concentric_curviness"},
              {V, "eccentric_curviness", "force_velocity_eccentric_curviness"}},
             {}}};
}

std::string Millard2012Factory::description() const {
    return "Millard 2012 equilibrium musculotendon (OpenSim Millard2012EquilibriumMuscle quintic Bezier curves), "
           "constant-width pennation, isometric equilibrium and forward dynamics (damped or classic fiber, rigid tendon)";
}

std::unique_ptr<MuscleModel> Millard2012Factory::create(const MuscleSpec& muscle, bool rigidTendon) const {
    return std::make_unique<Millard2012Muscle>(muscle, rigidTendon);
}

}  // namespace sinew::millard2012
