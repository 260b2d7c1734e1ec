// Forward dynamics (engine/simulation, engine/model/dynamics_elements), physics
// against physics:
// - a passive leg swinging about the hip conserves kinetic + gravitational +
//   joint-limit-spring energy, and locked coordinates stay put;
// - a muscle lifting a mass over a pulley follows the same scalar ODE
//   integrated independently here (RK4, the force law written out from the
//   Zajac equations with the test's own curves; rigid and compliant tendon);
// - a step in excitation gives activation a(t) = u + (a0 - u) exp(-t / tau)
//   (Zajac 1989, first-order activation; tau_act up, tau_deact down);
// - under prescribed motion the muscle lengths equal the static geometry
//   (GeometryWorkspace, what `sinew sweep` reports) at the same poses;
// - a pose held by prescription needs the generalized force dV/dq - sum T r
//   (gravity's potential by finite differences, muscle moments from the static
//   isometric equilibrium);
// - a run that turns non-finite stops, says when and what, and keeps no NaN row;
// - a conditional path point switching mid-run: the length jumps at the crossing.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

#include "math/simm_spline.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "support/plugins.h"
#include "support/pulley.h"
#include "support/sine_function.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

const ModelSpec& delp1990() { return delp1990Spec(); }

// The independent coordinates' values in row `row` of a states table.
std::vector<double> poseOfRow(const Model& model, const Table& states, size_t row) {
    std::vector<double> q;
    for (const auto& c : model.coordinates()) q.push_back(cell(states, row, c.name));
    return q;
}

// ---------------------------------------------------------------------------
// 1. Passive leg: delp1990 without muscles, every coordinate but the hip
// flexion locked, no damping.

ModelSpec passiveLeg() {
    ModelSpec spec = delp1990();
    spec.muscles.clear();
    spec.groups.clear();
    const Model kinematics(spec);
    for (auto& j : spec.joints)
        for (auto& c : j.coordinates)
            if (c.name != "hip_flexion_r" && kinematics.findCoordinate(c.name) >= 0) c.locked = true;
    spec.dynamics.jointDamping = 0.0;
    return spec;
}

struct EnergyDrift {
    double drift = 0, maxKinetic = 0, hipMin = 1e9, hipMax = -1e9;
};

// Total energy (Simbody's kinetic energy plus every force element's potential:
// gravity and the joint-limit springs) at each reported row.
EnergyDrift energyDrift(const ModelSpec& spec, const SimulationResult& r) {
    ModelOptions mo;
    mo.dynamics = true;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();
    EnergyDrift d;
    double e0 = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        SimTK::State s = m.defaultState;
        m.setCoordinateValues(s, poseOfRow(model, r.states, row));
        for (size_t c = 0; c < model.coordinates().size(); ++c)
            s.updU()[m.uIndex[c]] = cell(r.states, row, model.coordinates()[c].name + "_u");
        m.system.realize(s, SimTK::Stage::Dynamics);
        const double e = m.system.calcEnergy(s);
        if (row == 0) e0 = e;
        d.drift = std::max(d.drift, std::abs(e - e0));
        d.maxKinetic = std::max(d.maxKinetic, m.system.calcKineticEnergy(s));
        const double hip = cell(r.states, row, "hip_flexion_r");
        d.hipMin = std::min(d.hipMin, hip);
        d.hipMax = std::max(d.hipMax, hip);
    }
    // Relative to the largest kinetic energy: the energy that is exchanged (the
    // total itself has an arbitrary zero).
    d.drift /= d.maxKinetic;
    return d;
}

// Locked coordinates of a mobilizer that also has a free one are held by a
// constraint (satisfied to the projection tolerance), the others exactly.
void expectLockedCoordinatesStill(const ModelSpec& spec, const SimulationResult& r) {
    const Model model(spec);
    for (const auto& c : model.coordinates()) {
        if (!c.locked) continue;
        for (size_t row = 0; row < r.states.numRows(); ++row) {
            ASSERT_NEAR(cell(r.states, row, c.name), c.defaultValue, 1e-12) << c.name << " row " << row;
            ASSERT_NEAR(cell(r.states, row, c.name + "_u"), 0.0, 1e-10) << c.name << " row " << row;
        }
    }
}

void swingInsideTheRange(IntegratorKind integrator) {
    const ModelSpec spec = passiveLeg();
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 2.0;
    o.accuracy = 1e-8;
    o.initialValues["hip_flexion_r"] = 8 * kDeg;  // swings within [-11, 95] deg: no limit spring acts
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    ASSERT_EQ(r.states.numRows(), 201u);
    const EnergyDrift d = energyDrift(spec, r);
    std::printf("inside the range: energy drift %.3g of the largest kinetic energy %.4g J, hip in [%.2f, %.2f] deg\n",
                d.drift, d.maxKinetic, d.hipMin / kDeg, d.hipMax / kDeg);
    EXPECT_LT(d.drift, 1e-6);
    EXPECT_GT(d.hipMin, -11 * kDeg);
    EXPECT_LT(d.hipMin, -4 * kDeg);  // it did swing through
    EXPECT_GT(d.maxKinetic, 0.1);
    expectLockedCoordinatesStill(spec, r);
}

TEST(Simulation, PassiveLegInsideItsRangeConservesEnergy) { swingInsideTheRange(IntegratorKind::RungeKuttaMerson); }

// The linearly implicit integrator, with the hip's locked rotations held by
// constraints it projects onto after each step.
TEST(Simulation, PassiveLegInsideItsRangeConservesEnergyWithRosenbrock) {
    swingInsideTheRange(IntegratorKind::Rosenbrock);
}

// Past the lower end (from 40 deg at rest) and past the upper end (thrown up
// from 60 deg at 6 rad/s): the springs' potential K theta (exp(e/theta) - 1) - K e
// completes the energy.
TEST(Simulation, PassiveLegThroughItsLimitsConservesEnergyWithTheSpringPotential) {
    const ModelSpec spec = passiveLeg();
    for (const auto& [start, speed] : {std::pair<double, double>{40, 0}, {60, 6}}) {
        SimulationOptions o;
        o.duration = 2.0;
        o.accuracy = 1e-8;
        o.initialValues["hip_flexion_r"] = start * kDeg;
        o.initialSpeeds["hip_flexion_r"] = speed;
        const SimulationResult r = simulate(spec, o);
        ASSERT_TRUE(r.completed) << r.failure;
        const EnergyDrift d = energyDrift(spec, r);
        std::printf("through the limits from %g deg, %g rad/s: energy drift %.3g of the largest kinetic energy %.4g J, "
                    "hip in [%.2f, %.2f] deg\n",
                    start, speed, d.drift, d.maxKinetic, d.hipMin / kDeg, d.hipMax / kDeg);
        EXPECT_LT(d.drift, 1e-6);
        if (speed == 0) EXPECT_LT(d.hipMin, -15 * kDeg);  // well into the lower spring
        else EXPECT_GT(d.hipMax, 100 * kDeg);            // and the upper one
        expectLockedCoordinatesStill(spec, r);
    }
}

TEST(Simulation, LockedCoordinatesTakeNoInitialValueOrSpeed) {
    const ModelSpec spec = passiveLeg();
    for (const char* what : {"value", "speed"}) {
        SimulationOptions o;
        o.duration = 0.01;
        (std::string(what) == "value" ? o.initialValues : o.initialSpeeds)["knee_angle_r"] = -0.5;
        try {
            simulate(spec, o);
            ADD_FAILURE() << "an initial " << what << " of a locked coordinate was accepted";
        } catch (const std::exception& e) {
            EXPECT_NE(std::string(e.what()).find("coordinate 'knee_angle_r': is locked at its default value; it takes "
                                                 "no initial " +
                                                 std::string(what)),
                      std::string::npos)
                << e.what();
        }
    }
}

// ---------------------------------------------------------------------------
// 2. A muscle lifting a mass over a pulley: a slider body under gravity, the
// muscle from a ground point over a ground "pulley" point straight down to the
// load, so lMT = 0.1 + (1 - y) and dlMT/dt = -dy/dt.

constexpr double kLoadMass = 12.0;  // kg
constexpr double kF0 = 400, kL0 = 0.1, kTendonSlack = 0.2, kVmax = 10, kDamping = 0.1;
constexpr double kTauAct = 0.01, kTauDeact = 0.04;
// The test's own curves: active force-length and force-velocity splines, a
// linear passive curve, all positive where the load goes.
const std::vector<double> kFlX{0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6}, kFlY{0.0, 0.35, 0.75, 1.0, 0.8, 0.4, 0.0};
const std::vector<double> kFvX{-1, -0.5, -0.2, 0, 0.2, 0.5, 1}, kFvY{0.0, 0.3, 0.65, 1.0, 1.25, 1.4, 1.45};
constexpr double kFpSlope = 0.2, kFpIntercept = -0.1;
constexpr double kTendonSlope = 30;  // ft = 30 strain (compliant variant)

ModelSpec pulleyModel(bool rigidTendon = true) {
    loadBuildPlugins();
    MuscleSpec m;
    m.name = "lifter";
    m.rigidTendon = rigidTendon;
    m.parameters = {{"max_isometric_force", kF0},     {"optimal_fiber_length", kL0},
                    {"tendon_slack_length", kTendonSlack}, {"max_contraction_velocity", kVmax},
                    {"fiber_damping", kDamping},       {"activation_time_constant", kTauAct},
                    {"deactivation_time_constant", kTauDeact}};
    m.curves["active_force_length"].function = FunctionSpec::spline(kFlX, kFlY);
    m.curves["passive_force_length"].function = FunctionSpec::linear(kFpSlope, kFpIntercept);
    m.curves["force_velocity"].function = FunctionSpec::spline(kFvX, kFvY);
    m.curves["tendon_force_length"].function = FunctionSpec::linear(kTendonSlope, 0.0);
    return test::pulleyModel(m, kLoadMass, 0.815);  // lM = 0.9 - y = 0.085 m, 0.85 l0
}

// The same load as a scalar ODE, x = (y, dy/dt, a, lM), written out from the
// Zajac equations with zero pennation, lMT = 0.1 + (1 - y):
// - rigid tendon: lM = lMT - lTs, v = dlMT/dt / (vmax l0),
//   T = F0 (a fl(lM/l0) fv(v) + fp(lM/l0) + beta v) >= 0 (no lM state);
// - compliant tendon: T = F0 ft((lMT - lM - lTs)/lTs), and dlM/dt = vmax l0 v with
//   v the root of a fl fv(v) + fp + beta v = ft (Millard 2013's damped
//   equilibrium), found here by bisection;
// then m y'' = T - m g, da/dt = (u - a)/tau (tau_act if u > a, else tau_deact).
using PulleyState = std::array<double, 4>;

struct PulleyOde {
    PulleyOde(const ScalarFunction& excitation, bool compliantTendon) : u(excitation), compliant(compliantTendon) {}
    const ScalarFunction& u;
    bool compliant;
    SimmSpline fl{kFlX, kFlY}, fv{kFvX, kFvY};

    static double lengthAt(double y) { return pulleyLength(y); }
    static double passive(double n) { return std::max(0.0, kFpSlope * n + kFpIntercept); }
    static double tendon(double lT) { return lT > kTendonSlack ? kTendonSlope * (lT - kTendonSlack) / kTendonSlack : 0.0; }
    // The increasing function a fl fv(v) + beta v - target has one root.
    double balancingVelocity(double afl, double target) const {
        double lo = -100, hi = 100;
        for (int i = 0; i < 200; ++i) {
            const double v = 0.5 * (lo + hi);
            (afl * std::max(0.0, fv.value(v)) + kDamping * v - target > 0 ? hi : lo) = v;
        }
        return 0.5 * (lo + hi);
    }
    // Isometric equilibrium fiber length at path length lMT: ft = a fl + fp.
    double equilibriumFiberLength(double lMT, double a) const {
        double lo = 0.5 * kL0, hi = lMT - kTendonSlack;
        for (int i = 0; i < 200; ++i) {
            const double lM = 0.5 * (lo + hi);
            (tendon(lMT - lM) - a * fl.value(lM / kL0) - passive(lM / kL0) > 0 ? lo : hi) = lM;
        }
        return 0.5 * (lo + hi);
    }
    // Tendon force (N) and dlM/dt (m/s).
    std::pair<double, double> muscle(const PulleyState& x) const {
        const double a = std::clamp(x[2], 0.0, 1.0), lMT = lengthAt(x[0]);
        if (!compliant) {
            const double n = (lMT - kTendonSlack) / kL0, v = -x[1] / (kVmax * kL0);
            return {std::max(0.0, kF0 * (a * fl.value(n) * fv.value(v) + passive(n) + kDamping * v)), 0.0};
        }
        const double n = x[3] / kL0, ft = tendon(lMT - x[3]);
        return {kF0 * ft, kVmax * kL0 * balancingVelocity(a * std::max(0.0, fl.value(n)), ft - passive(n))};
    }
    PulleyState rate(double t, const PulleyState& x) const {
        const auto [T, fiberVelocity] = muscle(x);
        const double ut = u.value(t);
        return {x[1], T / kLoadMass - 9.80665, (ut - x[2]) / (ut > x[2] ? kTauAct : kTauDeact), fiberVelocity};
    }
    PulleyState step(double t, const PulleyState& x, double h) const {
        return rk4Step([this](double tt, const PulleyState& xx) { return rate(tt, xx); }, t, x, h);
    }
};

void liftAgainstTheOde(bool compliant, IntegratorKind integrator = IntegratorKind::RungeKuttaMerson) {
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 0.5;
    // Order 2 needs many more steps than RK-Merson's 4 for the same accuracy.
    o.accuracy = integrator == IntegratorKind::Rosenbrock ? 1e-8 : 1e-10;
    const auto u = parseExcitation("sin:0.4:0.3:3");
    o.excitations["lifter"] = u;
    const SimulationResult r = simulate(pulleyModel(!compliant), o);
    ASSERT_TRUE(r.completed) << r.failure;

    const PulleyOde ode(*u, compliant);
    const double y0 = 0.815;
    PulleyState x{y0, 0.0, u->value(0), ode.equilibriumFiberLength(PulleyOde::lengthAt(y0), u->value(0))};
    const double h = 1e-5;
    double worstY = 0, worstV = 0, worstA = 0, worstT = 0, worstFiber = 0, worstFiberVelocity = 0, yMin = 1, yMax = 0;
    long k = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        const double t = cell(r.states, row, "time");
        for (; k * h < t - 1e-12; ++k) x = ode.step(k * h, x, h);
        ASSERT_NEAR(k * h, t, 1e-9);
        worstY = std::max(worstY, std::abs(cell(r.states, row, "height") - x[0]));
        worstV = std::max(worstV, std::abs(cell(r.states, row, "height_u") - x[1]));
        worstA = std::max(worstA, std::abs(cell(r.states, row, "lifter.activation") - x[2]));
        const auto [T, fiberVelocity] = ode.muscle(x);
        worstT = std::max(worstT, std::abs(cell(r.muscles, row, "lifter.tendon_force") - T));
        // Zero pennation: a rigid tendon's fiber moves as the path, dlM/dt = -dy/dt.
        worstFiberVelocity = std::max(worstFiberVelocity, std::abs(cell(r.muscles, row, "lifter.fiber_velocity") -
                                                                   (compliant ? fiberVelocity : -x[1])));
        if (compliant) worstFiber = std::max(worstFiber, std::abs(cell(r.states, row, "lifter.fiber_length") - x[3]));
        yMin = std::min(yMin, x[0]);
        yMax = std::max(yMax, x[0]);
    }
    std::printf("pulley, %s tendon: |y - y_ode| <= %.3g m, |v - v_ode| <= %.3g m/s, |a - a_ode| <= %.3g, "
                "|lM - lM_ode| <= %.3g m, |vM - vM_ode| <= %.3g m/s, |T - T_ode| <= %.3g N; y in [%.4f, %.4f] m, %d "
                "steps\n",
                compliant ? "compliant" : "rigid", worstY, worstV, worstA, worstFiber, worstFiberVelocity, worstT, yMin,
                yMax, r.steps);
    EXPECT_LT(worstY, 1e-6);
    EXPECT_LT(worstV, 1e-5);
    EXPECT_LT(worstA, 1e-6);
    EXPECT_LT(worstFiber, 1e-6);
    EXPECT_LT(worstFiberVelocity, 1e-5);
    // ROS2 runs at 1e-8 (order 2: 100x RK-Merson's steps already): the tension
    // then follows lM and v to what the tendon's stiffness F0 ft'/lTs (60 kN/m)
    // or the fiber's damping makes of their 1e-6 m and 1e-5 m/s.
    const double tensionTolerance = integrator != IntegratorKind::Rosenbrock ? 1e-5
                                    : compliant ? kF0 * kTendonSlope / kTendonSlack * 1e-6
                                                : 1e-4;
    EXPECT_LT(worstT, tensionTolerance);
    EXPECT_GT(yMax - yMin, 0.01);  // the load did move
}

TEST(Simulation, MuscleLiftingAMassFollowsTheScalarOde) { liftAgainstTheOde(false); }

TEST(Simulation, CompliantMuscleLiftingAMassFollowsTheScalarOde) { liftAgainstTheOde(true); }

TEST(Simulation, MuscleLiftingAMassFollowsTheScalarOdeWithRosenbrock) {
    liftAgainstTheOde(false, IntegratorKind::Rosenbrock);
}

TEST(Simulation, CompliantMuscleLiftingAMassFollowsTheScalarOdeWithRosenbrock) {
    liftAgainstTheOde(true, IntegratorKind::Rosenbrock);
}

// ---------------------------------------------------------------------------
// 3. Activation after a step in excitation, with the load held still.

double activationError(const std::string& excitation, double u0, double u1, double at, double tau,
                       IntegratorKind integrator = IntegratorKind::RungeKuttaMerson) {
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 0.25;
    o.reportInterval = 0.005;
    o.accuracy = 1e-8;
    o.excitations["lifter"] = parseExcitation(excitation);
    o.prescribed["height"] = makeConstant(0.815);
    const SimulationResult r = simulate(pulleyModel(), o);
    EXPECT_TRUE(r.completed) << r.failure;
    double worst = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        const double t = cell(r.states, row, "time");
        const double expected = t < at ? u0 : u1 + (u0 - u1) * std::exp(-(t - at) / tau);
        worst = std::max(worst, std::abs(cell(r.states, row, "lifter.activation") - expected));
        EXPECT_EQ(cell(r.muscles, row, "lifter.excitation"), t < at ? u0 : u1);
    }
    return worst;
}

TEST(Simulation, ActivationFollowsTheFirstOrderStepResponse) {
    const double up = activationError("step:0.2:1.0@0.02", 0.2, 1.0, 0.02, kTauAct);
    const double down = activationError("step:0.9:0.1@0.03", 0.9, 0.1, 0.03, kTauDeact);
    std::printf("activation: |a - a_exact| <= %.3g (rising, tau 10 ms), %.3g (falling, tau 40 ms)\n", up, down);
    EXPECT_LT(up, 1e-6);
    EXPECT_LT(down, 1e-6);
}

// The load is prescribed (a Motion): the integrator applies it at every stage.
TEST(Simulation, ActivationFollowsTheFirstOrderStepResponseWithRosenbrock) {
    const double up = activationError("step:0.2:1.0@0.02", 0.2, 1.0, 0.02, kTauAct, IntegratorKind::Rosenbrock);
    const double down = activationError("step:0.9:0.1@0.03", 0.9, 0.1, 0.03, kTauDeact, IntegratorKind::Rosenbrock);
    std::printf("activation, rosenbrock: |a - a_exact| <= %.3g (rising), %.3g (falling)\n", up, down);
    EXPECT_LT(up, 1e-6);
    EXPECT_LT(down, 1e-6);
}


// ---------------------------------------------------------------------------
// 4. Prescribed motion: lengths along the way equal the static geometry.

// Musculotendon length from a rigid-tendon fiber length: lMT = lTs + x with
// x = sqrt(lM^2 - w^2), w = l0 sin(alpha0) (constant width).
double rigidTendonLength(const MuscleSpec& m, double fiberLength) {
    const double w = m.parameter("optimal_fiber_length", 0) * std::sin(m.parameter("pennation_angle", 0));
    return m.parameter("tendon_slack_length", 0) + std::sqrt(fiberLength * fiberLength - w * w);
}

struct LengthCheck {
    double worst = 0;
    int taut = 0, slack = 0;
};

// Every row's muscle lengths (from the rigid-tendon fiber lengths) against a
// GeometryWorkspace at the row's pose; slack muscles must report the fiber at
// its width.
LengthCheck compareLengths(const ModelSpec& spec, const SimulationResult& r) {
    const Model model(spec);
    GeometryWorkspace ws(model);
    LengthCheck out;
    for (size_t row = 0; row < r.muscles.numRows(); ++row) {
        ws.setPose(poseOfRow(model, r.states, row));
        for (int i = 0; i < model.numMuscles(); ++i) {
            const MuscleSpec& ms = spec.muscles[i];
            const double L = ws.length(i), lM = cell(r.muscles, row, ms.name + ".fiber_length");
            if (L > ms.parameter("tendon_slack_length", 0) + 1e-9) {
                out.worst = std::max(out.worst, std::abs(rigidTendonLength(ms, lM) - L));
                ++out.taut;
            } else {
                EXPECT_NEAR(lM, ms.parameter("optimal_fiber_length", 0) * std::sin(ms.parameter("pennation_angle", 0)),
                            1e-15);
                ++out.slack;
            }
        }
    }
    return out;
}

TEST(Simulation, PrescribedMotionGivesTheStaticMuscleLengths) {
    const ModelSpec& spec = delp1990();
    SimulationOptions o;
    o.duration = 0.3;
    o.reportInterval = 0.005;
    o.rigidTendon = true;
    const std::map<std::string, std::array<double, 3>> motion = {  // mean, amplitude (deg), Hz
        {"hip_flexion_r", {40, 30, 1.5}}, {"hip_adduction_r", {-15, 15, 2}}, {"hip_rotation_r", {0, 15, 2.5}},
        {"knee_angle_r", {-60, 50, 1.7}},  // crosses the vasti's and gastrocnemii's conditional points
        {"ankle_angle_r", {0, 25, 2}},    {"subtalar_angle_r", {0, 15, 3}}, {"mtp_angle_r", {0, 20, 2}}};
    double phase = 0;
    for (const auto& [name, p] : motion)
        o.prescribed[name] = std::make_shared<Sine>(p[0] * kDeg, p[1] * kDeg, p[2], phase += 0.7);
    for (const auto& m : spec.muscles) o.excitations[m.name] = makeConstant(0.3);
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    ASSERT_EQ(r.states.numRows(), 61u);
    double worstQ = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row)
        for (const auto& [name, f] : o.prescribed) {
            worstQ = std::max(worstQ, std::abs(cell(r.states, row, name) - f->value(cell(r.states, row, "time"))));
            worstQ = std::max(worstQ, std::abs(cell(r.states, row, name + "_u") -
                                               f->derivative(cell(r.states, row, "time"), 1)));
        }
    const LengthCheck c = compareLengths(spec, r);
    std::printf("prescribed motion: |q - q(t)|, |u - q'(t)| <= %.3g; |lMT - static lMT| <= %.3g m over %d taut and %d "
                "slack muscle-rows\n",
                worstQ, c.worst, c.taut, c.slack);
    EXPECT_LT(worstQ, 1e-12);
    EXPECT_LT(c.worst, 1e-10);
    EXPECT_GT(c.taut, 61 * 35);
}

// A conditional path point: the knee, prescribed to extend at a steady rate,
// enters the lateral gastrocnemius's wrapping point's range (its lower end,
// -44.12 deg; the length jumps by 0.1 mm there); the foot is held, the hip
// moves freely. The run finishes, every row's length is the static one at its pose,
// and the one large step in length is between the two rows around the
// crossing, as large as the static jump there.
void switchAtTheCrossing(IntegratorKind integrator) {
    const ModelSpec& spec = delp1990();
    const MuscleSpec& gas = *spec.findMuscle("lat_gas_r");
    const PathPointSpec* conditional = nullptr;
    for (const auto& p : gas.path)
        if (p.kind == PathPointKind::Conditional) conditional = &p;
    ASSERT_NE(conditional, nullptr);
    const double end = conditional->rangeMin - 1e-5;  // OpenSim's widened range
    const double q0 = -46 * kDeg, rate = 20 * kDeg;   // rad, rad/s
    const double crossing = (end - q0) / rate;         // s
    SimulationOptions o;
    o.integrator = integrator;
    o.duration = 0.15;
    o.reportInterval = 0.0005;
    o.rigidTendon = true;
    o.prescribed["knee_angle_r"] = std::shared_ptr<const ScalarFunction>(makeFunction(FunctionSpec::linear(rate, q0)));
    for (const char* foot : {"ankle_angle_r", "subtalar_angle_r", "mtp_angle_r"}) o.prescribed[foot] = makeConstant(0);
    for (const auto& m : spec.muscles) o.excitations[m.name] = makeConstant(0.2);
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    const LengthCheck c = compareLengths(spec, r);
    EXPECT_GT(std::abs(cell(r.states, r.states.numRows() - 1, "hip_flexion_r")), 1 * kDeg);  // the hip did move

    const Model model(spec);
    GeometryWorkspace ws(model);
    const int gi = model.findMuscle("lat_gas_r"), knee = model.findCoordinate("knee_angle_r");
    double jump = 0, staticJump = 0, largestOtherStep = 0;
    for (size_t row = 1; row < r.states.numRows(); ++row) {
        const double t0 = cell(r.states, row - 1, "time"), t1 = cell(r.states, row, "time");
        const double step = rigidTendonLength(gas, cell(r.muscles, row, "lat_gas_r.fiber_length")) -
                            rigidTendonLength(gas, cell(r.muscles, row - 1, "lat_gas_r.fiber_length"));
        if (!(t0 < crossing && crossing <= t1)) {
            largestOtherStep = std::max(largestOtherStep, std::abs(step));
            continue;
        }
        jump = step;
        std::vector<double> q = poseOfRow(model, r.states, row);
        q[knee] = end + 1e-9;
        ws.setPose(q);
        staticJump = ws.length(gi);
        q[knee] = end - 1e-9;
        ws.setPose(q);
        staticJump -= ws.length(gi);
    }
    std::printf("conditional point at knee %.4f deg, t = %.5f s: lat_gas length steps by %.4g mm between the rows "
                "around it (static jump %.4g mm, other steps <= %.3g mm); |lMT - static| <= %.3g m; %d steps\n",
                end / kDeg, crossing, jump * 1e3, staticJump * 1e3, largestOtherStep * 1e3, c.worst, r.steps);
    EXPECT_LT(c.worst, 1e-10);
    EXPECT_GT(std::abs(staticJump), 5e-5);
    EXPECT_NEAR(jump, staticJump, largestOtherStep);
    EXPECT_GT(std::abs(jump), 10 * largestOtherStep);
}

TEST(Simulation, ConditionalPathPointSwitchesAtTheCrossing) { switchAtTheCrossing(IntegratorKind::RungeKuttaMerson); }

// ROS2 finds the crossing from the event witnesses itself.
TEST(Simulation, ConditionalPathPointSwitchesAtTheCrossingWithRosenbrock) {
    switchAtTheCrossing(IntegratorKind::Rosenbrock);
}


// The integrator stops at a crossing because each distinct range end of a
// conditional point is a Position-stage event trigger whose witness is
// q - end (OpenSim's widened range end), changing sign exactly there.
TEST(Simulation, ConditionalPointRangeEndsAreEventWitnesses) {
    const ModelSpec& spec = delp1990();
    ModelOptions mo;
    mo.dynamics = true;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();
    std::vector<double> pose = model.defaultPose();
    const int knee = model.findCoordinate("knee_angle_r");
    pose[knee] = -60 * kDeg;
    SimTK::State s = m.defaultState;
    m.setCoordinateValues(s, pose);
    m.system.realize(s, SimTK::Stage::Position);
    std::set<std::pair<double, double>> ranges;
    for (const auto& ms : spec.muscles)
        for (const auto& p : ms.path)
            if (p.kind == PathPointKind::Conditional) ranges.insert({p.rangeMin, p.rangeMax});
    std::vector<double> expected;
    for (const auto& [lo, hi] : ranges) {
        expected.push_back(pose[knee] - (lo - 1e-5));
        expected.push_back(pose[knee] - (hi + 1e-5));
    }
    const SimTK::Vector& w = s.getEventTriggersByStage(SimTK::Stage::Position);
    std::vector<double> got;
    for (int i = 0; i < w.size(); ++i) got.push_back(w[i]);
    std::sort(expected.begin(), expected.end());
    std::sort(got.begin(), got.end());
    ASSERT_EQ(got.size(), expected.size());
    EXPECT_EQ(ranges.size(), 6u);
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], expected[i], 1e-15);
}

// ---------------------------------------------------------------------------
// 5. The generalized force a prescription needs.
//
// Signs: M(q) u' + c(q, u) = tau_gravity + tau_muscles + tau_passive + tau_p,
// with tau_p the generalized force the prescription applies (what
// SimulationResult::prescribedForces reports). Held still (u = u' = 0, c = 0):
// tau_p = -tau_gravity - tau_muscles - tau_passive, and tau_gravity = -dV/dq
// with V = -sum_k m_k g . p_k (the mass centers), tau_muscles = sum_i T_i r_i
// (r = -dL/dq). Inside the ranges tau_passive = 0, so
//     tau_p = dV/dq - sum_i T_i r_i:
// "gravity's moment" (the moment that holds the limb up) minus the muscles'.

double gravityPotential(const ModelSpec& spec, GeometryWorkspace& ws, const std::vector<double>& q) {
    ws.setPose(q);
    double V = 0;
    for (const auto& seg : spec.segments) {
        if (seg.mass == 0) continue;
        std::array<double, 9> R;
        std::array<double, 3> p;
        ws.segmentPose(seg.name, R, p);
        for (int i = 0; i < 3; ++i) {
            double com = p[i];
            for (int j = 0; j < 3; ++j) com += R[i * 3 + j] * seg.massCenter[j];
            V -= seg.mass * spec.gravity[i] * com;
        }
    }
    return V;
}

struct HeldPose {
    double worst = 0, largest = 0, largestGravity = 0;
};

// Compliant tendons with the stiffly stable integrator: pect_r's 1 mm tendon
// makes its fiber ODE stiff (time constant ~3e-5 s), and rk-merson, held at its
// stability limit, lets the fiber wander by 1e-7 m (0.4 N) at accuracy 1e-8.
HeldPose holdPose(bool rigidTendon) {
    const ModelSpec& spec = delp1990();
    const std::map<std::string, double> pose = {{"hip_flexion_r", 30},    {"hip_adduction_r", -10},
                                                {"hip_rotation_r", 5},    {"knee_angle_r", -50},
                                                {"ankle_angle_r", 10},    {"subtalar_angle_r", 5},
                                                {"mtp_angle_r", 10}};  // deg, inside every range
    const double a = 0.3;
    SimulationOptions o;
    o.duration = 0.02;
    o.accuracy = 1e-8;
    o.rigidTendon = rigidTendon;
    o.rigidTendonBelowRatio = 0.0;  // every tendon compliant, as the static analysis it is compared with
    if (!rigidTendon) o.integrator = IntegratorKind::CPodes;
    for (const auto& [name, deg] : pose) o.prescribed[name] = makeConstant(deg * kDeg);
    for (const auto& m : spec.muscles) o.excitations[m.name] = makeConstant(a);
    const SimulationResult r = simulate(spec, o);
    EXPECT_TRUE(r.completed) << r.failure;

    // The static analysis at the same pose: geometry, isometric equilibrium at a.
    ModelOptions mo;
    mo.muscleForces = true;
    mo.rigidTendon = rigidTendon;
    const Model model(spec, mo);
    GeometryWorkspace ws(model);
    const size_t nc = model.coordinates().size();
    std::vector<double> q(nc);
    for (size_t c = 0; c < nc; ++c) q[c] = pose.at(model.coordinates()[c].name) * kDeg;
    std::vector<double> expected(nc, 0.0), gravity(nc), arms(nc);
    const double h = 1e-6;
    for (size_t c = 0; c < nc; ++c) {
        std::vector<double> up = q, down = q;
        up[c] += h;
        down[c] -= h;
        gravity[c] = (gravityPotential(spec, ws, up) - gravityPotential(spec, ws, down)) / (2 * h);
        expected[c] = gravity[c];
    }
    ws.setPose(q);
    std::vector<double> muscleMoment(nc, 0.0);
    for (int i = 0; i < model.numMuscles(); ++i) {
        const double L = ws.lengthAndMomentArms(i, arms.data());
        const double T = model.muscleModel(i).equilibrium(L, a).tendonForce;
        for (size_t c = 0; c < nc; ++c) muscleMoment[c] += T * arms[c];
    }
    for (size_t c = 0; c < nc; ++c) expected[c] -= muscleMoment[c];
    HeldPose out;
    // The moments table reports the same muscle moments, and no passive one inside the ranges.
    for (size_t row = 0; row < r.moments.numRows(); ++row)
        for (size_t c = 0; c < nc; ++c) {
            EXPECT_NEAR(cell(r.moments, row, "moment:" + model.coordinates()[c].name), muscleMoment[c], 1e-6);
            EXPECT_EQ(cell(r.moments, row, "passive_moment:" + model.coordinates()[c].name), 0.0);
        }
    EXPECT_EQ(r.prescribedForces.numRows(), 3u);
    for (size_t row = 0; row < r.prescribedForces.numRows(); ++row)
        for (size_t c = 0; c < nc; ++c) {
            const double got = cell(r.prescribedForces, row, model.coordinates()[c].name + "_moment");
            out.worst = std::max(out.worst, std::abs(got - expected[c]));
            out.largest = std::max(out.largest, std::abs(expected[c]));
            out.largestGravity = std::max(out.largestGravity, std::abs(gravity[c]));
        }
    std::printf("held pose (%s tendons): |tau_p - (dV/dq - sum T r)| <= %.3g N m (largest %.4g N m, gravity's up to "
                "%.4g N m)\n",
                rigidTendon ? "rigid" : "compliant", out.worst, out.largest, out.largestGravity);
    return out;
}

TEST(Simulation, HoldingAPoseNeedsGravitysMomentMinusTheMuscles) {
    for (bool rigid : {false, true}) {
        const HeldPose p = holdPose(rigid);
        EXPECT_LT(p.worst, 1e-6);
        EXPECT_GT(p.largestGravity, 5.0);
        EXPECT_GT(p.largest, 20.0);
    }
}

// A prescription of part of a mobilizer (hip flexion alone: a constraint, not
// a Motion) while everything else moves: applying the reported force as a
// generalized force, with gravity and the joint springs, to the unconstrained
// leg at the reported state gives exactly the prescribed acceleration.
TEST(Simulation, PrescribedForceOfAPartialPrescriptionReproducesItsAcceleration) {
    ModelSpec spec = delp1990();
    spec.muscles.clear();
    spec.groups.clear();
    const auto hip = std::make_shared<Sine>(20 * kDeg, 30 * kDeg, 2.0, 0.3);
    SimulationOptions o;
    o.duration = 0.3;
    o.reportInterval = 0.02;
    o.accuracy = 1e-9;
    o.prescribed["hip_flexion_r"] = hip;
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;

    ModelOptions mo;
    mo.dynamics = true;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();
    ASSERT_EQ(m.matter.getNumConstraints(), 0);
    const int c = model.findCoordinate("hip_flexion_r");
    double worst = 0, largest = 0;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        SimTK::State s = m.defaultState;
        s.setTime(cell(r.states, row, "time"));
        m.setCoordinateValues(s, poseOfRow(model, r.states, row));
        for (size_t k = 0; k < model.coordinates().size(); ++k)
            s.updU()[m.uIndex[k]] = cell(r.states, row, model.coordinates()[k].name + "_u");
        m.system.realize(s, SimTK::Stage::Dynamics);
        SimTK::Vector mobility = m.system.getMobilityForces(s, SimTK::Stage::Dynamics);
        mobility[m.uIndex[c]] += cell(r.prescribedForces, row, "hip_flexion_r_moment");
        SimTK::Vector udot;
        SimTK::Vector_<SimTK::SpatialVec> A_GB;
        m.matter.calcAcceleration(s, mobility, m.system.getRigidBodyForces(s, SimTK::Stage::Dynamics), udot, A_GB);
        const double want = hip->derivative(s.getTime(), 2);
        worst = std::max(worst, std::abs(udot[m.uIndex[c]] - want));
        largest = std::max(largest, std::abs(want));
    }
    std::printf("partial prescription: |q'' from the reported force - q''(t)| <= %.3g rad/s^2 (largest %.4g)\n", worst,
                largest);
    EXPECT_LT(worst, 1e-6 * largest);
    EXPECT_GT(largest, 10.0);
}


// ---------------------------------------------------------------------------
// 6. Divergence: stop, say when and what, keep only finite rows.

// u = 0.5 until `at`, NaN from then on (a broken excitation source).
class NanAfter final : public ScalarFunction {
public:
    explicit NanAfter(double at) : at_(at) {}
    double value(double t) const override { return t < at_ ? 0.5 : std::numeric_limits<double>::quiet_NaN(); }
    double derivative(double, int) const override { return 0.0; }

private:
    double at_;
};

void expectOnlyFiniteRows(const SimulationResult& r) {
    for (const Table* t : {&r.states, &r.muscles, &r.moments, &r.prescribedForces})
        for (size_t row = 0; row < t->numRows(); ++row)
            for (size_t c = 0; c < t->numColumns(); ++c)
                ASSERT_TRUE(std::isfinite(t->number(row, c))) << t->column(c).name << " row " << row;
}

TEST(Simulation, NonFiniteExcitationStopsTheRunWithoutNanRows) {
    SimulationOptions o;
    o.duration = 0.1;
    o.excitations["lifter"] = std::make_shared<NanAfter>(0.05);
    const SimulationResult r = simulate(pulleyModel(), o);
    std::printf("NaN excitation: \"%s\", %zu rows\n", r.failure.c_str(), r.states.numRows());
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.failure.find("t = 0.05"), std::string::npos) << r.failure;
    EXPECT_NE(r.failure.find("lifter"), std::string::npos) << r.failure;
    ASSERT_GE(r.states.numRows(), 5u);
    EXPECT_LE(cell(r.states, r.states.numRows() - 1, "time"), 0.05);
    EXPECT_EQ(r.muscles.numRows(), r.states.numRows());
    expectOnlyFiniteRows(r);
}

// A stiff joint-limit spring (1e6 N m, 0.57 deg transition) hit at 20 rad/s
// with a loose accuracy: the integrator's trial steps run into exp() overflow.
TEST(Simulation, BlowUpStopsTheRunWithoutNanRows) {
    ModelSpec spec = delp1990();
    spec.dynamics.jointLimitStiffness = 1e6;
    spec.dynamics.jointLimitTransition = 0.01;
    SimulationOptions o;
    o.duration = 0.5;
    o.accuracy = 0.5;
    o.initialSpeeds["knee_angle_r"] = -20;
    const SimulationResult r = simulate(spec, o);
    std::printf("blow-up: \"%s\", %zu rows\n", r.failure.c_str(), r.states.numRows());
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.failure.find("at t = 0.0"), std::string::npos) << r.failure;
    EXPECT_GE(r.states.numRows(), 1u);
    expectOnlyFiniteRows(r);
}

// The same spring at 1e300 N m: no overflow, but a step size that collapses
// toward zero. The wall-time guard stops it, inside the first report interval.
TEST(Simulation, WallTimeGuardStopsAStalledRun) {
    ModelSpec spec = passiveLeg();
    spec.dynamics.jointLimitStiffness = 1e300;
    SimulationOptions o;
    o.duration = 0.5;
    o.initialValues["hip_flexion_r"] = 90 * kDeg;
    o.initialSpeeds["hip_flexion_r"] = 10;  // rad/s, out of the range within 0.01 s
    o.maxWallTime = 0.5;
    const auto start = std::chrono::steady_clock::now();
    const SimulationResult r = simulate(spec, o);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("stalled run: \"%s\" after %.2f s of wall time, %zu rows\n", r.failure.c_str(), wall, r.states.numRows());
    EXPECT_FALSE(r.completed);
    EXPECT_NE(r.failure.find("over the wall-time limit of 0.5 s"), std::string::npos) << r.failure;
    EXPECT_LT(wall, 3.0);
    expectOnlyFiniteRows(r);
}

}  // namespace
}  // namespace sinew::test
