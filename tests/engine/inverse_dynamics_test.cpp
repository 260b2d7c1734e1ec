// Inverse dynamics and its signal processing against analytic answers:
// - the interpolating natural spline (quintic, cubic) against a sine's value,
//   speed and acceleration; the banded fit of 1501 samples;
// - padding by point reflection keeps the end value and slope;
// - the zero-phase Butterworth low-pass has gain 1/2 at its cutoff, ~1 well
//   below it and the 6th-order roll-off above it;
// - forward simulation with an external load: a constant force on a free
//   (sliding) body gives a = F/m - g, and m g holds it still;
// - the inverse dynamics of a motion made by forward simulation (delp1990's
//   leg, every coordinate prescribed, a load on the foot) returns the
//   generalized forces the simulation applied;
// - a follower (a coupled joint with mass) adds its generalized force to the
//   coordinate it follows, as the simulation's prescription must apply it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "inverse/inverse_dynamics.h"
#include "math/natural_spline.h"
#include "math/signal_filter.h"
#include "model/model.h"
#include "model/model_impl.h"
#include "motion/external_loads.h"
#include "simulation/simulation.h"
#include "support/plugins.h"
#include "test_models.h"
#include "support/sine_function.h"

namespace sinew::test {
namespace {

double cell(const Table& t, size_t row, const std::string& column) {
    const int c = t.findColumn(column);
    if (c < 0) throw std::runtime_error("no column '" + column + "'");
    return t.number(row, c);
}

TEST(InverseDynamicsSignals, QuinticSplineGivesASinesSpeedAndAcceleration) {
    // 60 Hz samples of a 1 Hz sine over 2 s (a gait trial's rate and content).
    const Sine f(0.3, 1.0, 1.0, 0.4);
    std::vector<double> t, y;
    for (int i = 0; i <= 120; ++i) {
        t.push_back(i / 60.0);
        y.push_back(f.value(t.back()));
    }
    const NaturalSpline s(5, t, y);
    double worst[3] = {0, 0, 0};
    for (double x = 0.5; x <= 1.5; x += 0.001)
        for (int k = 0; k < 3; ++k)
            worst[k] = std::max(worst[k], std::abs((k ? s.derivative(x, k) : s.value(x)) - (k ? f.derivative(x, k) : f.value(x))) /
                                              std::pow(2 * M_PI, k));
    std::printf("quintic spline of a sine at 60 Hz: errors %.2g, %.2g, %.2g (value, speed/w, acceleration/w^2)\n",
                worst[0], worst[1], worst[2]);
    EXPECT_LT(worst[0], 1e-9);
    EXPECT_LT(worst[1], 1e-8);
    EXPECT_LT(worst[2], 1e-6);
    for (size_t i = 0; i < t.size(); ++i) EXPECT_NEAR(s.value(t[i]), y[i], 1e-12);
    // Natural at the ends: third and fourth derivatives vanish there.
    EXPECT_NEAR(s.derivative(t.front(), 3), 0.0, 1e-6);
    EXPECT_NEAR(s.derivative(t.back(), 4), 0.0, 1e-4);
}

TEST(InverseDynamicsSignals, CubicSplineOfAForcePlateRecord) {
    // 1501 samples at 600 Hz (subject01's ground reactions): the banded system stays exact.
    const Sine f(700.0, 500.0, 1.3, 0.1);
    std::vector<double> t, y;
    for (int i = 0; i <= 1500; ++i) {
        t.push_back(i / 600.0);
        y.push_back(f.value(t.back()));
    }
    const NaturalSpline s(3, t, y);
    double worst = 0;
    for (double x = 0.2; x <= 2.3; x += 0.0007) worst = std::max(worst, std::abs(s.value(x) - f.value(x)));
    EXPECT_LT(worst, 1e-8 * 500);
    EXPECT_NEAR(s.derivative(1.0, 1), f.derivative(1.0, 1), 1e-6 * 500 * 2 * M_PI * 1.3);
}

TEST(InverseDynamicsSignals, PaddingReflectsAboutTheEnds) {
    const std::vector<double> x = {1.0, 2.0, 4.0, 7.0, 11.0};
    const std::vector<double> p = padByReflection(x, 2);
    const std::vector<double> want = {-2.0, 0.0, 1.0, 2.0, 4.0, 7.0, 11.0, 15.0, 18.0};
    ASSERT_EQ(p.size(), want.size());
    for (size_t i = 0; i < p.size(); ++i) EXPECT_DOUBLE_EQ(p[i], want[i]) << i;
    // A pad longer than the signal reflects again, to the asked length.
    EXPECT_EQ(padByReflection(x, 7).size(), x.size() + 14);
}

// Gain of the filter at frequency f: the amplitude of a long sine in the middle.
double gainAt(double f, double fc, double dt) {
    std::vector<double> x;
    const int n = 6000;
    for (int i = 0; i < n; ++i) x.push_back(std::sin(2 * M_PI * f * i * dt));
    const std::vector<double> padded = padByReflection(x, n / 2);
    const std::vector<double> y = lowpassButterworth(padded, dt, fc).values;
    double num = 0, den = 0;  // least-squares amplitude against the input over the middle
    for (int i = n / 4; i < 3 * n / 4; ++i) {
        num += y[n / 2 + i] * x[i];
        den += x[i] * x[i];
    }
    return num / den;
}

TEST(InverseDynamicsSignals, ButterworthHasHalfGainAtTheCutoff) {
    const double dt = 1.0 / 60.0, fc = 6.0;
    const double g = gainAt(fc, fc, dt), low = gainAt(0.6, fc, dt), high = gainAt(18.0, fc, dt);
    std::printf("zero-phase 3rd-order Butterworth, 6 Hz at 60 Hz: gain %.5f at fc, %.7f at fc/10, %.2e at 3 fc\n", g,
                low, high);
    EXPECT_NEAR(g, 0.5, 2e-3);
    EXPECT_NEAR(low, 1.0, 1e-5);
    // |H|^2 = 1 / (1 + (tan(pi f dt) / tan(pi fc dt))^6) with the bilinear transform's warping.
    const double r = std::tan(M_PI * 18.0 * dt) / std::tan(M_PI * fc * dt);
    EXPECT_NEAR(high, 1.0 / (1.0 + std::pow(r, 6)), 2e-4);
    // A cutoff above half the sampling rate is lowered to 0.49 of it.
    EXPECT_NEAR(lowpassButterworth(std::vector<double>(10, 1.0), dt, 40.0).cutoff, 0.49 * 60.0, 1e-12);
}

// A box on a vertical slider under gravity.
ModelSpec slidingBox(double mass) {
    ModelSpec spec;
    spec.name = "box";
    SegmentSpec box;
    box.name = "box";
    box.mass = mass;
    box.massCenter = {0.1, 0.0, 0.0};
    box.inertia = {0.01, 0.01, 0.01, 0, 0, 0};
    spec.segments.push_back(box);
    JointSpec j;
    j.name = "slide";
    j.parent = "ground";
    j.child = "box";
    CoordinateSpec c;
    c.name = "box_ty";
    c.motion = MotionType::Translational;
    c.rangeMin = -100;
    c.rangeMax = 100;
    j.coordinates.push_back(c);
    for (int k = 0; k < 6; ++k) {
        j.transform[k].axis = {k % 3 == 0 ? 1.0 : 0.0, k % 3 == 1 ? 1.0 : 0.0, k % 3 == 2 ? 1.0 : 0.0};
        j.transform[k].function = FunctionSpec::constant(0.0);
    }
    j.transform[4].coordinate = "box_ty";
    j.transform[4].function = FunctionSpec::identity();
    spec.joints.push_back(j);
    spec.dynamics.jointLimitStiffness = 0.0;
    return spec;
}

// One constant force (one data row) on `body`, at `point` in that body, plus a torque.
std::shared_ptr<const ExternalLoads> constantLoad(const std::string& body, std::array<double, 3> force,
                                                  std::array<double, 3> point, std::array<double, 3> torque,
                                                  std::vector<double> times = {0.0}) {
    MotionTable data;
    data.file = "loads.mot";
    data.labels = {"f_vx", "f_vy", "f_vz", "f_px", "f_py", "f_pz", "f_tx", "f_ty", "f_tz"};
    for (double t : times) {
        data.time.push_back(t);
        data.rows.push_back({force[0], force[1], force[2], point[0], point[1], point[2], torque[0], torque[1], torque[2]});
        data.lines.push_back(static_cast<int>(data.lines.size()) + 2);
    }
    ExternalForceSpec f;
    f.name = "push";
    f.appliedToBody = body;
    f.forceExpressedIn = "ground";
    f.pointExpressedIn = body;
    f.forceIdentifier = "f_v";
    f.pointIdentifier = "f_p";
    f.torqueIdentifier = "f_t";
    f.where = {"loads.xml", 3};
    return std::make_shared<const ExternalLoads>("loads.xml", std::vector<ExternalForceSpec>{f}, std::move(data));
}

TEST(ExternalLoads, ConstantForceAcceleratesAFreeBodyAndMgHoldsIt) {
    const double m = 2.0, g = 9.80665;
    for (double k : {1.0, 3.0}) {
        SimulationOptions o;
        o.duration = 0.5;
        o.reportInterval = 0.1;
        o.accuracy = 1e-8;
        o.externalLoads = constantLoad("box", {0.0, k * m * g, 0.0}, {0.1, 0.0, 0.0}, {0.0, 0.0, 0.0});
        const SimulationResult r = simulate(slidingBox(m), o);
        ASSERT_TRUE(r.completed) << r.failure;
        const double a = (k - 1.0) * g;  // F/m - g
        for (size_t row = 0; row < r.states.numRows(); ++row) {
            const double t = cell(r.states, row, "time");
            EXPECT_NEAR(cell(r.states, row, "box_ty"), 0.5 * a * t * t, 1e-9) << "k " << k << " t " << t;
        }
    }
}

TEST(ExternalLoads, BadInputNamesTheForce) {
    // No such body.
    const Model model(slidingBox(1.0));
    try {
        InverseDynamicsSolver solver(model, constantLoad("femur", {0, 1, 0}, {0, 0, 0}, {0, 0, 0}));
        FAIL() << "expected ModelError";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("loads.xml:3"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("femur"), std::string::npos) << e.what();
    }
    // An identifier that names no columns.
    MotionTable data;
    data.file = "grf.mot";
    data.labels = {"a_x", "a_y", "a_z"};
    data.time = {0.0};
    data.rows = {{1, 2, 3}};
    ExternalForceSpec f;
    f.name = "right";
    f.appliedToBody = "box";
    f.forceIdentifier = "ground_force_v";
    f.where = {"grf.xml", 7};
    try {
        const ExternalLoads loads("grf.xml", {f}, data);
        FAIL() << "expected ModelError";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("grf.xml:7"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("ground_force_v"), std::string::npos) << e.what();
    }
}

TEST(ExternalLoads, InverseDynamicsOfAHeldBodyIsTheLoadsDeficit) {
    // The box at rest: the slider must carry m g minus the load's vertical force.
    const double m = 2.0, g = 9.80665;
    const Model model(slidingBox(m));
    InverseDynamicsSolver solver(model, constantLoad("box", {5.0, 4.0, 0.0}, {0.3, 0.2, 0.0}, {0.0, 0.0, 2.0}));
    std::vector<double> tau;
    solver.solve(0.0, {0.0}, {0.0}, {0.0}, tau);
    EXPECT_NEAR(tau[0], m * g - 4.0, 1e-12);
    solver.solve(0.0, {0.0}, {0.0}, {1.5}, tau);
    EXPECT_NEAR(tau[0], m * (g + 1.5) - 4.0, 1e-12);
}

TEST(InverseDynamics, MotionOfAForwardSimulationGivesBackItsGeneralizedForces) {
    loadBuildPlugins();
    ModelSpec spec = delp1990Spec();
    spec.muscles.clear();
    spec.groups.clear();
    spec.dynamics.jointLimitStiffness = 0.0;
    const Model kinematics(spec);
    SimulationOptions o;
    o.duration = 0.4;
    o.reportInterval = 0.002;
    o.accuracy = 1e-9;
    std::map<std::string, std::shared_ptr<const Sine>> sines;
    int k = 0;
    for (const ModelCoordinate& c : kinematics.coordinates()) {
        const bool rot = c.motion == MotionType::Rotational;
        const double mid = 0.5 * (c.rangeMin + c.rangeMax);
        auto s = std::make_shared<Sine>(c.clamped ? mid : c.defaultValue, rot ? 0.3 : 0.02, 1.0 + 0.37 * k, 0.2 * k);
        sines[c.name] = s;
        o.prescribed[c.name] = s;
        ++k;
    }
    // A load on the foot that changes over time (cubic spline of 41 rows).
    std::vector<double> times;
    for (int i = 0; i <= 40; ++i) times.push_back(i * 0.01);
    o.externalLoads = constantLoad("calcn_r", {30.0, 400.0, -20.0}, {0.05, -0.02, 0.01}, {1.0, 2.0, 3.0}, times);
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;

    // 1. The solver at the exact q, q', q'' of the prescriptions.
    InverseDynamicsSolver solver(kinematics, o.externalLoads);
    const size_t nc = kinematics.coordinates().size();
    std::vector<double> q(nc), u(nc), a(nc), tau;
    double worstExact = 0, largest = 0;
    for (size_t row = 0; row < r.prescribedForces.numRows(); ++row) {
        const double t = cell(r.prescribedForces, row, "time");
        for (size_t c = 0; c < nc; ++c) {
            const Sine& s = *sines[kinematics.coordinates()[c].name];
            q[c] = s.value(t);
            u[c] = s.derivative(t, 1);
            a[c] = s.derivative(t, 2);
        }
        solver.solve(t, q, u, a, tau);
        for (size_t c = 0; c < nc; ++c) {
            const ModelCoordinate& mc = kinematics.coordinates()[c];
            const double want =
                cell(r.prescribedForces, row, mc.name + (mc.motion == MotionType::Rotational ? "_moment" : "_force"));
            worstExact = std::max(worstExact, std::abs(tau[c] - want));
            largest = std::max(largest, std::abs(want));
        }
    }
    // 2. The whole pipeline on the simulated states (splined, not filtered).
    MotionTable motion;
    motion.file = "simulated.sto";
    for (const ModelCoordinate& c : kinematics.coordinates()) motion.labels.push_back(c.name);
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        motion.time.push_back(cell(r.states, row, "time"));
        std::vector<double> v;
        for (const ModelCoordinate& c : kinematics.coordinates()) v.push_back(cell(r.states, row, c.name));
        motion.rows.push_back(v);
        motion.lines.push_back(static_cast<int>(row) + 8);
    }
    InverseDynamicsOptions io;
    io.externalLoads = o.externalLoads;
    io.startTime = 0.05;
    io.endTime = 0.35;
    const Table id = inverseDynamics(kinematics, motion, io);
    ASSERT_GT(id.numRows(), 140u);
    double worstSplined = 0;
    for (size_t row = 0; row < id.numRows(); ++row) {
        const double t = id.number(row, 0);
        const size_t at = static_cast<size_t>(std::lround(t / o.reportInterval));
        ASSERT_NEAR(cell(r.prescribedForces, at, "time"), t, 1e-12);
        for (size_t c = 1; c < id.numColumns(); ++c)
            worstSplined = std::max(worstSplined,
                                    std::abs(id.number(row, c) - cell(r.prescribedForces, at, id.column(c).name)));
    }
    std::printf("ID of a simulated motion (delp1990, %zu coordinates, foot load): |tau - applied| <= %.3g N m at "
                "the exact q, q', q''; %.3g N m through the splines (largest %.4g N m)\n",
                nc, worstExact, worstSplined, largest);
    EXPECT_LT(worstExact, 1e-7 * largest);
    EXPECT_LT(worstSplined, 1e-4 * largest);
    EXPECT_GT(largest, 50.0);
}

// A coupled joint with mass (a follower mobilizer, as a URDF mimic joint or a
// patella body): the independent coordinate's generalized force includes the
// follower's (virtual work with q_follower = q_independent), which is what a
// forward simulation prescribing that coordinate has to apply.
TEST(InverseDynamics, FollowerAddsItsForceToTheCoordinateItFollows) {
    ModelSpec spec = mimicArmModel();
    spec.muscles.clear();
    spec.groups.clear();
    spec.dynamics.jointLimitStiffness = 0.0;
    const Model kinematics(spec);
    ASSERT_FALSE(kinematics.impl().followers.empty());
    SimulationOptions o;
    o.duration = 0.2;
    o.reportInterval = 0.01;
    o.accuracy = 1e-10;
    std::vector<std::shared_ptr<const Sine>> sines;
    for (size_t c = 0; c < kinematics.coordinates().size(); ++c) {
        sines.push_back(std::make_shared<Sine>(0.1, 0.4, 1.5 + c, 0.3 * c));
        o.prescribed[kinematics.coordinates()[c].name] = sines.back();
    }
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    InverseDynamicsSolver solver(kinematics);
    const size_t nc = kinematics.coordinates().size();
    std::vector<double> q(nc), u(nc), a(nc), tau;
    double worst = 0, largest = 0;
    for (size_t row = 0; row < r.prescribedForces.numRows(); ++row) {
        const double t = cell(r.prescribedForces, row, "time");
        for (size_t c = 0; c < nc; ++c) {
            q[c] = sines[c]->value(t);
            u[c] = sines[c]->derivative(t, 1);
            a[c] = sines[c]->derivative(t, 2);
        }
        solver.solve(t, q, u, a, tau);
        for (size_t c = 0; c < nc; ++c) {
            const ModelCoordinate& mc = kinematics.coordinates()[c];
            const double want =
                cell(r.prescribedForces, row, mc.name + (mc.motion == MotionType::Rotational ? "_moment" : "_force"));
            worst = std::max(worst, std::abs(tau[c] - want));
            largest = std::max(largest, std::abs(want));
        }
    }
    std::printf("follower model: |tau - applied| <= %.3g (largest %.4g)\n", worst, largest);
    EXPECT_LT(worst, 1e-6 * largest);
    EXPECT_GT(largest, 0.5);
}

}  // namespace
}  // namespace sinew::test
