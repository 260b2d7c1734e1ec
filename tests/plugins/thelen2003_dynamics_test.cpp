// Forward dynamics of the thelen2003 muscle model against OpenSim's equations
// written out again here, independently of plugins/thelen2003 (from
// Thelen2003Muscle.cpp: calcdlceN in its un-normalized form with the
// (0.25 + 0.75 a) scaling and its linear extensions, calcfse/calcfal/calcfpe;
// MuscleFirstOrderActivationDynamicModel::calcDerivative;
// MuscleFixedWidthPennationModel's constant height and fiber floor):
// - a muscle lifting a mass over a pulley, simulated with Sinew's simulate(),
//   follows the same scalar ODE integrated here with RK4 (compliant and rigid tendon);
// - a step in excitation gives the activation of the closed forms of
//   da/dt = (u - a) / (tau_act (0.5 + 1.5 a)) (rising, implicit in a) and
//   da/dt = (u - a) (0.5 + 1.5 a) / tau_deact (falling, a logistic);
// - the fiber velocity fiberDynamics returns, put back into the force-velocity
//   relation, balances the tendon force to 1e-8 relative, in every piece of it;
// - the rigid-tendon form: fiber on the path, fv inverted by bisection here,
//   the damping dT/dvMT against finite differences;
// - a fiber in static equilibrium (the model's equilibrium()) starts at rest.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>

#include "math/scalar_function.h"
#include "plugin/registry.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "spec/model_error.h"
#include "support/plugins.h"
#include "support/pulley.h"
#include "thelen2003_muscle.h"

namespace sinew::test {
namespace {

// ---------------------------------------------------------------------------
// OpenSim's Thelen2003Muscle equations, written out for this test.

struct Thelen {
    double F0 = 400, l0 = 0.1, lTs = 0.2, alpha0 = 0.15, vmax = 10;
    double e0T = 0.04, e0M = 0.6, gamma = 0.45, kPE = 5.0;
    double Af = 0.25, Flen = 1.4, threshold = 0.95;
    double tauAct = 0.015, tauDeact = 0.05, amin = 0.01, maxPennation = std::acos(0.1);

    double height() const { return l0 * std::sin(alpha0); }
    double minimumFiberLength() const { return height() / std::sin(maxPennation); }
    double fal(double n) const { return std::exp(-(n - 1) * (n - 1) / gamma); }
    double fpe(double n) const { return n > 1 ? (std::exp(kPE * (n - 1) / e0M) - 1) / (std::exp(kPE) - 1) : 0.0; }
    double fse(double strain) const {
        const double E = std::exp(3.0), eToe = 99 * e0T * E / (166 * E - 67), kLin = 0.67 / (e0T - eToe);
        if (strain > eToe) return kLin * (strain - eToe) + 0.33;
        if (strain > 0) return 0.33 / (E - 1) * (std::exp(3 * strain / eToe) - 1);
        return 0.0;
    }
    // calcdlceN(a, fal, Fm) with Fm = a fl fv: the normalized fiber velocity.
    double dlceN(double a, double afl, double Fm) const {
        const double scale = 0.25 + 0.75 * a, top = threshold * Flen * afl;
        const auto curve = [&](double F, double& dvdF) {
            double b, db;
            if (F <= afl) b = afl + F / Af, db = 1 / Af;
            else b = (2 + 2 / Af) * (afl * Flen - F) / (Flen - 1), db = -(2 + 2 / Af) / (Flen - 1);
            dvdF = scale / b - scale * (F - afl) / (b * b) * db;
            return scale * (F - afl) / b;
        };
        double slope = 0;
        if (Fm > 0 && Fm < top) return curve(Fm, slope);
        const double F0m = Fm <= 0 ? 0.0 : top;
        const double v0 = curve(F0m, slope);
        return v0 + slope * (Fm - F0m);
    }
    // fv at normalized velocity v, by bisection on dlceN (increasing in Fm), not below 0.
    double fvOf(double a, double fl, double v) const {
        const double afl = a * fl;
        double lo = -10 * afl, hi = 10 * afl;
        for (int i = 0; i < 200; ++i) {
            const double mid = 0.5 * (lo + hi);
            (dlceN(a, afl, mid) > v ? hi : lo) = mid;
        }
        return std::max(0.0, 0.5 * (lo + hi) / afl);
    }
    double activationRate(double u, double a) const {
        u = std::clamp(u, amin, 1.0);
        const double ac = std::clamp(a, amin, 1.0);
        const double tau = u > a ? tauAct * (0.5 + 1.5 * ac) : tauDeact / (0.5 + 1.5 * ac);
        return (u - a) / tau;
    }
    double cosPennation(double lM) const {
        const double s = height() / lM;
        return std::sqrt(1 - s * s);
    }
    // Compliant tendon: tendon force (N) and dlM/dt (m/s) at path length lMT, fiber length lM.
    std::pair<double, double> compliant(double lMT, double lM, double a) const {
        a = std::clamp(a, amin, 1.0);
        lM = std::max(lM, minimumFiberLength());
        const double c = cosPennation(lM), ft = fse((lMT - lM * c) / lTs - 1), n = lM / l0;
        const double v = dlceN(a, a * fal(n), ft / c - fpe(n));
        return {F0 * ft, v * vmax * l0};
    }
    // Rigid tendon: tendon force (N) at path length lMT and lengthening speed vMT.
    double rigid(double lMT, double vMT, double a) const {
        a = std::clamp(a, amin, 1.0);
        const double x = lMT - lTs, lM = std::hypot(x, height()), c = x / lM, n = lM / l0;
        return F0 * (a * fal(n) * fvOf(a, fal(n), c * vMT / (vmax * l0)) + fpe(n)) * c;
    }
};

MuscleSpec thelenSpec(const Thelen& t, bool rigidTendon) {
    MuscleSpec m;
    m.name = "lifter";
    m.model = "thelen2003";
    m.rigidTendon = rigidTendon;
    m.parameters = {{"max_isometric_force", t.F0},
                    {"optimal_fiber_length", t.l0},
                    {"tendon_slack_length", t.lTs},
                    {"pennation_angle", t.alpha0},
                    {"max_contraction_velocity", t.vmax},
                    {"fmax_tendon_strain", t.e0T},
                    {"af", t.Af},
                    {"flen", t.Flen},
                    {"activation_time_constant", t.tauAct},
                    {"deactivation_time_constant", t.tauDeact}};
    return m;
}

// ---------------------------------------------------------------------------
// 1. A muscle lifting a mass over a pulley: a slider under gravity, the path
// from a ground point over a ground "pulley" point straight down to the load,
// lMT = 0.1 + (1 - y), dlMT/dt = -dy/dt.

constexpr double kLoadMass = 12.0;  // kg
constexpr double kY0 = 0.815;

// The shared pulley model (tests/support/pulley.h) with the test's Thelen muscle.
ModelSpec thelenPulley(const Thelen& t, bool rigidTendon) {
    loadBuildPlugins();
    return pulleyModel(thelenSpec(t, rigidTendon), kLoadMass, kY0);
}

// x = (y, dy/dt, a, lM): m y'' = T - m g, the activation ODE, dlM/dt from calcdlceN.
using State = std::array<double, 4>;

struct PulleyOde {
    const Thelen& t;
    const ScalarFunction& u;
    bool rigid;
    std::pair<double, double> muscle(const State& x) const {
        if (rigid) return {t.rigid(pulleyLength(x[0]), -x[1], x[2]), 0.0};
        return t.compliant(pulleyLength(x[0]), x[3], x[2]);
    }
    State rate(double time, const State& x) const {
        const auto [T, fiberVelocity] = muscle(x);
        return {x[1], T / kLoadMass - 9.80665, t.activationRate(std::clamp(u.value(time), 0.0, 1.0), x[2]),
                fiberVelocity};
    }
    State step(double time, const State& x, double h) const {
        return rk4Step<4>([this](double tt, const State& xx) { return rate(tt, xx); }, time, x, h);
    }
};

// The compliant fiber's isometric equilibrium for the ODE's start, by bisection
// on ft = (a fl + fp) cos(alpha) (fv = 1), from the fiber floor to the path.
double equilibriumFiberLength(const Thelen& t, double lMT, double a) {
    double lo = t.l0 * 0.5, hi = std::hypot(lMT - t.lTs, t.height());
    for (int i = 0; i < 200; ++i) {
        const double lM = 0.5 * (lo + hi), c = t.cosPennation(lM), n = lM / t.l0;
        (t.fse((lMT - lM * c) / t.lTs - 1) - (a * t.fal(n) + t.fpe(n)) * c > 0 ? lo : hi) = lM;
    }
    return 0.5 * (lo + hi);
}

void liftAgainstTheOde(bool rigid, IntegratorKind integrator) {
    const Thelen t;
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 0.5;
    o.accuracy = integrator == IntegratorKind::Rosenbrock ? 1e-8 : 1e-10;
    const auto u = parseExcitation("sin:0.4:0.3:3");
    o.excitations["lifter"] = u;
    const SimulationResult r = simulate(thelenPulley(t, rigid), o);
    ASSERT_TRUE(r.completed) << r.failure;

    const PulleyOde ode{t, *u, rigid};
    const double a0 = u->value(0);
    State x{kY0, 0.0, a0, rigid ? 0.0 : equilibriumFiberLength(t, pulleyLength(kY0), a0)};
    const double h = 1e-5;
    double worstY = 0, worstV = 0, worstA = 0, worstT = 0, worstFiber = 0, worstFiberVelocity = 0, yMin = 1, yMax = 0;
    long k = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        const double time = cell(r.states, row, "time");
        for (; k * h < time - 1e-12; ++k) x = ode.step(k * h, x, h);
        ASSERT_NEAR(k * h, time, 1e-9);
        worstY = std::max(worstY, std::abs(cell(r.states, row, "height") - x[0]));
        worstV = std::max(worstV, std::abs(cell(r.states, row, "height_u") - x[1]));
        worstA = std::max(worstA, std::abs(cell(r.states, row, "lifter.activation") - x[2]));
        const auto [T, fiberVelocity] = ode.muscle(x);
        worstT = std::max(worstT, std::abs(cell(r.muscles, row, "lifter.tendon_force") - T));
        if (!rigid) {
            worstFiber = std::max(worstFiber, std::abs(cell(r.states, row, "lifter.fiber_length") - x[3]));
            worstFiberVelocity =
                std::max(worstFiberVelocity, std::abs(cell(r.muscles, row, "lifter.fiber_velocity") - fiberVelocity));
        }
        yMin = std::min(yMin, x[0]);
        yMax = std::max(yMax, x[0]);
    }
    std::printf("thelen2003 pulley, %s tendon, %s: |y - y_ode| <= %.3g m, |v - v_ode| <= %.3g m/s, |a - a_ode| <= "
                "%.3g, |lM - lM_ode| <= %.3g m, |vM - vM_ode| <= %.3g m/s, |T - T_ode| <= %.3g N; y in [%.4f, %.4f] "
                "m, %d steps\n",
                rigid ? "rigid" : "compliant", integrator == IntegratorKind::Rosenbrock ? "rosenbrock" : "rk-merson",
                worstY, worstV, worstA, worstFiber, worstFiberVelocity, worstT, yMin, yMax, r.steps);
    EXPECT_LT(worstY, 1e-6);
    EXPECT_LT(worstV, 1e-5);
    EXPECT_LT(worstA, 1e-6);
    EXPECT_LT(worstFiber, 1e-6);
    // ROS2 (order 2) runs at 1e-8: its 4e-7 m of fiber length become, through
    // the fiber's own rate d(dlM/dt)/dlM (some -60/s here), about 2e-5 m/s.
    EXPECT_LT(worstFiberVelocity, integrator == IntegratorKind::Rosenbrock ? 5e-5 : 1e-5);
    // The tension follows the fiber length through the tendon's stiffness
    // F0 ft' / lTs (about 86 kN/m): 1e-6 m of fiber is 0.09 N.
    EXPECT_LT(worstT, rigid ? 1e-4 : 0.1 * (integrator == IntegratorKind::Rosenbrock ? 1.0 : 1e-3));
    EXPECT_GT(yMax - yMin, 0.01);  // the load did move
}

TEST(thelen2003Dynamics, CompliantMuscleLiftingAMassFollowsTheScalarOde) {
    liftAgainstTheOde(false, IntegratorKind::RungeKuttaMerson);
}
TEST(thelen2003Dynamics, RigidTendonMuscleLiftingAMassFollowsTheScalarOde) {
    liftAgainstTheOde(true, IntegratorKind::RungeKuttaMerson);
}
TEST(thelen2003Dynamics, CompliantMuscleLiftingAMassFollowsTheScalarOdeWithRosenbrock) {
    liftAgainstTheOde(false, IntegratorKind::Rosenbrock);
}
TEST(thelen2003Dynamics, RigidTendonMuscleLiftingAMassFollowsTheScalarOdeWithRosenbrock) {
    liftAgainstTheOde(true, IntegratorKind::Rosenbrock);
}

// ---------------------------------------------------------------------------
// 2. Activation after a step in excitation, with the load held still.

// Rising (u > a): dt = tau_act (0.5 + 1.5 a) / (u - a) da integrates to
// t = tau_act [1.5 (a0 - a) + (0.5 + 1.5 u) ln((u - a0) / (u - a))], increasing in a.
double risingActivation(const Thelen& t, double a0, double u, double time) {
    double lo = a0, hi = u;
    for (int i = 0; i < 200; ++i) {
        const double a = 0.5 * (lo + hi);
        const double at = t.tauAct * (1.5 * (a0 - a) + (0.5 + 1.5 * u) * std::log((u - a0) / (u - a)));
        (at < time ? lo : hi) = a;
    }
    return 0.5 * (lo + hi);
}

// Falling (u < a): R = (0.5 + 1.5 a) / (a - u) grows as exp((0.5 + 1.5 u) t / tau_deact),
// so a = (0.5 + R u) / (R - 1.5).
double fallingActivation(const Thelen& t, double a0, double u, double time) {
    const double R = (0.5 + 1.5 * a0) / (a0 - u) * std::exp((0.5 + 1.5 * u) * time / t.tauDeact);
    return (0.5 + R * u) / (R - 1.5);
}

double activationError(const std::string& excitation, double u0, double u1, double at, IntegratorKind integrator) {
    const Thelen t;
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 0.25;
    o.reportInterval = 0.005;
    o.accuracy = 1e-8;
    o.excitations["lifter"] = parseExcitation(excitation);
    o.prescribed["height"] = makeConstant(kY0);
    const SimulationResult r = simulate(thelenPulley(t, false), o);
    EXPECT_TRUE(r.completed) << r.failure;
    double worst = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        const double time = cell(r.states, row, "time");
        const double expected = time < at ? u0
                                : u1 > u0 ? risingActivation(t, u0, u1, time - at)
                                          : fallingActivation(t, u0, u1, time - at);
        worst = std::max(worst, std::abs(cell(r.states, row, "lifter.activation") - expected));
    }
    return worst;
}

TEST(thelen2003Dynamics, ActivationFollowsTheClosedFormStepResponse) {
    for (const IntegratorKind integrator : {IntegratorKind::RungeKuttaMerson, IntegratorKind::Rosenbrock}) {
        const double up = activationError("step:0.2:1.0@0.02", 0.2, 1.0, 0.02, integrator);
        const double down = activationError("step:0.9:0.1@0.03", 0.9, 0.1, 0.03, integrator);
        std::printf("thelen2003 activation, %s: |a - a_exact| <= %.3g (rising), %.3g (falling)\n",
                    integrator == IntegratorKind::Rosenbrock ? "rosenbrock" : "rk-merson", up, down);
        EXPECT_LT(up, 1e-6);
        EXPECT_LT(down, 1e-6);
    }
}

TEST(thelen2003Dynamics, ActivationRateIsOpenSimsWithItsFloor) {
    const Thelen t;
    const thelen2003::Thelen2003Muscle m(thelenSpec(t, false), false);
    for (double a : {0.01, 0.05, 0.3, 0.7, 1.0})
        for (double u : {0.0, 0.01, 0.2, 0.5, 1.0}) EXPECT_NEAR(m.activationRate(u, a), t.activationRate(u, a), 1e-12);
    // At the floor with no excitation: still (OpenSim's min_control is minimum_activation).
    EXPECT_EQ(m.activationRate(0.0, 0.01), 0.0);
    EXPECT_GT(m.activationRate(0.0, 0.0), 0.0);  // a state below the floor rises to it
}

// ---------------------------------------------------------------------------
// 3. The fiber velocity balances the tendon, through the force-velocity relation.

TEST(thelen2003Dynamics, FiberVelocityBalancesTendonForceInEveryPiece) {
    const Thelen t;
    for (const double alpha0 : {0.0, 0.15, 0.5}) {
        Thelen ta = t;
        ta.alpha0 = alpha0;
        MuscleSpec spec = thelenSpec(ta, false);
        const thelen2003::Thelen2003Muscle m(spec, false);
        const thelen2003::DynamicsProperties& p = m.dynamicsProperties();
        int concentric = 0, eccentric = 0, extended = 0, pieces = 0;
        double worst = 0, worstSlope = 0;
        // Fibers about their isometric equilibrium (fv = 1) out to the linear
        // extensions on both sides.
        const double E = std::exp(3.0), eToe = 99 * ta.e0T * E / (166 * E - 67), top = p.fvLinearExtrapThreshold * p.flen;
        for (double a : {0.01, 0.2, 0.6, 1.0})
            for (double lMT = 0.27; lMT <= 0.36; lMT += 0.01)
                for (double delta : {-0.3, -0.1, -0.03, -0.01, -0.003, -0.001, 0.001, 0.003, 0.01, 0.03, 0.1, 0.3}) {
                    const double lM = m.equilibrium(lMT, a).fiberLength * (1 + delta);
                    const MuscleDynamics d = m.fiberDynamics(lMT, lM, a);
                    if (d.fiberVelocity == 0.0) continue;
                    const double n = lM / ta.l0, c = std::cos(d.pennationAngle), fl = ta.fal(n);
                    const double strain = (lMT - lM * c) / ta.lTs - 1;
                    const double v = d.fiberVelocity / (ta.vmax * ta.l0);
                    EXPECT_NEAR(v, ta.dlceN(a, a * fl, ta.fse(strain) / c - ta.fpe(n)), 1e-12 * (1 + std::abs(v)));
                    // fv from the velocity (the closed-form inverse), back into the balance.
                    double slope = 0;
                    const double fv = thelen2003::forceVelocityOfFiberVelocity(p, a, v, slope);
                    const double balance = ta.F0 * (a * fl * fv + ta.fpe(n)) * c;
                    if (fv > 0) {  // beyond the concentric asymptote fv is held at 0: no balance to check
                        worst = std::max(worst, std::abs(balance - d.tendonForce) / std::max(1.0, d.tendonForce));
                        ++pieces;
                    }
                    EXPECT_NEAR((d.activeFiberForce + d.passiveFiberForce) * c, d.tendonForce,
                                1e-9 * (1 + d.tendonForce));
                    const double fvOf = (ta.fse(strain) / c - ta.fpe(n)) / (a * fl);
                    if (fvOf <= 0) ++extended;
                    else if (fvOf <= 1) ++concentric;
                    else if (fvOf < top) ++eccentric;
                    else ++extended;
                    // The decay rate against a central difference in lM, away from the
                    // kinks (tendon slack and toe end, fv = 0, 1 and the threshold).
                    const double h = 1e-8 * lM;
                    const auto far = [&](double x, double kink) { return std::abs(x - kink) > 1e-6; };
                    if (!far(strain, 0) || !far(strain, eToe) || !far(fvOf, 0) || !far(fvOf, 1) || !far(fvOf, top))
                        continue;
                    const double fd = (m.fiberDynamics(lMT, lM + h, a).fiberVelocity -
                                       m.fiberDynamics(lMT, lM - h, a).fiberVelocity) /
                                      (2 * h);
                    worstSlope = std::max(worstSlope, std::abs(d.fiberVelocityPerFiberLength - fd) / (1 + std::abs(fd)));
                }
        std::printf("thelen2003 alpha0 %.2f: tendon force from the returned velocity within %.3g relative over %d "
                    "states (%d concentric, %d eccentric, %d extended); d(vM)/dlM within %.3g of central "
                    "differences\n",
                    alpha0, worst, pieces, concentric, eccentric, extended, worstSlope);
        EXPECT_LT(worst, 1e-8);
        EXPECT_LT(worstSlope, 1e-5);
        EXPECT_GT(concentric, 10);
        EXPECT_GT(eccentric, 10);
        EXPECT_GT(extended, 10);
    }
}

TEST(thelen2003Dynamics, ForceVelocityInverseAndSlopes) {
    const thelen2003::DynamicsProperties p;
    const Thelen t;
    for (double a : {0.01, 0.5, 1.0})
        for (double fv = -0.5; fv <= 1.8; fv += 0.01) {
            double dv = 0, dfv = 0;
            const double v = thelen2003::fiberVelocityOfForceVelocity(p, a, fv, dv);
            EXPECT_NEAR(v, t.dlceN(a, 0.7, 0.7 * fv), 1e-13);  // the un-normalized form, any a fl
            const double back = thelen2003::forceVelocityOfFiberVelocity(p, a, v, dfv);
            EXPECT_NEAR(back, std::max(0.0, fv), 1e-12);
            if (fv > 0) EXPECT_NEAR(dfv * dv, 1.0, 1e-12);
            const double h = 1e-7;
            double ignored = 0;
            const double fd = (thelen2003::fiberVelocityOfForceVelocity(p, a, fv + h, ignored) -
                               thelen2003::fiberVelocityOfForceVelocity(p, a, fv - h, ignored)) /
                              (2 * h);
            if (std::abs(fv) > 2e-7 && std::abs(fv - 1) > 2e-7 && std::abs(fv - 1.33) > 2e-7)
                EXPECT_NEAR(dv, fd, 1e-6 * (1 + std::abs(fd))) << a << " " << fv;
        }
}

// ---------------------------------------------------------------------------
// 4. Rigid tendon.

TEST(thelen2003Dynamics, RigidTendonFormFollowsThePath) {
    const Thelen t;
    const thelen2003::Thelen2003Muscle m(thelenSpec(t, true), true);
    ASSERT_TRUE(m.rigidTendon());
    double worst = 0, worstDamping = 0;
    for (double a : {0.01, 0.3, 1.0})
        for (double lMT = 0.27; lMT <= 0.34; lMT += 0.01)
            for (double vMT = -1.45; vMT <= 1.5; vMT += 0.1) {  // no step across the kink at 0
                const MuscleDynamics d = m.rigidTendonDynamics(lMT, vMT, a);
                const double x = lMT - t.lTs, lM = std::hypot(x, t.height());
                EXPECT_NEAR(d.fiberLength, lM, 1e-15);
                EXPECT_DOUBLE_EQ(d.tendonLength, t.lTs);
                EXPECT_NEAR(d.fiberVelocity, vMT * x / lM, 1e-15);
                EXPECT_NEAR(d.pennationAngle, std::asin(t.height() / lM), 1e-12);
                const double T = t.rigid(lMT, vMT, a);
                worst = std::max(worst, std::abs(d.tendonForce - T) / (1 + T));
                const double h = 1e-6;
                const double fd =
                    (m.rigidTendonDynamics(lMT, vMT + h, a).tendonForce - m.rigidTendonDynamics(lMT, vMT - h, a).tendonForce) /
                    (2 * h);
                worstDamping = std::max(worstDamping, std::abs(d.tendonForcePerPathSpeed - fd) / (1 + std::abs(fd)));
            }
    std::printf("thelen2003 rigid tendon: T within %.3g relative of the bisected inverse, dT/dvMT within %.3g\n", worst,
                worstDamping);
    EXPECT_LT(worst, 1e-10);
    EXPECT_LT(worstDamping, 1e-5);
    // Path no longer than lTs plus the fiber floor: no force.
    EXPECT_EQ(m.rigidTendonDynamics(t.lTs + 0.5 * t.minimumFiberLength() * std::cos(t.maxPennation), -1.0, 1.0).tendonForce,
              0.0);
}

// ---------------------------------------------------------------------------
// 5. Static equilibrium is a state at rest; the fiber floor.

TEST(thelen2003Dynamics, EquilibriumFiberStartsAtRest) {
    const Thelen t;
    const thelen2003::Thelen2003Muscle m(thelenSpec(t, false), false);
    double worst = 0;
    for (double a : {0.05, 0.3, 1.0})
        for (double lMT = 0.27; lMT <= 0.36; lMT += 0.01) {
            const MuscleEquilibrium e = m.equilibrium(lMT, a);
            const MuscleDynamics d = m.fiberDynamics(lMT, e.fiberLength, a);
            worst = std::max(worst, std::abs(d.fiberVelocity) / (t.vmax * t.l0));
            EXPECT_NEAR(d.tendonForce, e.tendonForce, 1e-9 * (1 + e.tendonForce));
        }
    std::printf("thelen2003: fiber velocity at static equilibrium <= %.3g vmax l0\n", worst);
    EXPECT_LT(worst, 1e-9);
}

TEST(thelen2003Dynamics, FiberAtItsFloorDoesNotShorten) {
    const Thelen t;
    const thelen2003::Thelen2003Muscle m(thelenSpec(t, false), false);
    EXPECT_NEAR(m.minimumFiberLength(), t.minimumFiberLength(), 1e-15);
    // A short path leaves the tendon slack: at the floor the active fiber would shorten, and is held.
    const MuscleDynamics held = m.fiberDynamics(0.2, 0.5 * m.minimumFiberLength(), 1.0);
    EXPECT_EQ(held.fiberVelocity, 0.0);
    EXPECT_EQ(held.activeFiberForce, 0.0);
    EXPECT_NEAR(held.pennationAngle, t.maxPennation, 1e-12);
    EXPECT_EQ(held.tendonForce, 0.0);
    // A long path stretches the tendon, which pulls the fiber longer.
    const MuscleDynamics pulled = m.fiberDynamics(0.3, m.minimumFiberLength(), 1.0);
    EXPECT_GT(pulled.fiberVelocity, 0.0);
    EXPECT_GT(pulled.tendonForce, 0.0);
    // Unpennated: OpenSim's floor is the parallelogram height, 0.
    Thelen straight = t;
    straight.alpha0 = 0;
    EXPECT_EQ(thelen2003::Thelen2003Muscle(thelenSpec(straight, false), false).minimumFiberLength(), 0.0);
}

TEST(thelen2003Dynamics, SingularParametersAreRefused) {
    const Thelen t;
    for (const auto& [key, value] : std::vector<std::pair<std::string, double>>{{"max_contraction_velocity", 0.0},
                                                                                {"af", 0.0},
                                                                                {"flen", 1.0},
                                                                                {"minimum_activation", 0.001},
                                                                                {"activation_time_constant", 0.0}}) {
        MuscleSpec spec = thelenSpec(t, false);
        spec.parameters[key] = value;
        try {
            thelen2003::Thelen2003Muscle m(spec, false);
            ADD_FAILURE() << key << " = " << value << " was accepted";
        } catch (const ModelError& e) {
            EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("lifter"), std::string::npos) << e.what();
        }
    }
}

TEST(thelen2003Dynamics, OpenSimPropertiesAreRead) {
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    const ModelSpec spec = readModelFile(dir + "/gait2392_thelen2003muscle.osim");
    ASSERT_FALSE(spec.muscles.empty());
    const MuscleSpec& first = spec.muscles.front();
    EXPECT_EQ(first.model, "thelen2003");
    // gait2392 gives Af 0.3 and Flen 1.8 (OpenSim's defaults are 0.25 and 1.4).
    EXPECT_DOUBLE_EQ(first.parameter("af", 0), 0.3);
    EXPECT_DOUBLE_EQ(first.parameter("flen", 0), 1.8);
    const thelen2003::Thelen2003Muscle m(first, false);
    EXPECT_DOUBLE_EQ(m.dynamicsProperties().af, 0.3);
    EXPECT_DOUBLE_EQ(m.dynamicsProperties().fvLinearExtrapThreshold, 0.95);  // not in the file: the default
}

// A run of `duration` s at accuracy 1e-3 with every muscle at excitation u;
// `thelen` counts the thelen2003 muscles.
SimulationOptions everyMuscleAt(const ModelSpec& spec, double u, double duration, int& thelen) {
    SimulationOptions o;
    o.duration = duration;
    o.accuracy = 1e-3;
    thelen = 0;
    for (const MuscleSpec& m : spec.muscles) {
        o.excitations[m.name] = makeConstant(u);
        thelen += m.model == "thelen2003";
    }
    return o;
}

// gait2354's 54 Thelen muscles (compliant and, below lTs/l0 = 1, rigid) start in
// equilibrium: every compliant fiber's velocity at t = 0 is the static solve's
// residual, and a short run completes.
TEST(thelen2003Dynamics, Gait2354StartsInEquilibriumAndSimulates) {
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    const ModelSpec spec = readModelFile(dir + "/gait2354_simbody.osim");
    int thelen = 0;
    const SimulationOptions o = everyMuscleAt(spec, 0.3, 0.05, thelen);
    EXPECT_EQ(thelen, 54);
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    double worst = 0;
    int compliant = 0;
    for (const MuscleSpec& m : spec.muscles) {
        const int c = r.states.findColumn(m.name + ".fiber_length");
        if (c < 0) continue;  // rigid tendon: no fiber state
        ++compliant;
        const double vmaxl0 = m.parameter("max_contraction_velocity", 10) * m.parameter("optimal_fiber_length", 0);
        worst = std::max(worst, std::abs(cell(r.muscles, 0, m.name + ".fiber_velocity")) / vmaxl0);
    }
    std::printf("gait2354: %d compliant fibers start with |dlM/dt| <= %.3g vmax l0\n", compliant, worst);
    EXPECT_GT(compliant, 20);
    EXPECT_LT(worst, 1e-9);
}

// OpenSim's public models with Thelen muscles that Sinew imports for dynamics
// (the others stop at inertias or group names, outside the muscle model):
// each runs 0.1 s at excitation 0.3. The folder is not in ../shared: env
// SINEW_OPENSIM_MODELS names it (/work/osim34 on the project machine).
TEST(thelen2003Dynamics, OpenSimModelCollectionThelenModelsSimulate) {
    const char* folder = std::getenv("SINEW_OPENSIM_MODELS");
    if (!folder) GTEST_SKIP() << "SINEW_OPENSIM_MODELS is not set";
    loadBuildPlugins();
    for (const char* file : {"Arm26__arm26.osim", "Gait2354_Simbody__subject01_simbody.osim",
                             "Gait2392_Simbody__gait2392_thelen2003muscle.osim",
                             "Hamner__FullBodyModel_Hamner2010_v2_0.osim", "Tug_of_War__Tug_of_War.osim"}) {
        const ModelSpec spec = readModelFile(std::string(folder) + "/" + file);
        int thelen = 0;
        const SimulationOptions o = everyMuscleAt(spec, 0.3, 0.1, thelen);
        EXPECT_GT(thelen, 0) << file;
        const SimulationResult r = simulate(spec, o);
        EXPECT_TRUE(r.completed) << file << ": " << r.failure;
        std::printf("%s: %d thelen2003 muscles, 0.1 s in %d steps\n", file, thelen, r.steps);
    }
}

}  // namespace
}  // namespace sinew::test
