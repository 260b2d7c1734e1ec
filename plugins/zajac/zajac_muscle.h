// Zajac's (1989) generic Hill-type musculotendon model: the "zajac" muscle model.
//
// Scaled by F0, l0, alpha0 and lTs; three normalized curves (active and passive
// force-length of the fiber, force-strain of the tendon); constant-width
// pennation; isometric equilibrium solved for the fiber length. Equations,
// solver and the rules for slack tendons and several roots: README.md.
#pragma once

#include <memory>
#include <string>

#include "math/scalar_function.h"
#include "math/simm_spline.h"
#include "muscle/muscle_model.h"

namespace sinew::zajac {

/// The curve names a muscle's `curves` map may hold.
extern const char* const kActiveForceLength;   ///< fl(lM / l0), force / F0
extern const char* const kPassiveForceLength;  ///< fp(lM / l0), force / F0
extern const char* const kTendonForceLength;   ///< ft((lT - lTs) / lTs), force / F0
extern const char* const kForceVelocity;       ///< fv(vM / (vmax l0)), force / (a fl F0); dynamics only

/// The default curves (BothLegs / Schutte 1993 set; force-velocity: the
/// Delp1990Muscle default), as FunctionSpecs.
FunctionSpec defaultCurve(const std::string& name);

// A normalized curve: a spline is evaluated as SimmSpline directly, with a
// piece hint (an equilibrium solve evaluates it many times at nearby x), any
// other function through ScalarFunction.
class Curve {
public:
    Curve() = default;
    explicit Curve(const FunctionSpec& f);
    double value(double x, int& hint) const { return spline_ ? spline_->value(x, hint) : function_->value(x); }
    /// The value, and its derivative in `slope`.
    double value(double x, int& hint, double& slope) const {
        if (spline_) return spline_->value(x, hint, slope);
        slope = function_->derivative(x, 1);
        return function_->value(x);
    }

private:
    std::shared_ptr<const SimmSpline> spline_;
    std::shared_ptr<const ScalarFunction> function_;
};

/// The spline piece each curve used last (-1: none). Trivial, so a per-thread
/// table of them is constant-initialised (no TLS guard); start from kNoHints.
struct CurveHints {
    int active, passive, tendon;
};
constexpr CurveHints kNoHints{-1, -1, -1};

class ZajacMuscle final : public MuscleModel {
public:
    struct Parameters {
        double maxIsometricForce = 0;    ///< F0 (N)
        double optimalFiberLength = 0;   ///< l0 (m)
        double tendonSlackLength = 0;    ///< lTs (m)
        double pennationAngle = 0;       ///< alpha0 at l0 (rad)
    };

    /// Checks parameters and curves; throws ModelError naming the muscle.
    ZajacMuscle(const MuscleSpec& muscle, bool rigidTendon);

    MuscleEquilibrium equilibrium(double lMT, double a) const override;
    // A new object from the changed spec, then assigned: as create() would
    // build it, and nothing changes if the constructor throws.
    void setParameters(const MuscleSpec& muscle) override { *this = ZajacMuscle(muscle, rigid_); }
    std::unique_ptr<MuscleModel> withParameters(const MuscleSpec& muscle) const override {
        return std::make_unique<ZajacMuscle>(muscle, rigid_);
    }
    bool rigidTendon() const override { return rigid_; }

    // Forward dynamics (zajac_dynamics.cpp).
    bool supportsDynamics() const override { return true; }
    double activationRate(double excitation, double activation) const override;
    MuscleDynamics fiberDynamics(double lMT, double lM, double a) const override;
    MuscleDynamics rigidTendonDynamics(double lMT, double vMT, double a) const override;
    double minimumFiberLength() const override { return minimumFiberLength_; }

private:
    // Forces (N) at fiber projection x = lM cos(alpha) on the tendon line and
    // tendon stretch u = lT - lTs (both m): the solver's inner loop, no angles.
    struct Forces {
        double fiberLength, cosAlpha, active, passive, tendon, residual;
    };
    // With `slope`, also d(residual)/du at fixed path length (N/m), for Newton steps.
    Forces forcesAt(double x, double u, double a, CurveHints& hints, double* slope = nullptr) const;
    // Everything at x and u, the pennation angle included.
    MuscleEquilibrium stateAt(double x, double u, double a) const;
    MuscleEquilibrium fromForces(double x, double u, const Forces& f) const;
    // Tendon force minus fiber force along the tendon (N) at tendon stretch u = lT - lTs.
    double imbalance(double u, double lMT, double a, CurveHints& hints) const;
    MuscleEquilibrium slack(double lMT, double a) const;
    CurveHints& threadHints() const;

    std::string name_;
    Parameters p_;
    double width_ = 0;  // l0 sin(alpha0): the constant muscle width (m)
    double inverseOptimalFiberLength_ = 0, inverseTendonSlackLength_ = 0;  // 1/l0, 1/lTs: the solver's loop multiplies
    double optimalProjection_ = 0;  // l0 cos(alpha0): the solver's start, lM = l0
    bool rigid_ = false;
    size_t id_ = 0;  // index of this muscle's hints in each thread's table
    Curve active_, passive_, tendon_, forceVelocity_;
    // Dynamics: activation and deactivation time constants (s), maximum
    // contraction velocity (m/s, = vmax * l0), fiber damping (force/F0 per unit
    // normalized velocity), shortest fiber length (m).
    double activationTime_ = 0.01, deactivationTime_ = 0.04, maxVelocity_ = 0, damping_ = 0.1;
    double minimumFiberLength_ = 0;
    // Normalized fiber velocity v/(vmax l0) balancing fiber and tendon: solves
    // a fl fv(v) + damping v = target (monotone in v).
    double balancingVelocity(double afl, double target) const;
};

class ZajacFactory final : public MuscleModelFactory {
public:
    std::string description() const override;
    std::unique_ptr<MuscleModel> create(const MuscleSpec& muscle, bool rigidTendon) const override;
    std::vector<OpenSimMuscleClass> openSimClasses() const override;
};

}  // namespace sinew::zajac
