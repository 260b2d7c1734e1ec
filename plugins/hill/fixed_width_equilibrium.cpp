#include "fixed_width_equilibrium.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sinew::hill {
namespace {

// Everything at fiber projection x = lM cos(alpha) >= 0 and tendon stretch u = lT - lTs.
MuscleEquilibrium stateAt(const HillMuscle& m, double x, double u, double a) {
    const double width = m.optimalFiberLength * std::sin(m.pennationAngle);
    MuscleEquilibrium e;
    e.fiberLength = std::hypot(x, width);
    e.normalizedFiberLength = e.fiberLength / m.optimalFiberLength;
    e.pennationAngle = std::atan2(width, x);
    e.tendonLength = m.tendonSlackLength + u;
    const double cosAlpha = e.fiberLength > 0 ? x / e.fiberLength : 1.0;
    // Curves cannot push.
    e.activeFiberForce = a * std::max(0.0, m.activeForceLength(e.normalizedFiberLength)) * m.maxIsometricForce;
    e.passiveFiberForce = std::max(0.0, m.passiveForceLength(e.normalizedFiberLength)) * m.maxIsometricForce;
    const double alongTendon = (e.activeFiberForce + e.passiveFiberForce) * cosAlpha;
    const double strain = u / m.tendonSlackLength;
    e.tendonForce = m.rigidTendon ? alongTendon
                                  : (strain > 0 ? std::max(0.0, m.tendonForceStrain(strain)) * m.maxIsometricForce : 0.0);
    e.residual = e.tendonForce - alongTendon;
    return e;
}

}  // namespace

MuscleEquilibrium solveEquilibrium(const HillMuscle& m, double lMT, double a) {
    if (!std::isfinite(lMT) || lMT < 0)
        throw std::invalid_argument("muscle '" + m.name + "': musculotendon length must be finite and >= 0, got " +
                                    std::to_string(lMT) + " m");
    if (!(a >= 0 && a <= 1))
        throw std::invalid_argument("muscle '" + m.name + "': activation must be in [0, 1], got " + std::to_string(a));
    const double span = lMT - m.tendonSlackLength;  // fiber projection with the tendon at slack length
    if (!(span > 0)) {
        // No tension: fibers perpendicular to the tendon at their width, the tendon the whole path.
        MuscleEquilibrium e = stateAt(m, 0.0, lMT - m.tendonSlackLength, a);
        e.residual = -(e.tendonForce - e.residual);
        e.tendonForce = 0.0;
        return e;
    }
    if (m.rigidTendon) return stateAt(m, span, 0.0, a);

    // Imbalance g(u) = tendon force - fiber force along the tendon, u in [0, span]:
    // <= 0 at u = 0 (slack tendon) and >= 0 at u = span for curves with no force at
    // zero fiber length, so a root is bracketed.
    const auto g = [&](double u) { return stateAt(m, span - u, u, a).residual; };
    const double l0 = m.optimalFiberLength;
    const double u0 = std::clamp(span - l0 * std::cos(m.pennationAngle), 0.0, span);
    double lo = u0, gLo = g(u0);
    if (gLo == 0) return stateAt(m, span - u0, u0, a);
    const double direction = gLo < 0 ? 1.0 : -1.0, end = direction > 0 ? span : 0.0;
    double step = 0.05 * l0;
    for (int k = 0; lo != end; ++k, step *= k >= 20 ? 2.0 : 1.0) {
        const double hi = direction > 0 ? std::min(lo + step, end) : std::max(lo - step, end);
        const double gHi = g(hi);
        if ((gHi > 0) == (gLo > 0) && gHi != 0) {
            lo = hi, gLo = gHi;
            continue;
        }
        // Bisection: slow but simple, and never leaves the bracket.
        double a0 = lo, b0 = hi, ga = gLo;
        while (std::fabs(b0 - a0) > 1e-14 * l0) {
            const double mid = 0.5 * (a0 + b0), gm = g(mid);
            if (gm == 0) return stateAt(m, span - mid, mid, a);
            if ((gm > 0) == (ga > 0)) a0 = mid, ga = gm;
            else b0 = mid;
        }
        const MuscleEquilibrium ea = stateAt(m, span - a0, a0, a), eb = stateAt(m, span - b0, b0, a);
        return std::fabs(ea.residual) <= std::fabs(eb.residual) ? ea : eb;
    }
    // No sign change (a fiber force at zero length above the tendon's): the end with the smaller imbalance.
    const MuscleEquilibrium e0 = stateAt(m, span - u0, u0, a), e1 = stateAt(m, span - end, end, a);
    return std::fabs(e1.residual) < std::fabs(e0.residual) ? e1 : e0;
}

}  // namespace sinew::hill
