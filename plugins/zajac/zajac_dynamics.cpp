// Forward dynamics of the Zajac musculotendon: activation and fiber velocity.
//
// Activation (first order, separate time constants; Winters 1995, Zajac 1989
// sec. "Activation dynamics"): da/dt = (u - a) / tau, tau = tau_act when u > a,
// tau_deact otherwise. A step in u from a0 gives a = u + (a0 - u) exp(-t / tau).
//
// Fiber velocity (compliant tendon). The fiber length lM is the state. At path
// length lMT the tendon carries FT = F0 ft((lMT - lM cos(alpha) - lTs) / lTs), and
// the fiber must carry the same along the tendon:
//     FT = F0 (a fl(lM/l0) fv(v) + fp(lM/l0) + beta v) cos(alpha),   v = vM / (vmax l0).
// Without the damping term beta v this is singular wherever a fl = 0 (no
// activation, or a fiber off its active curve): fv could not be inverted. With
// it the left side rises strictly with v, so there is exactly one v for any
// FT: Millard et al. (2013, J Biomech Eng 135:021005), "damped equilibrium"
// model, beta = 0.1 by default (parameter fiber_damping). The pennation limit
// keeps cos(alpha) >= 0.1: the fiber may not shorten below minimumFiberLength(),
// where its velocity is held >= 0 (Millard's minimum fiber length).
#include <algorithm>
#include <cmath>

#include "zajac_muscle.h"

namespace sinew::zajac {

double ZajacMuscle::activationRate(double excitation, double activation) const {
    const double u = std::clamp(excitation, 0.0, 1.0);
    return (u - activation) / (u > activation ? activationTime_ : deactivationTime_);
}

double ZajacMuscle::balancingVelocity(double afl, double target) const {
    // h(v) = afl fv(v) + beta v is increasing (fv >= 0 non-decreasing), and
    // h(v) >= beta v, so v <= target / beta. Expand below until h <= target,
    // then Newton steps kept inside the bracket, bisection otherwise.
    int hint = -1;
    const auto h = [&](double v, double& slope) {
        double dfv = 0.0;
        double fv = forceVelocity_.value(v, hint, dfv);
        if (!(fv > 0)) fv = dfv = 0.0;
        slope = afl * dfv + damping_;
        return afl * fv + damping_ * v - target;
    };
    double hi = target / damping_, slope = 0.0;
    if (h(hi, slope) <= 0) return hi;
    double lo = std::min(hi, 0.0) - 1.0, hl = h(lo, slope);
    for (int i = 0; hl > 0 && i < 60; ++i) hl = h(lo = hi - 2.0 * (hi - lo), slope);
    double v = std::clamp(0.0, lo, hi);
    for (int iteration = 0; iteration < 60; ++iteration) {
        const double r = h(v, slope);
        if (std::fabs(r) <= 1e-13 * (1.0 + std::fabs(target))) return v;
        if (r > 0) hi = v;
        else lo = v;
        double next = v - r / slope;
        if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
        if (std::fabs(next - v) <= 1e-15 * (1.0 + std::fabs(v))) return next;
        v = next;
    }
    return v;
}

MuscleDynamics ZajacMuscle::fiberDynamics(double lMT, double lM, double a) const {
    const double F0 = p_.maxIsometricForce;
    const double l = std::max(lM, minimumFiberLength_);
    const double x = std::sqrt(std::max(0.0, l * l - width_ * width_));  // projection on the tendon
    const double cosAlpha = x / l;
    MuscleDynamics d;
    d.fiberLength = l;
    d.pennationAngle = std::atan2(width_, x);
    d.tendonLength = lMT - x;
    int hint = -1;
    const double strain = (d.tendonLength - p_.tendonSlackLength) * inverseTendonSlackLength_;
    double dft = 0.0, dfl = 0.0, dfp = 0.0, dfv = 0.0;
    double ft = strain > 0 ? tendon_.value(strain, hint, dft) : 0.0;
    if (!(ft > 0)) ft = dft = 0.0;
    d.tendonForce = ft * F0;
    const double n = l * inverseOptimalFiberLength_;
    double fl = active_.value(n, hint = -1, dfl);
    if (!(fl > 0)) fl = dfl = 0.0;
    double fp = passive_.value(n, hint = -1, dfp);
    if (!(fp > 0)) fp = dfp = 0.0;
    double v = balancingVelocity(a * fl, ft / cosAlpha - fp);
    const bool held = lM <= minimumFiberLength_ && v < 0;
    if (held) v = 0.0;
    d.fiberVelocity = v * maxVelocity_;
    double fv = forceVelocity_.value(v, hint = -1, dfv);
    if (!(fv > 0)) fv = dfv = 0.0;
    d.activeFiberForce = a * fl * fv * F0;
    d.passiveFiberForce = (fp + damping_ * v) * F0;
    // The fiber state's decay rate, by implicit differentiation of the balance
    // h(v, lM) = a fl fv(v) + beta v + fp - ft / cos(alpha) = 0 at fixed lMT:
    // dv/dlM = -(dh/dlM) / (dh/dv), with dstrain/dlM = -1 / (cos(alpha) lTs)
    // (dx/dlM = 1/cos(alpha)) and dcos(alpha)/dlM = w^2 / (x lM^2). The tendon
    // term ft' / (cos^2(alpha) lTs) over the damping a fl fv' + beta is the stiff
    // one: a short, stiff tendon against a weakly damped fiber.
    if (!held && x > 0) {
        const double dhdv = a * fl * dfv + damping_;
        const double dhdl = (a * dfl * fv + dfp) * inverseOptimalFiberLength_ +
                            dft * inverseTendonSlackLength_ / (cosAlpha * cosAlpha) +
                            ft * width_ * width_ / (cosAlpha * cosAlpha * x * l * l);
        d.fiberVelocityPerFiberLength = -maxVelocity_ * dhdl / dhdv;
    }
    return d;
}

MuscleDynamics ZajacMuscle::rigidTendonDynamics(double lMT, double vMT, double a) const {
    // lT = lTs: the fiber projection is the rest of the path, x = lMT - lTs, and
    // lM = sqrt(x^2 + w^2) gives dlM/dt = cos(alpha) dlMT/dt.
    const double F0 = p_.maxIsometricForce;
    MuscleDynamics d;
    d.tendonLength = p_.tendonSlackLength;
    const double x = lMT - p_.tendonSlackLength;
    if (!(x > 0)) {  // slack: no force, fibers perpendicular (as equilibrium())
        d.fiberLength = width_;
        d.pennationAngle = width_ > 0 ? M_PI / 2 : 0.0;
        d.tendonLength = lMT;
        return d;
    }
    const double l = std::sqrt(x * x + width_ * width_);
    const double cosAlpha = x / l;
    d.fiberLength = l;
    d.pennationAngle = std::atan2(width_, x);
    d.fiberVelocity = cosAlpha * vMT;
    const double v = d.fiberVelocity / maxVelocity_;
    int hint = -1;
    const double n = l * inverseOptimalFiberLength_;
    const double fl = std::max(0.0, active_.value(n, hint));
    const double fp = std::max(0.0, passive_.value(n, hint = -1));
    double dfv = 0.0;
    double fv = forceVelocity_.value(v, hint = -1, dfv);
    if (!(fv > 0)) fv = dfv = 0.0;
    d.activeFiberForce = a * fl * fv * F0;
    d.passiveFiberForce = (fp + damping_ * v) * F0;
    // A tendon cannot push: a fast-shortening damped fiber gives no force, not a negative one.
    const double T = (d.activeFiberForce + d.passiveFiberForce) * cosAlpha;
    d.tendonForce = std::max(0.0, T);
    // The muscle's damping: T = F0 (a fl fv(v) + fp + beta v) cos(alpha) with
    // v = cos(alpha) vMT / (vmax l0), so dT/dvMT = F0 cos^2(alpha) (a fl fv' + beta) / (vmax l0).
    if (T > 0) d.tendonForcePerPathSpeed = F0 * cosAlpha * cosAlpha * (a * fl * dfv + damping_) / maxVelocity_;
    return d;
}

}  // namespace sinew::zajac
