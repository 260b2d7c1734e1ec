#include "thelen2003_muscle.h"

#include <cmath>

#include "spec/model_error.h"

namespace sinew::thelen2003 {

double activeForceLength(const CurveShapes& s, double l) { return std::exp(-(l - 1.0) * (l - 1.0) / s.kshapeActive); }

double passiveForceLength(const CurveShapes& s, double l) {
    if (!(l > 1.0)) return 0.0;
    return (std::exp(s.kshapePassive * (l - 1.0) / s.fmaxMuscleStrain) - 1.0) / (std::exp(s.kshapePassive) - 1.0);
}

double tendonForceStrain(const CurveShapes& s, double strain) {
    // Thelen 2003 eq. 4: kToe = 3, FToe = 0.33; OpenSim's closed form of eToe and
    // of the linear slope, so that the two pieces meet with one tangent.
    const double kToe = 3.0, fToe = 0.33, e3 = std::exp(3.0);
    const double eToe = 99.0 * s.fmaxTendonStrain * e3 / (166.0 * e3 - 67.0);
    const double kLin = 0.67 / (s.fmaxTendonStrain - eToe);
    if (strain > eToe) return kLin * (strain - eToe) + fToe;
    if (strain > 0.0) return fToe / (std::exp(kToe) - 1.0) * (std::exp(kToe * strain / eToe) - 1.0);
    return 0.0;
}

Thelen2003Muscle::Thelen2003Muscle(const MuscleSpec& m, bool rigidTendon) {
    const std::string element = "muscle '" + m.name + "'";
    DiagnosticList problems;
    auto where = [&](const std::string& key) {
        const auto it = m.parameterWhere.find(key);
        return it == m.parameterWhere.end() || it->second.file.empty() ? m.where : it->second;
    };
    auto positive = [&](const char* key, double fallback, bool required) {
        const auto it = m.parameters.find(key);
        if (it == m.parameters.end()) {
            if (required) problems.add(m.where, element, std::string("missing parameter ") + key + " (the thelen2003 model needs it)");
            return fallback;
        }
        if (!(it->second > 0) || !std::isfinite(it->second))
            problems.add(where(key), element, std::string(key) + " must be > 0, got " + std::to_string(it->second));
        return it->second;
    };
    muscle_.name = m.name;
    muscle_.maxIsometricForce = positive("max_isometric_force", 1, true);
    muscle_.optimalFiberLength = positive("optimal_fiber_length", 1, true);
    muscle_.tendonSlackLength = positive("tendon_slack_length", 1, true);
    muscle_.pennationAngle = m.parameter("pennation_angle", 0.0);
    if (!(muscle_.pennationAngle >= 0 && muscle_.pennationAngle < M_PI / 2))
        problems.add(where("pennation_angle"), element, "pennation_angle must be in [0, 90) degrees");
    shapes_.fmaxTendonStrain = positive("fmax_tendon_strain", shapes_.fmaxTendonStrain, false);
    shapes_.fmaxMuscleStrain = positive("fmax_muscle_strain", shapes_.fmaxMuscleStrain, false);
    shapes_.kshapeActive = positive("kshape_active", shapes_.kshapeActive, false);
    shapes_.kshapePassive = positive("kshape_passive", shapes_.kshapePassive, false);
    setUpDynamics(m, problems);
    for (const auto& [key, curve] : m.curves)
        problems.add(m.where, element, "the thelen2003 model has analytic curves; curve '" + key + "' cannot replace one");
    problems.throwIfAny();
    muscle_.rigidTendon = rigidTendon || m.rigidTendon;
    const CurveShapes s = shapes_;
    muscle_.activeForceLength = [s](double l) { return activeForceLength(s, l); };
    muscle_.passiveForceLength = [s](double l) { return passiveForceLength(s, l); };
    muscle_.tendonForceStrain = [s](double e) { return tendonForceStrain(s, e); };
}

MuscleEquilibrium Thelen2003Muscle::equilibrium(double lMT, double a) const {
    return hill::solveEquilibrium(muscle_, lMT, a);
}

std::vector<OpenSimMuscleClass> Thelen2003Factory::openSimClasses() const {
    return {{"Thelen2003Muscle",
             false,
             "",
             {{"", "activation_time_constant", "activation_time_constant"},
              {"", "deactivation_time_constant", "deactivation_time_constant"},
              {"", "FmaxTendonStrain", "fmax_tendon_strain"},
              {"", "FmaxMuscleStrain", "fmax_muscle_strain"},
              {"", "KshapeActive", "kshape_active"},
              {"", "KshapePassive", "kshape_passive"},
              {"", "Af", "af"},
              {"", "Flen", "flen"},
              {"", "fv_linear_extrap_threshold", "fv_linear_extrap_threshold"},
              {"", "maximum_pennation_angle", "maximum_pennation_angle"},
              {"", "minimum_activation", "minimum_activation"}},
             {}}};
}

std::string Thelen2003Factory::description() const {
    return "Thelen 2003 Hill-type musculotendon (OpenSim Thelen2003Muscle curves), constant-width pennation, "
           "isometric equilibrium and OpenSim's forward dynamics (activation, inverted force-velocity, rigid-tendon form)";
}

std::unique_ptr<MuscleModel> Thelen2003Factory::create(const MuscleSpec& muscle, bool rigidTendon) const {
    return std::make_unique<Thelen2003Muscle>(muscle, rigidTendon);
}

}  // namespace sinew::thelen2003
