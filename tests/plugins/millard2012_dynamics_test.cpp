// Forward dynamics of the millard2012 muscle model (OpenSim's
// Millard2012EquilibriumMuscle), physics against independent references:
// 1. a muscle lifting a mass over a pulley, simulated by Sinew, against the same
//    scalar ODE integrated here (RK4; the curves are the plugin's curve objects,
//    the equations written out here: damped, classic and rigid-tendon forms);
// 2. an excitation step against the first-order activation response with
//    OpenSim's activation-dependent time constants, solved in closed form here;
// 3. fiber velocity and forces consistent (tendon = fiber along the tendon) at
//    1e-8 relative, damped and classic, and the closed-form slopes for the
//    linearly implicit integrator against finite differences;
// 4. the rigid-tendon form, its buckling and its held minimum length;
// 5. a start in isometric equilibrium has a near-zero fiber velocity;
// and a passive curve that starts before the optimal length (a negative
// strain_at_zero_force, RajagopalLaiUhlrich2023) is accepted, as OpenSim does.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "millard2012_muscle.h"
#include "model/model.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "support/plugins.h"
#include "support/pulley.h"

namespace sinew::test {
namespace {

using namespace sinew::millard2012;

constexpr double kF0 = 400, kL0 = 0.1, kTendonSlack = 0.2, kVmax = 10, kPennation = 0.2;
constexpr double kTauAct = 0.015, kTauDeact = 0.05, kMinActivation = 0.01;
constexpr double kLoadMass = 12.0, kG = 9.80665, kHeight0 = 0.79;

MuscleSpec lifterSpec(double damping, bool rigidTendon) {
    MuscleSpec m;
    m.name = "lifter";
    m.model = "millard2012";
    m.rigidTendon = rigidTendon;
    m.parameters = {{"max_isometric_force", kF0},       {"optimal_fiber_length", kL0},
                    {"tendon_slack_length", kTendonSlack}, {"pennation_angle", kPennation},
                    {"max_contraction_velocity", kVmax}, {"fiber_damping", damping},
                    {"activation_time_constant", kTauAct}, {"deactivation_time_constant", kTauDeact},
                    {"minimum_activation", kMinActivation}};
    return m;
}

// The muscle over the pulley of tests/support/pulley.h: lMT = 0.1 + (1 - y).
ModelSpec pulleyModel(double damping, bool rigidTendon) {
    loadBuildPlugins();
    return test::pulleyModel(lifterSpec(damping, rigidTendon), kLoadMass, kHeight0);
}

// The muscle written out from Millard et al. (2013) and OpenSim's
// Millard2012EquilibriumMuscle, with the plugin's curve objects only as the
// curves: constant-width pennation (w = l0 sin(alpha0), the angle at most
// acos(0.1)), the shortest fiber max(0.4441 l0, w / sin(acos 0.1)).
struct Equations {
    explicit Equations(double damping, bool rigid)
        : beta(damping < 0.001 ? 0.0 : damping), rigidTendon(rigid), built(lifterSpec(damping, rigid), rigid),
          c(built.curves()) {}
    double beta;
    bool rigidTendon;
    Millard2012Muscle built;
    const Curves& c;
    const double width = kL0 * std::sin(kPennation);
    const double minFiber = std::max(0.4441 * kL0, width / std::sin(std::acos(0.1)));

    static double clampA(double a) { return std::clamp(a, kMinActivation, 1.0); }
    static double activationRate(double u, double a) {
        const double ac = clampA(a), uc = std::clamp(u, kMinActivation, 1.0);
        return (uc - a) / (uc > ac ? kTauAct * (0.5 + 1.5 * ac) : kTauDeact / (0.5 + 1.5 * ac));
    }
    // a fl fv(v) + fp + beta v = target by bisection (increasing in v).
    double dampedVelocity(double afl, double fp, double target) const {
        double lo = -100, hi = 100;
        for (int i = 0; i < 200; ++i) {
            const double v = 0.5 * (lo + hi);
            (afl * c.forceVelocity->value(v) + fp + beta * v - target > 0 ? hi : lo) = v;
        }
        return 0.5 * (lo + hi);
    }
    // Tendon force (N) and dlM/dt (m/s) at path length lMT and speed vMT.
    std::pair<double, double> muscle(double lMT, double vMT, double state, double lM) const {
        const double a = clampA(state);
        if (rigidTendon) {
            const double x = lMT - kTendonSlack;
            const double l = std::sqrt(x * x + width * width), cosA = x / l;
            const double v = vMT * cosA / (kVmax * kL0);
            const double f = a * c.active->value(l / kL0) * c.forceVelocity->value(v) + c.passive->value(l / kL0) + beta * v;
            return {kF0 * std::max(0.0, f) * cosA, vMT * cosA};
        }
        const double l = std::max(lM, minFiber);
        const double cosA = std::sqrt(1 - (width / l) * (width / l));
        const double ft = c.tendon->value((lMT - l * cosA) / kTendonSlack);
        const double fl = c.active->value(l / kL0), fp = c.passive->value(l / kL0);
        const double v = beta > 0 ? dampedVelocity(a * fl, fp, ft / cosA)
                                  : c.forceVelocityInverse->value((ft / cosA - fp) / (a * fl));
        return {kF0 * ft, v * kVmax * kL0};
    }
};

// x = (y, dy/dt, a, lM); m y'' = T - m g.
using PulleyState = std::array<double, 4>;
struct PulleyOde {
    const Equations& eq;
    const ScalarFunction& u;
    static double lengthAt(double y) { return pulleyLength(y); }
    PulleyState rate(double t, const PulleyState& x) const {
        const auto [T, vM] = eq.muscle(lengthAt(x[0]), -x[1], x[2], x[3]);
        return {x[1], T / kLoadMass - kG, Equations::activationRate(u.value(t), x[2]), eq.rigidTendon ? 0.0 : vM};
    }
    PulleyState step(double t, const PulleyState& x, double h) const {
        return rk4Step([this](double tt, const PulleyState& xx) { return rate(tt, xx); }, t, x, h);
    }
};

void liftAgainstTheOde(double damping, bool rigid, IntegratorKind integrator) {
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 0.4;
    o.accuracy = integrator == IntegratorKind::Rosenbrock ? 1e-8 : 1e-10;
    const auto u = parseExcitation("sin:0.45:0.35:3");
    o.excitations["lifter"] = u;
    const SimulationResult r = simulate(pulleyModel(damping, rigid), o);
    ASSERT_TRUE(r.completed) << r.failure;

    const Equations eq(damping, rigid);
    const PulleyOde ode{eq, *u};
    const double lMT0 = PulleyOde::lengthAt(kHeight0);
    // The start: Sinew's static equilibrium (checked by test 5 and millard2012_test).
    PulleyState x{kHeight0, 0.0, u->value(0), eq.built.equilibrium(lMT0, u->value(0)).fiberLength};
    const double h = 2e-5;
    double worstY = 0, worstV = 0, worstA = 0, worstT = 0, worstFiber = 0, worstVM = 0, yMin = 1, yMax = 0;
    long k = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        const double t = cell(r.states, row, "time");
        for (; k * h < t - 1e-12; ++k) x = ode.step(k * h, x, h);
        ASSERT_NEAR(k * h, t, 1e-9);
        worstY = std::max(worstY, std::abs(cell(r.states, row, "height") - x[0]));
        worstV = std::max(worstV, std::abs(cell(r.states, row, "height_u") - x[1]));
        worstA = std::max(worstA, std::abs(cell(r.states, row, "lifter.activation") - x[2]));
        const auto [T, vM] = eq.muscle(PulleyOde::lengthAt(x[0]), -x[1], x[2], x[3]);
        worstT = std::max(worstT, std::abs(cell(r.muscles, row, "lifter.tendon_force") - T));
        worstVM = std::max(worstVM, std::abs(cell(r.muscles, row, "lifter.fiber_velocity") - vM));
        if (!rigid) worstFiber = std::max(worstFiber, std::abs(cell(r.states, row, "lifter.fiber_length") - x[3]));
        yMin = std::min(yMin, x[0]);
        yMax = std::max(yMax, x[0]);
    }
    std::printf("millard2012 pulley, %s, %s: |y - y_ode| <= %.3g m, |v - v_ode| <= %.3g m/s, |a - a_ode| <= %.3g, "
                "|lM - lM_ode| <= %.3g m, |vM - vM_ode| <= %.3g m/s, |T - T_ode| <= %.3g N; y in [%.4f, %.4f] m, "
                "%d steps\n",
                rigid ? "rigid tendon" : damping > 0 ? "damped" : "classic",
                integrator == IntegratorKind::Rosenbrock ? "rosenbrock" : "rk-merson", worstY, worstV, worstA,
                worstFiber, worstVM, worstT, yMin, yMax, r.steps);
    const bool ros = integrator == IntegratorKind::Rosenbrock;
    EXPECT_LT(worstY, ros ? 2e-6 : 1e-7);
    EXPECT_LT(worstV, ros ? 2e-5 : 1e-6);
    EXPECT_LT(worstA, ros ? 2e-6 : 1e-7);
    EXPECT_LT(worstFiber, ros ? 2e-6 : 1e-7);
    // The fiber velocity and tension follow lM through the tendon's stiffness
    // (F0 ft' / lTs, about 50 kN/m here) and the damping.
    EXPECT_LT(worstVM, ros ? 1e-3 : 2e-5);
    EXPECT_LT(worstT, ros ? 0.1 : 5e-3);
    EXPECT_GT(yMax - yMin, 0.01);  // the load did move
}

TEST(millard2012Dynamics, DampedMuscleLiftingAMassFollowsTheOde) {
    liftAgainstTheOde(0.1, false, IntegratorKind::RungeKuttaMerson);
}
TEST(millard2012Dynamics, ClassicMuscleLiftingAMassFollowsTheOde) {
    liftAgainstTheOde(0.0, false, IntegratorKind::RungeKuttaMerson);
}
TEST(millard2012Dynamics, RigidTendonMuscleLiftingAMassFollowsTheOde) {
    liftAgainstTheOde(0.1, true, IntegratorKind::RungeKuttaMerson);
}
TEST(millard2012Dynamics, DampedMuscleLiftingAMassFollowsTheOdeWithRosenbrock) {
    liftAgainstTheOde(0.1, false, IntegratorKind::Rosenbrock);
}
TEST(millard2012Dynamics, RigidTendonMuscleLiftingAMassFollowsTheOdeWithRosenbrock) {
    liftAgainstTheOde(0.1, true, IntegratorKind::Rosenbrock);
}

// ---------------------------------------------------------------------------
// 2. Activation after a step in excitation u, the load held still.
// da/dt = (u - a) / tau(a). Falling, tau = tau_d / (0.5 + 1.5 a): separable,
// (0.5 + 1.5 a) / (a - u) = K exp((0.5 + 1.5 u) t / tau_d), so
// a = (0.5 + E u) / (E - 1.5) with E that right side. Rising, tau = tau_a (0.5
// + 1.5 a): t = tau_a [1.5 (a0 - a) - (0.5 + 1.5 u) ln((u - a) / (u - a0))],
// solved for a by bisection (t increases with a).
double fallingActivation(double a0, double u, double t) {
    const double E = (0.5 + 1.5 * a0) / (a0 - u) * std::exp((0.5 + 1.5 * u) * t / kTauDeact);
    return (0.5 + E * u) / (E - 1.5);
}
double risingActivation(double a0, double u, double t) {
    auto timeTo = [&](double a) { return kTauAct * (1.5 * (a0 - a) - (0.5 + 1.5 * u) * std::log((u - a) / (u - a0))); };
    double lo = a0, hi = u;
    for (int i = 0; i < 200; ++i) {
        const double mid = 0.5 * (lo + hi);
        (timeTo(mid) < t ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
}

double activationError(const std::string& excitation, double u0, double u1, double at, IntegratorKind integrator) {
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 0.25;
    o.reportInterval = 0.005;
    o.accuracy = 1e-9;
    o.excitations["lifter"] = parseExcitation(excitation);
    o.prescribed["height"] = makeConstant(kHeight0);
    const SimulationResult r = simulate(pulleyModel(0.1, false), o);
    EXPECT_TRUE(r.completed) << r.failure;
    double worst = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        const double t = cell(r.states, row, "time");
        const double expected =
            t < at ? u0 : (u1 > u0 ? risingActivation(u0, u1, t - at) : fallingActivation(u0, u1, t - at));
        worst = std::max(worst, std::abs(cell(r.states, row, "lifter.activation") - expected));
    }
    return worst;
}

TEST(millard2012Dynamics, ActivationFollowsOpenSimsFirstOrderStepResponse) {
    for (IntegratorKind integrator : {IntegratorKind::RungeKuttaMerson, IntegratorKind::Rosenbrock}) {
        const double up = activationError("step:0.2:1.0@0.02", 0.2, 1.0, 0.02, integrator);
        const double down = activationError("step:0.9:0.1@0.03", 0.9, 0.1, 0.03, integrator);
        std::printf("millard2012 activation (%s): |a - a_exact| <= %.3g rising, %.3g falling\n",
                    integrator == IntegratorKind::Rosenbrock ? "rosenbrock" : "rk-merson", up, down);
        EXPECT_LT(up, 1e-6);
        EXPECT_LT(down, 1e-6);
    }
    // The closed forms themselves against the ODE's own rate (a derivative by central differences).
    const double h = 1e-7;
    for (double t : {0.003, 0.02, 0.08}) {
        const double a = fallingActivation(0.9, 0.1, t);
        const double dadt = (fallingActivation(0.9, 0.1, t + h) - fallingActivation(0.9, 0.1, t - h)) / (2 * h);
        EXPECT_NEAR(dadt, Equations::activationRate(0.1, a), 1e-5 * std::fabs(dadt) + 1e-6);
        const double b = risingActivation(0.2, 1.0, t);
        const double dbdt = (risingActivation(0.2, 1.0, t + h) - risingActivation(0.2, 1.0, t - h)) / (2 * h);
        EXPECT_NEAR(dbdt, Equations::activationRate(1.0, b), 1e-5 * std::fabs(dbdt) + 1e-6);
    }
    // Below the floor: excitation 0 leaves the activation at minimum_activation.
    const Millard2012Muscle m(lifterSpec(0.1, false), false);
    EXPECT_EQ(m.activationRate(0.0, kMinActivation), 0.0);
    EXPECT_GT(m.activationRate(0.0, 0.0), 0.0);
}

// ---------------------------------------------------------------------------
// 3. Consistency: the tendon force equals the fiber force along the tendon,
// fv is the curve's at the fiber velocity, and the slopes given to the
// linearly implicit integrator are the finite-difference ones.

void checkConsistency(double damping) {
    const Millard2012Muscle m(lifterSpec(damping, false), false);
    const Curves& c = m.curves();
    double worst = 0, worstFv = 0, worstSlope = 0;
    int n = 0;
    for (double lMT = 0.27; lMT <= 0.34; lMT += 0.01)
        for (double lM = 0.06; lM <= 0.14; lM += 0.01)
            for (double a : {0.05, 0.3, 1.0}) {
                const MuscleDynamics d = m.fiberDynamics(lMT, lM, a);
                if (d.tendonForce < 1.0) continue;  // slack: nothing to balance
                ++n;
                const double cosA = std::cos(d.pennationAngle);
                const double along = (d.activeFiberForce + d.passiveFiberForce) * cosA;
                worst = std::max(worst, std::fabs(along - d.tendonForce) / d.tendonForce);
                const double v = d.fiberVelocity / (kVmax * kL0), fl = c.active->value(d.fiberLength / kL0);
                // Damped: fv(v) of the curve. Classic: fv^-1(f) = v with f the force's fv.
                const double fvUsed = d.activeFiberForce / (a * fl * kF0);
                const double fvError = damping > 0 ? std::fabs(c.forceVelocity->value(v) - fvUsed)
                                                   : std::fabs(c.forceVelocityInverse->value(fvUsed) - v);
                worstFv = std::max(worstFv, fvError);
                EXPECT_NEAR(d.passiveFiberForce, kF0 * (c.passive->value(d.fiberLength / kL0) + m.fiberDamping() * v),
                            1e-9 * kF0);
                // d(dlM/dt)/dlM against a central difference.
                const double h = 1e-7;
                const double fd =
                    (m.fiberDynamics(lMT, lM + h, a).fiberVelocity - m.fiberDynamics(lMT, lM - h, a).fiberVelocity) /
                    (2 * h);
                worstSlope = std::max(worstSlope, std::fabs(fd - d.fiberVelocityPerFiberLength) /
                                                      (1.0 + std::fabs(fd)));
            }
    std::printf("millard2012 %s: %d states, |T - F cos(alpha)| / T <= %.3g, fv error <= %.3g, "
                "d(vM)/dlM vs central difference <= %.3g relative\n",
                damping > 0 ? "damped" : "classic", n, worst, worstFv, worstSlope);
    EXPECT_GT(n, 50);
    EXPECT_LT(worst, 1e-8);
    EXPECT_LT(worstFv, 1e-10);
    EXPECT_LT(worstSlope, 1e-5);
}

TEST(millard2012Dynamics, DampedFiberVelocityBalancesTendonAndFiber) { checkConsistency(0.1); }
TEST(millard2012Dynamics, ClassicFiberVelocityBalancesTendonAndFiber) { checkConsistency(0.0); }

TEST(millard2012Dynamics, CurveSlopesAreTheirDerivatives) {
    // The closed-form slope y'(u) / x'(u) (the u solve from a table and one
    // Chebyshev step) against central differences of the value, over each
    // curve's Bezier range and its lines beyond.
    const Millard2012Muscle m(lifterSpec(0.1, false), false);
    const Curves& c = m.curves();
    const QuinticBezierCurve* curves[] = {c.active.get(), c.passive.get(), c.tendon.get(), c.forceVelocity.get(),
                                          c.forceVelocityInverse.get()};
    double worst = 0;
    for (const QuinticBezierCurve* curve : curves) {
        const double lo = curve->minX(), hi = curve->maxX(), span = hi - lo;
        for (int i = -50; i <= 1050; ++i) {
            const double x = lo + span * (i + 0.37) / 1000, h = 1e-6 * span;
            double slope = 0;
            const double y = curve->value(x, slope);
            EXPECT_EQ(y, curve->value(x));
            const double fd = (curve->value(x + h) - curve->value(x - h)) / (2 * h);
            worst = std::max(worst, std::fabs(fd - slope) / (1 + std::fabs(slope)));
        }
    }
    std::printf("millard2012 curves: |slope - central difference| / (1 + |slope|) <= %.3g\n", worst);
    EXPECT_LT(worst, 1e-6);
    // Muscles with the same curve shape share one curve object.
    const Millard2012Muscle other(lifterSpec(0.1, false), false);
    EXPECT_EQ(other.curves().active.get(), c.active.get());
}

TEST(millard2012Dynamics, CurvesAreFinalizedAsOpenSimDoes) {
    // Damped (or rigid): the active floor 0, fv flat beyond +-vmax. Classic:
    // the floor 0.1 and fv's end slopes half its near-vmax slopes (0.25, 0.15).
    const Millard2012Muscle damped(lifterSpec(0.1, false), false), classic(lifterSpec(0.0, false), false);
    const Millard2012Muscle weak(lifterSpec(0.0005, false), false);  // below OpenSim's 0.001: classic
    EXPECT_TRUE(damped.damped());
    EXPECT_FALSE(classic.damped());
    EXPECT_FALSE(weak.damped());
    EXPECT_EQ(damped.curves().active->value(0.2), 0.0);
    EXPECT_EQ(classic.curves().active->value(0.2), 0.1);
    double slope = 0;
    damped.curves().forceVelocity->value(-1.5, slope);
    EXPECT_EQ(slope, 0.0);
    classic.curves().forceVelocity->value(-1.5, slope);
    EXPECT_EQ(slope, 0.125);
    classic.curves().forceVelocity->value(1.5, slope);
    EXPECT_EQ(slope, 0.075);
    EXPECT_NEAR(damped.curves().forceVelocity->value(0.0), 1.0, 1e-14);
    EXPECT_NEAR(damped.curves().forceVelocity->value(1.0), 1.4, 1e-14);
    // The classic model's fv (end slopes raised to half the near ones) and the
    // inverse curve are the same corners: inverses everywhere. (The damped
    // fv's end slopes differ, which moves its near-vmax points: there the
    // inverse is only Newton's start.)
    for (double v = -1.2; v <= 1.2; v += 0.05) {
        const double f = classic.curves().forceVelocity->value(v);
        EXPECT_NEAR(classic.curves().forceVelocityInverse->value(f), v, 1e-12) << v;
    }
    // The classic model needs minimum_activation >= 0.01 (OpenSim's rule).
    MuscleSpec low = lifterSpec(0.0, false);
    low.parameters["minimum_activation"] = 0.001;
    EXPECT_THROW(Millard2012Muscle(low, false), ModelError);
    EXPECT_NO_THROW(Millard2012Muscle(low, true));  // rigid: no singularity
}

// ---------------------------------------------------------------------------
// 4. Rigid tendon.

TEST(millard2012Dynamics, RigidTendonFormAgainstItsEquations) {
    const Equations eq(0.1, true);
    const Millard2012Muscle& m = eq.built;
    double worst = 0, worstSlope = 0;
    for (double lMT = 0.26; lMT <= 0.36; lMT += 0.01)
        for (double vMT : {-0.8, -0.2, 0.0, 0.3, 1.2})
            for (double a : {0.0, 0.4, 1.0}) {
                const MuscleDynamics d = m.rigidTendonDynamics(lMT, vMT, a);
                const auto [T, vM] = eq.muscle(lMT, vMT, a, 0.0);
                worst = std::max(worst, std::fabs(d.tendonForce - T) + std::fabs(d.fiberVelocity - vM));
                EXPECT_NEAR(d.tendonLength, kTendonSlack, 1e-14);
                const double h = 1e-6;
                const double fd =
                    (m.rigidTendonDynamics(lMT, vMT + h, a).tendonForce - m.rigidTendonDynamics(lMT, vMT - h, a).tendonForce) /
                    (2 * h);
                if (T > 1.0) worstSlope = std::max(worstSlope, std::fabs(fd - d.tendonForcePerPathSpeed) / fd);
            }
    std::printf("millard2012 rigid tendon: |T - T_eq| + |vM - vM_eq| <= %.3g, dT/dvMT vs central difference <= %.3g\n",
                worst, worstSlope);
    EXPECT_LT(worst, 1e-9);
    EXPECT_LT(worstSlope, 1e-6);
    // Slack (the path shorter than lTs plus the shortest fiber along it): no
    // force, the fiber at its shortest, no velocity.
    const MuscleDynamics slack = m.rigidTendonDynamics(kTendonSlack + 0.01, -0.5, 1.0);
    EXPECT_EQ(slack.tendonForce, 0.0);
    EXPECT_EQ(slack.fiberVelocity, 0.0);
    EXPECT_EQ(slack.fiberLength, m.minimumFiberLength());
    // Fast shortening: the damping would push; the tendon force stays 0.
    EXPECT_EQ(m.rigidTendonDynamics(0.30, -3.0, 0.01).tendonForce, 0.0);
}

TEST(millard2012Dynamics, CompliantFiberIsHeldAtItsMinimumLength) {
    // The classic model (active floor 0.1: at its shortest the fiber still pulls).
    const Millard2012Muscle m(lifterSpec(0.0, false), false);
    const double lmin = m.minimumFiberLength();
    EXPECT_NEAR(lmin, 0.4441 * kL0, 1e-15);  // the active curve's start, longer than the pennation limit here
    // A slack tendon and an active fiber: the fiber would shorten; held, it carries no force.
    const MuscleDynamics held = m.fiberDynamics(kTendonSlack, lmin, 0.5);
    EXPECT_EQ(held.fiberVelocity, 0.0);
    EXPECT_EQ(held.activeFiberForce, 0.0);
    EXPECT_EQ(held.fiberVelocityPerFiberLength, 0.0);
    // A long path pulls it away from the limit.
    EXPECT_GT(m.fiberDynamics(0.40, lmin, 0.0).fiberVelocity, 0.0);
}

// ---------------------------------------------------------------------------
// 5. Equilibrium start.

TEST(millard2012Dynamics, StartingInEquilibriumGivesZeroFiberVelocity) {
    for (double damping : {0.1, 0.0}) {
        const Millard2012Muscle m(lifterSpec(damping, false), false);
        double worst = 0;
        for (double lMT = 0.28; lMT <= 0.34; lMT += 0.005)
            for (double a : {0.05, 0.3, 0.8}) {
                const MuscleEquilibrium e = m.equilibrium(lMT, a);
                worst = std::max(worst, std::fabs(m.fiberDynamics(lMT, e.fiberLength, a).fiberVelocity));
            }
        std::printf("millard2012 %s: |vM| at the isometric equilibrium <= %.3g m/s\n", damping > 0 ? "damped" : "classic",
                    worst);
        EXPECT_LT(worst, 1e-9);
    }
    // And in a run: the first row's fiber velocity.
    SimulationOptions o;
    o.duration = 0.01;
    o.excitations["lifter"] = makeConstant(0.4);
    const SimulationResult r = simulate(pulleyModel(0.1, false), o);
    ASSERT_TRUE(r.completed) << r.failure;
    EXPECT_LT(std::fabs(cell(r.muscles, 0, "lifter.fiber_velocity")), 1e-9);
}

// ---------------------------------------------------------------------------
// A passive curve that starts before l0 (RajagopalLaiUhlrich2023's tibpost_l:
// strain_at_zero_force -0.0731): OpenSim's FiberForceLengthCurve only needs
// strain_at_one_norm_force > strain_at_zero_force.

TEST(millard2012Dynamics, PassiveCurveMayStartBeforeOptimalLength) {
    ModelSpec s = pulleyModel(0.1, false);
    MuscleSpec& m = s.muscles[0];
    m.parameters["passive_strain_at_zero_force"] = -0.0731011;
    m.parameters["passive_strain_at_one_norm_force"] = 0.5;
    m.parameters["passive_stiffness_at_low_force"] = 0.2;
    m.parameters["passive_stiffness_at_one_norm_force"] = 3.5;
    m.parameters["passive_curviness"] = 0.75;
    ModelOptions options;
    options.muscleForces = true;
    const Model model(s, options);  // validated and built
    const Millard2012Muscle muscle(m, false);
    const QuinticBezierCurve& fp = *muscle.curves().passive;
    EXPECT_EQ(fp.value(1 - 0.0731011), 0.0);
    EXPECT_GT(fp.value(1.0), 0.0);  // passive force at l0
    EXPECT_NEAR(fp.value(1.5), 1.0, 1e-14);
    // Still refused: a curve that never rises.
    m.parameters["passive_strain_at_one_norm_force"] = -0.1;
    EXPECT_THROW(Millard2012Muscle(m, false), ModelError);
}

}  // namespace
}  // namespace sinew::test
