// Thelen (2003) musculotendon curves, as OpenSim's Thelen2003Muscle evaluates
// them, in static equilibrium and in forward dynamics (thelen2003_dynamics.cpp):
// the "thelen2003" muscle model (README.md).
#pragma once

#include <memory>

#include "fixed_width_equilibrium.h"
#include "spec/model_error.h"

namespace sinew::thelen2003 {

/// The curve shapes, OpenSim's defaults unless the muscle gives them.
struct CurveShapes {
    double fmaxTendonStrain = 0.04;   ///< e0T: tendon strain at F0 (OpenSim 4's default; the paper's 0.033)
    double fmaxMuscleStrain = 0.6;    ///< e0M: passive fiber strain at F0
    double kshapeActive = 0.45;       ///< gamma: active force-length width
    double kshapePassive = 5.0;       ///< kPE: passive exponential shape
};

/// OpenSim's Thelen2003Muscle dynamics properties, with its defaults
/// (Thelen2003Muscle.cpp, constructProperties).
struct DynamicsProperties {
    double af = 0.25;                  ///< Af: force-velocity shape (Thelen 2003 eq. 6)
    double flen = 1.4;                 ///< Flen: eccentric force asymptote, force / (a fl F0)
    double fvLinearExtrapThreshold = 0.95;  ///< fv beyond which the eccentric curve is extended linearly, / Flen
    double maximumPennationAngle = 1.4706289056333368;  ///< acos(0.1) rad: the fiber-length floor
    double activationTimeConstant = 0.015;    ///< tau_act (s)
    double deactivationTimeConstant = 0.050;  ///< tau_deact (s)
    double minimumActivation = 0.01;          ///< activation (and excitation) floor
    double maxContractionVelocity = 10;       ///< vmax, optimal fiber lengths per second
};

/// Thelen 2003 eqs. 6-7 as OpenSim's calcdlceN writes them, as a function of
/// fv = (force / F0 - fp) / (a fl): the normalized fiber velocity dlM/dt / (vmax l0)
/// at activation a, linearly extended below fv = 0 and above
/// fv_linear_extrap_threshold * Flen. `slope` receives its derivative in fv (> 0).
double fiberVelocityOfForceVelocity(const DynamicsProperties& p, double a, double fv, double& slope);
/// The inverse (OpenSim's calcfvInv, in closed form): fv at normalized fiber
/// velocity v, not below 0; `slope` receives dfv/dv (0 where fv is held at 0).
double forceVelocityOfFiberVelocity(const DynamicsProperties& p, double a, double v, double& slope);

/// fl(l) = exp(-(l - 1)^2 / gamma)  (Thelen 2003, eq. 2).
double activeForceLength(const CurveShapes& s, double normalizedFiberLength);
/// fp(l) = (exp(kPE (l - 1) / e0M) - 1) / (exp(kPE) - 1) for l > 1, else 0  (eq. 3).
double passiveForceLength(const CurveShapes& s, double normalizedFiberLength);
/// ft(e): exponential toe to (eToe, 0.33), then linear through (e0T, 1)  (eq. 4, with
/// OpenSim's exact eToe = 99 e0T e^3 / (166 e^3 - 67) for the paper's 0.609 e0T).
double tendonForceStrain(const CurveShapes& s, double strain);

class Thelen2003Muscle final : public MuscleModel {
public:
    /// Throws ModelError naming the muscle for missing or bad parameters.
    Thelen2003Muscle(const MuscleSpec& muscle, bool rigidTendon);
    MuscleEquilibrium equilibrium(double lMT, double a) const override;
    // A new object from the changed spec, then assigned: as create() would
    // build it, and nothing changes if the constructor throws.
    void setParameters(const MuscleSpec& muscle) override { *this = Thelen2003Muscle(muscle, muscle_.rigidTendon); }
    std::unique_ptr<MuscleModel> withParameters(const MuscleSpec& muscle) const override {
        return std::make_unique<Thelen2003Muscle>(muscle, muscle_.rigidTendon);
    }
    bool rigidTendon() const override { return muscle_.rigidTendon; }

    // Forward dynamics (thelen2003_dynamics.cpp).
    bool supportsDynamics() const override { return true; }
    double activationRate(double excitation, double activation) const override;
    MuscleDynamics fiberDynamics(double lMT, double lM, double a) const override;
    MuscleDynamics rigidTendonDynamics(double lMT, double vMT, double a) const override;
    double minimumFiberLength() const override { return minimumFiberLength_; }
    const DynamicsProperties& dynamicsProperties() const { return dynamics_; }

private:
    // Reads and checks the dynamics properties into dynamics_ and precomputes
    // the constants below (thelen2003_dynamics.cpp).
    void setUpDynamics(const MuscleSpec& muscle, DiagnosticList& problems);
    // Normalized curves and their slopes, evaluated directly (no std::function).
    double activeCurve(double n, double& slope) const;
    double passiveCurve(double n, double& slope) const;
    double tendonCurve(double strain, double& slope) const;

    hill::HillMuscle muscle_;
    CurveShapes shapes_;
    DynamicsProperties dynamics_;
    double width_ = 0;                 // l0 sin(alpha0): the parallelogram height (m)
    bool pennated_ = false;            // alpha0 > eps: OpenSim computes a pennation angle
    double sinMaximumPennation_ = 1, cosMaximumPennation_ = 0;
    double minimumFiberLength_ = 0;    // width / sin(maximum pennation), or 0.01 l0 unpennated (m)
    double minimumFiberLengthAlongTendon_ = 0;
    double maxVelocity_ = 0;           // vmax l0 (m/s)
    double inverseOptimalFiberLength_ = 0, inverseTendonSlackLength_ = 0;
    double inverseKshapeActive_ = 0, passiveRate_ = 0, passiveScale_ = 0;  // 1/gamma; kPE/e0M, 1/(exp(kPE) - 1)
    double toeStrain_ = 0, toeRate_ = 0, toeScale_ = 0, linearSlope_ = 0;  // eToe; 3/eToe; 0.33/(e^3 - 1); kLin
};

class Thelen2003Factory final : public MuscleModelFactory {
public:
    std::string description() const override;
    std::unique_ptr<MuscleModel> create(const MuscleSpec& muscle, bool rigidTendon) const override;
    std::vector<OpenSimMuscleClass> openSimClasses() const override;
};

}  // namespace sinew::thelen2003
