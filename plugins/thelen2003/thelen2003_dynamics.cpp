// Forward dynamics of the Thelen (2003) musculotendon as OpenSim's
// Thelen2003Muscle computes it (OpenSim/Actuators/Thelen2003Muscle.cpp,
// MuscleFirstOrderActivationDynamicModel.cpp, MuscleFixedWidthPennationModel.cpp;
// equations in README.md, "Forward dynamics").
//
// Activation: da/dt = (u - a) / tau with tau = tau_act (0.5 + 1.5 a) when u > a,
// tau_deact / (0.5 + 1.5 a) otherwise, a and u floored at minimum_activation.
//
// Fiber velocity (compliant tendon, the fiber length is the state): the fiber
// carries the tendon's force, F0 ft = F0 (a fl fv + fp) cos(alpha), so
// fv = (ft / cos(alpha) - fp) / (a fl), and Thelen's eqs. 6-7 give the velocity
// from fv directly (OpenSim's calcdlceN): no root to find. The fiber may not
// shorten below its floor (the length at maximum_pennation_angle, or 1% of l0
// unpennated); there its velocity is held at 0 while it would shorten.
//
// Rigid tendon: the fiber follows the path, dlM/dt = cos(alpha) dlMT/dt, and fv
// is the inverse of eqs. 6-7 (OpenSim iterates it in calcfvInv; it is in closed
// form here, each piece a Moebius map).
//
// Everything is normalized to fv = force / (a fl F0): eqs. 6-7 depend on the
// force and a fl only through their ratio.
#include <algorithm>
#include <cmath>
#include <string>

#include "thelen2003_muscle.h"

namespace sinew::thelen2003 {

namespace {

// Thelen 2003 eq. 6's activation scaling of the velocity, (0.25 + 0.75 a) (OpenSim's calcdlceN).
double velocityScale(double a) { return 0.25 + 0.75 * a; }

// The Thelen curve without its linear extensions, at 0 < fv < threshold * Flen.
double thelenVelocity(const DynamicsProperties& p, double k, double fv, double& slope) {
    if (fv <= 1.0) {  // concentric: b = a fl + F / Af
        const double b = 1.0 + fv / p.af;
        slope = k * (1.0 + 1.0 / p.af) / (b * b);
        return k * (fv - 1.0) / b;
    }
    // eccentric: b = (2 + 2/Af)(a fl Flen - F) / (Flen - 1)
    const double c = 2.0 + 2.0 / p.af, span = p.flen - 1.0, gap = p.flen - fv;
    slope = k * span * span / (c * gap * gap);
    return k * (fv - 1.0) * span / (c * gap);
}

}  // namespace

double fiberVelocityOfForceVelocity(const DynamicsProperties& p, double a, double fv, double& slope) {
    const double k = velocityScale(a);
    if (fv <= 0.0) {  // beyond the concentric asymptote: the tangent at fv = 0
        slope = k * (1.0 + 1.0 / p.af);
        return -k + slope * fv;
    }
    const double top = p.fvLinearExtrapThreshold * p.flen;
    if (fv < top) return thelenVelocity(p, k, fv, slope);
    const double v0 = thelenVelocity(p, k, top, slope);  // the tangent at the threshold
    return v0 + slope * (fv - top);
}

double forceVelocityOfFiberVelocity(const DynamicsProperties& p, double a, double v, double& slope) {
    const double k = velocityScale(a);
    if (v <= -k) {  // calcfvInv returns max(0, fv)
        slope = 0.0;
        return 0.0;
    }
    if (v <= 0.0) {  // v (1 + fv/Af) = k (fv - 1)
        const double fv = (k + v) / (k - v / p.af), b = 1.0 + fv / p.af;
        slope = b * b / (k * (1.0 + 1.0 / p.af));
        return fv;
    }
    const double top = p.fvLinearExtrapThreshold * p.flen;
    double topSlope = 0.0;
    const double vTop = thelenVelocity(p, k, top, topSlope);
    if (v < vTop) {  // v c (Flen - fv) = k (fv - 1)(Flen - 1)
        const double c = 2.0 + 2.0 / p.af, span = p.flen - 1.0;
        const double fv = (v * c * p.flen + k * span) / (v * c + k * span), gap = p.flen - fv;
        slope = c * gap * gap / (k * span * span);
        return fv;
    }
    slope = 1.0 / topSlope;
    return top + (v - vTop) * slope;
}

void Thelen2003Muscle::setUpDynamics(const MuscleSpec& m, DiagnosticList& problems) {
    const std::string element = "muscle '" + m.name + "'";
    const auto where = [&](const std::string& key) {
        const auto it = m.parameterWhere.find(key);
        return it == m.parameterWhere.end() || it->second.file.empty() ? m.where : it->second;
    };
    // A property from the spec, OpenSim's default when absent; `valid` states
    // OpenSim's own check (Thelen2003Muscle::extendFinalizeFromProperties and
    // its activation and pennation models'), `rule` says it.
    const auto read = [&](const char* key, double& value, auto valid, const char* rule) {
        const auto it = m.parameters.find(key);
        if (it != m.parameters.end()) value = it->second;
        if (!std::isfinite(value) || !valid(value))
            problems.add(where(key), element, std::string(key) + " must be " + rule + ", got " + std::to_string(value));
    };
    DynamicsProperties& d = dynamics_;
    const auto positive = [](double x) { return x > 0; };
    read("af", d.af, positive, "> 0");
    read("flen", d.flen, [](double x) { return x > 1; }, "> 1");
    read("fv_linear_extrap_threshold", d.fvLinearExtrapThreshold, [&](double x) { return x * d.flen > 1; },
         "> 1 / flen");
    // OpenSim allows 90 degrees; a fiber at that floor would transmit no force
    // (fv = ft / cos(alpha) ... is singular), so 90 is refused.
    read("maximum_pennation_angle", d.maximumPennationAngle, [](double x) { return x >= 0 && x < M_PI / 2; },
         "in [0, 90) degrees");
    read("activation_time_constant", d.activationTimeConstant, positive, "> 0");
    read("deactivation_time_constant", d.deactivationTimeConstant, positive, "> 0");
    read("minimum_activation", d.minimumActivation, [](double x) { return x >= 0.01 && x < 1; },
         "in [0.01, 1) (OpenSim's floor)");
    read("max_contraction_velocity", d.maxContractionVelocity, positive, "> 0");

    const double l0 = muscle_.optimalFiberLength, alpha0 = muscle_.pennationAngle;
    width_ = l0 * std::sin(alpha0);
    pennated_ = alpha0 > 2.220446049250313e-16;  // SimTK::Eps, as calcPennationAngle
    sinMaximumPennation_ = std::sin(d.maximumPennationAngle);
    cosMaximumPennation_ = std::cos(d.maximumPennationAngle);
    // MuscleFixedWidthPennationModel::extendFinalizeFromProperties: the length
    // at the maximum pennation angle (SimTK::SignificantReal = eps^(7/8)), or 1%
    // of l0 when that angle is 0. An unpennated fiber (width 0) may thus reach 0.
    const double significant = std::pow(2.220446049250313e-16, 0.875);
    minimumFiberLength_ = d.maximumPennationAngle > significant ? width_ / sinMaximumPennation_ : 0.01 * l0;
    minimumFiberLengthAlongTendon_ = minimumFiberLength_ * cosMaximumPennation_;
    maxVelocity_ = d.maxContractionVelocity * l0;
    inverseOptimalFiberLength_ = 1.0 / l0;
    inverseTendonSlackLength_ = 1.0 / muscle_.tendonSlackLength;
    inverseKshapeActive_ = 1.0 / shapes_.kshapeActive;
    passiveRate_ = shapes_.kshapePassive / shapes_.fmaxMuscleStrain;
    passiveScale_ = 1.0 / (std::exp(shapes_.kshapePassive) - 1.0);
    const double e3 = std::exp(3.0);
    toeStrain_ = 99.0 * shapes_.fmaxTendonStrain * e3 / (166.0 * e3 - 67.0);
    toeRate_ = 3.0 / toeStrain_;
    toeScale_ = 0.33 / (e3 - 1.0);
    linearSlope_ = 0.67 / (shapes_.fmaxTendonStrain - toeStrain_);
}

// The curves as calcfal, calcfpe, calcfse and their derivatives.
double Thelen2003Muscle::activeCurve(double n, double& slope) const {
    const double d = n - 1.0, f = std::exp(-d * d * inverseKshapeActive_);
    slope = -2.0 * d * inverseKshapeActive_ * f;
    return f;
}

double Thelen2003Muscle::passiveCurve(double n, double& slope) const {
    if (!(n > 1.0)) return slope = 0.0;
    const double e = std::exp(passiveRate_ * (n - 1.0));
    slope = passiveRate_ * e * passiveScale_;
    return (e - 1.0) * passiveScale_;
}

double Thelen2003Muscle::tendonCurve(double strain, double& slope) const {
    if (strain > toeStrain_) {
        slope = linearSlope_;
        return linearSlope_ * (strain - toeStrain_) + 0.33;
    }
    if (!(strain > 0.0)) return slope = 0.0;
    const double e = std::exp(toeRate_ * strain);
    slope = toeScale_ * toeRate_ * e;
    return toeScale_ * (e - 1.0);
}

double Thelen2003Muscle::activationRate(double excitation, double activation) const {
    // MuscleFirstOrderActivationDynamicModel::calcDerivative with the activation
    // floored; the excitation too: Thelen2003Muscle refuses a min_control below
    // minimum_activation, though the Manager does not clamp the control (with
    // u < amin OpenSim's state would drift below the floor and lag when u rises).
    // A state below the floor (a run started at a smaller excitation) rises to it.
    const double amin = dynamics_.minimumActivation;
    const double u = std::clamp(excitation, amin, 1.0), a = std::clamp(activation, amin, 1.0);
    const double scale = 0.5 + 1.5 * a;
    const double tau = u > activation ? dynamics_.activationTimeConstant * scale
                                      : dynamics_.deactivationTimeConstant / scale;
    return (u - std::min(activation, 1.0)) / tau;
}

MuscleDynamics Thelen2003Muscle::fiberDynamics(double lMT, double lM, double activation) const {
    // Thelen2003Muscle::calcMuscleLengthInfo, calcFiberVelocityInfo, calcMuscleDynamicsInfo.
    const double F0 = muscle_.maxIsometricForce;
    const double a = std::clamp(activation, dynamics_.minimumActivation, 1.0);
    const double l = std::max(lM, minimumFiberLength_);
    double sinAlpha = 0.0, cosAlpha = 1.0;
    if (pennated_) {
        sinAlpha = width_ / l;
        if (sinAlpha < sinMaximumPennation_) cosAlpha = std::sqrt(1.0 - sinAlpha * sinAlpha);
        else sinAlpha = sinMaximumPennation_, cosAlpha = cosMaximumPennation_;
    }
    const double x = l * cosAlpha;  // the fiber's projection on the tendon
    MuscleDynamics d;
    d.fiberLength = l;
    d.pennationAngle = std::atan2(sinAlpha, cosAlpha);
    d.tendonLength = lMT - x;
    double dft = 0.0, dfl = 0.0, dfp = 0.0;
    const double ft = tendonCurve(d.tendonLength * inverseTendonSlackLength_ - 1.0, dft);
    const double n = l * inverseOptimalFiberLength_;
    const double fl = activeCurve(n, dfl), fp = passiveCurve(n, dfp);
    const double afl = a * fl;
    const double fv = (ft / cosAlpha - fp) / afl;  // calcfv: the force-velocity multiplier the balance needs
    double dvdfv = 0.0;
    const double v = fiberVelocityOfForceVelocity(dynamics_, a, fv, dvdfv);
    d.tendonForce = ft * F0;
    d.passiveFiberForce = fp * F0;
    if (lM <= minimumFiberLength_ && v <= 0.0) return d;  // isFiberStateClamped: no fiber force, no motion
    d.fiberVelocity = v * maxVelocity_;
    d.activeFiberForce = afl * fv * F0;
    // d(dlM/dt)/dlM at fixed lMT and a: v = G(fv), fv = (ft/cos - fp) / (a fl), with
    // dlT/dlM = -1/cos(alpha) (fixed width: d(l cos)/dl = 1/cos) and
    // dcos/dl = w^2 / (x l^2). The tendon's ft' / (lTs cos^2) is the stiff term.
    if (lM > minimumFiberLength_) {
        const double dForce = -dft * inverseTendonSlackLength_ / (cosAlpha * cosAlpha) -
                              (pennated_ ? ft * width_ * width_ / (cosAlpha * cosAlpha * x * l * l) : 0.0) -
                              dfp * inverseOptimalFiberLength_;
        const double dfvdl = (dForce - fv * a * dfl * inverseOptimalFiberLength_) / afl;
        d.fiberVelocityPerFiberLength = maxVelocity_ * dvdfv * dfvdl;
    }
    return d;
}

MuscleDynamics Thelen2003Muscle::rigidTendonDynamics(double lMT, double vMT, double activation) const {
    // The tendon at its slack length; the fiber as MuscleFixedWidthPennationModel::
    // calcFiberLength places it, and as Thelen2003Muscle::
    // calcInextensibleTendonActiveFiberForce no fiber force at its floor.
    const double F0 = muscle_.maxIsometricForce, lTs = muscle_.tendonSlackLength;
    const double a = std::clamp(activation, dynamics_.minimumActivation, 1.0);
    const double x = lMT - lTs;
    MuscleDynamics d;
    d.tendonLength = lTs;
    const double l = x >= minimumFiberLengthAlongTendon_ ? std::sqrt(width_ * width_ + x * x) : minimumFiberLength_;
    if (!(l > minimumFiberLength_)) {  // slack: the fiber at its floor, no force
        d.fiberLength = minimumFiberLength_;
        d.pennationAngle = pennated_ ? dynamics_.maximumPennationAngle : 0.0;
        return d;
    }
    const double cosAlpha = pennated_ ? x / l : 1.0;
    d.fiberLength = l;
    d.pennationAngle = pennated_ ? std::atan2(width_, x) : 0.0;
    d.fiberVelocity = cosAlpha * vMT;  // calcFiberVelocity with a still tendon
    double dfl = 0.0, dfp = 0.0, dfv = 0.0;
    const double n = l * inverseOptimalFiberLength_;
    const double fl = activeCurve(n, dfl), fp = passiveCurve(n, dfp);
    const double fv = forceVelocityOfFiberVelocity(dynamics_, a, d.fiberVelocity / maxVelocity_, dfv);
    d.activeFiberForce = a * fl * fv * F0;
    d.passiveFiberForce = fp * F0;
    d.tendonForce = (d.activeFiberForce + d.passiveFiberForce) * cosAlpha;
    // dT/dvMT = F0 cos^2 a fl fv'(v) / (vmax l0): the fiber's damping along the path.
    d.tendonForcePerPathSpeed = F0 * cosAlpha * cosAlpha * a * fl * dfv / maxVelocity_;
    return d;
}

}  // namespace sinew::thelen2003
