// Forward dynamics of the millard2012 muscle model, as OpenSim's
// Millard2012EquilibriumMuscle computes it (OpenSim/Actuators/
// Millard2012EquilibriumMuscle.cpp: calcMuscleLengthInfo,
// calcFiberVelocityInfo, calcMuscleDynamicsInfo, isFiberStateClamped;
// MuscleFirstOrderActivationDynamicModel.cpp; MuscleFixedWidthPennationModel.cpp).
// Millard, Uchida, Seth, Delp (2013), J Biomech Eng 135(2):021005.
//
// Activation: da/dt = (u - a) / tau with tau = tau_act (0.5 + 1.5 a) when u > a
// and tau_deact / (0.5 + 1.5 a) otherwise, a and u within [minimum_activation, 1].
//
// Compliant tendon, the fiber length lM the state. The tendon carries
// F0 ft(lT / lTs), lT = lMT - lM cos(alpha), and the fiber must carry the same
// along the tendon:
//     ft / cos(alpha) = a fl(lM/l0) fv(v) + fp(lM/l0) + beta v,   v = vM / (vmax l0).
// - damped model (beta = fiber_damping >= 0.001; Millard 2013 eq. 8): the right
//   side rises strictly with v (fv' >= 0, beta > 0), one root, found by Newton's
//   method (kept in a bracket) from the inverse curve's estimate, as OpenSim's
//   calcDampedNormFiberVelocity does;
// - classic model (beta = 0; eq. 6): fv = (ft / cos(alpha) - fp) / (a fl), then
//   v = fv^-1 of it through ForceVelocityInverseCurve. Singular at a fl = 0:
//   OpenSim's floors a >= 0.01 and fl >= 0.1 (asOpenSimFinalizes) keep it away.
// At the minimum fiber length a shortening fiber is held (velocity 0, no fiber
// force; the tendon keeps its force), OpenSim's clamped state.
//
// Rigid tendon: lM from lMT - lTs along the tendon, vM = cos(alpha) dlMT/dt, and
// the tendon force F0 (a fl fv + fp + beta v) cos(alpha), never negative (the
// damping saturates, as OpenSim).
#include <algorithm>
#include <cmath>
#include <limits>

#include "millard2012_muscle.h"

namespace sinew::millard2012 {
namespace {

// SimTK::SignificantReal (eps^(7/8)): OpenSim's "buckling" threshold for a rigid tendon.
const double kSignificantReal = std::pow(std::numeric_limits<double>::epsilon(), 0.875);

// The damped balance g(v) = afl fv(v) + beta v - target = 0 (target = ft / cos
// - fp), increasing in v. Its root lies in [lo, hi]: fv >= 0 gives g(hi) >= 0
// at hi = target / beta, fv <= fv(1) (the damped curve is flat beyond +-vmax)
// gives g(lo) <= 0 at lo = (target - afl fv(1)) / beta. Newton from the
// inverse curve's estimate, kept in the bracket (bisection otherwise).
struct DampedRoot {
    double v, fv, slope;
};
DampedRoot solveDamped(const QuinticBezierCurve& fvCurve, const QuinticBezierCurve& inverse, double afl, double beta,
                       double target) {
    double hi = target / beta;
    double lo = (target - afl * fvCurve.value(fvCurve.maxX())) / beta;
    if (lo > hi) std::swap(lo, hi);  // afl = 0: one point
    // OpenSim's start (calcDampedNormFiberVelocity): the undamped fv with a
    // and fl floored at 0.01 through the inverse curve, v0 = fv^-1(target /
    // afl). Here also with the damping, along the inverse's tangent there
    // (fv ~ target / afl + (v - v0) / s, s = dv/dfv): v = v0 afl / (afl + beta s).
    double s = 0.0;
    const double afl0 = std::max(afl, 1e-4);
    const double v0 = inverse.value(target / afl0, s);
    double v = std::clamp(v0 * afl0 / (afl0 + beta * s), lo, hi);
    const double tolerance = 1e-13 * (1.0 + std::fabs(target));
    DampedRoot r{v, 0.0, 0.0};
    for (int i = 0; i < 100; ++i) {
        r.fv = fvCurve.value(v, r.slope);
        const double g = afl * r.fv + beta * v - target;
        r.v = v;
        if (std::fabs(g) <= tolerance) return r;
        if (g < 0) lo = v;
        else hi = v;
        const double step = g / (afl * r.slope + beta);
        double next = v - step;
        if (!(next > lo && next < hi)) {
            next = 0.5 * (lo + hi);
        } else if (std::fabs(step) <= 1e-7) {
            // Quadratic convergence: the balance at `next` is off by about
            // fv'' step^2 ~ 1e-14, so `next` is final, with fv carried along
            // the tangent (which balances it exactly; the curve's own fv
            // there differs by that 1e-14).
            r.v = next;
            r.fv -= r.slope * step;
            return r;
        }
        if (hi - lo <= 1e-15 * (1.0 + std::fabs(v))) break;
        v = next;
    }
    r.v = v;
    r.fv = fvCurve.value(v, r.slope);
    return r;
}

}  // namespace

double Millard2012Muscle::clampActivation(double a) const { return std::clamp(a, minimumActivation_, 1.0); }

double Millard2012Muscle::activationRate(double excitation, double activation) const {
    // MuscleFirstOrderActivationDynamicModel::calcDerivative. OpenSim requires
    // min_control >= minimum_activation, so its excitations are never below the
    // floor: here they are raised to it. The rate is taken on the state itself,
    // so that a state below the floor (a start at excitation 0) rises to it;
    // within [floor, 1] this is OpenSim's rate exactly.
    const double a = clampActivation(activation);
    const double u = std::clamp(excitation, minimumActivation_, 1.0);
    const double tau = u > a ? activationTime_ * (0.5 + 1.5 * a) : deactivationTime_ / (0.5 + 1.5 * a);
    return (u - activation) / tau;
}

Millard2012Muscle::Geometry Millard2012Muscle::geometryAt(double lMT, double lM) const {
    Geometry g;
    g.fiberLength = std::max(lM, minimumFiberLength_);  // OpenSim's clampFiberLength
    g.pennation = pennationAngle(g.fiberLength);
    g.cosPennation = pennated_ ? std::cos(g.pennation) : 1.0;
    g.tendonLength = lMT - g.fiberLength * g.cosPennation;
    return g;
}

MuscleDynamics Millard2012Muscle::fiberDynamics(double lMT, double lM, double activation) const {
    const double a = clampActivation(activation);
    const double F0 = maxIsometricForce_;
    const Geometry geo = geometryAt(lMT, lM);
    const double l = geo.fiberLength, cosAlpha = geo.cosPennation;
    MuscleDynamics d;
    d.fiberLength = l;
    d.pennationAngle = geo.pennation;
    d.tendonLength = geo.tendonLength;
    const double n = l * inverseOptimalFiberLength_;
    double dfl = 0.0, dfp = 0.0, dft = 0.0;
    const double fl = curves_.active->value(n, dfl);
    const double fp = curves_.passive->value(n, dfp);
    const double ft = curves_.tendon->value(geo.tendonLength * inverseTendonSlackLength_, dft);
    d.tendonForce = ft * F0;
    const double afl = a * fl;
    const double target = ft / cosAlpha - fp;  // a fl fv + beta v must make this
    double v = 0.0, fv = 0.0, dvdh = 0.0;      // dvdh = 1 / (d(a fl fv + beta v)/dv)
    if (damping_ > 0) {
        const DampedRoot r = solveDamped(*curves_.forceVelocity, *curves_.forceVelocityInverse, afl, damping_, target);
        v = r.v, fv = r.fv;
        dvdh = 1.0 / (afl * r.slope + damping_);
    } else {
        // calcUndampedFiberForceVelocityMultiplier, then the inverse curve.
        fv = target / afl;
        double dvdfv = 0.0;
        v = curves_.forceVelocityInverse->value(fv, dvdfv);
        dvdh = dvdfv / afl;
    }
    // isFiberStateClamped: at (or below) the shortest length a shortening fiber is held.
    if (lM <= minimumFiberLength_ && v <= 0) return d;
    d.fiberVelocity = v * maxVelocity_;
    d.activeFiberForce = afl * fv * F0;
    d.passiveFiberForce = (fp + damping_ * v) * F0;
    // The fiber state's decay rate, by implicit differentiation of the balance
    // h(v, lM) = a fl fv(v) + fp + beta v - ft / cos(alpha) = 0 at fixed lMT:
    // dv/dlM = -(dh/dlM) / (dh/dv). With x = lM cos(alpha) = sqrt(lM^2 - w^2):
    // dlT/dlM = -1 / cos(alpha) and d(1 / cos(alpha))/dlM = -w^2 / x^3.
    double dhdl = (a * dfl * fv + dfp) * inverseOptimalFiberLength_ +
                  dft * inverseTendonSlackLength_ / (cosAlpha * cosAlpha);
    if (pennated_ && l > minimumFiberLength_ && width_ < sinMaximumPennation_ * l) {
        const double x = l * cosAlpha;
        dhdl += ft * width_ * width_ / (x * x * x);
    }
    d.fiberVelocityPerFiberLength = -maxVelocity_ * dhdl * dvdh;
    return d;
}

MuscleDynamics Millard2012Muscle::rigidTendonDynamics(double lMT, double vMT, double activation) const {
    const double a = clampActivation(activation);
    const double F0 = maxIsometricForce_;
    MuscleDynamics d;
    // MuscleFixedWidthPennationModel::calcFiberLength(lMT, lTs), then clampFiberLength.
    const double along = lMT - tendonSlackLength_;
    const double lM = along >= minimumFiberLengthAlongTendon_ ? std::sqrt(width_ * width_ + along * along)
                                                              : minimumFiberLength_;
    const Geometry geo = geometryAt(lMT, lM);
    const double l = geo.fiberLength, cosAlpha = geo.cosPennation;
    d.fiberLength = l;
    d.pennationAngle = geo.pennation;
    d.tendonLength = geo.tendonLength;
    // A tendon shorter than its slack length buckles: no fiber velocity.
    const bool buckled = geo.tendonLength < tendonSlackLength_ - kSignificantReal;
    const double vM = buckled ? 0.0 : cosAlpha * vMT;
    if (l <= minimumFiberLength_ && vM <= 0) return d;  // held at the minimum length: no force
    d.fiberVelocity = vM;
    const double v = vM / maxVelocity_;
    double dfv = 0.0;
    const double fv = buckled ? 1.0 : curves_.forceVelocity->value(v, dfv);
    if (buckled) dfv = 0.0;
    const double n = l * inverseOptimalFiberLength_;
    const double fl = curves_.active->value(n), fp = curves_.passive->value(n);
    d.activeFiberForce = a * fl * fv * F0;
    const double fiber = d.activeFiberForce + (fp + damping_ * v) * F0;
    // The fiber only pulls: the damping saturates at what cancels the rest.
    d.passiveFiberForce = std::max(fiber, 0.0) - d.activeFiberForce;
    d.tendonForce = std::max(fiber, 0.0) * cosAlpha;
    // The muscle's damping: T = F0 (a fl fv(v) + fp + beta v) cos(alpha) with
    // v = cos(alpha) vMT / (vmax l0), so dT/dvMT = F0 cos^2(alpha) (a fl fv' + beta) / (vmax l0).
    if (fiber > 0 && !buckled)
        d.tendonForcePerPathSpeed = F0 * cosAlpha * cosAlpha * (a * fl * dfv + damping_) / maxVelocity_;
    return d;
}

}  // namespace sinew::millard2012
