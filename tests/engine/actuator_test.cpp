// Non-muscle actuators in forward dynamics (engine/actuator, spec/actuator_spec.h),
// against closed forms:
// - a CoordinateActuator at constant control on a free hinge of inertia I turns
//   it by q = (F u / I) t^2 / 2, and its control is clamped to [min, max];
// - a PointActuator pushing a box on a slider moves it by (F u . x / m) t^2 / 2,
//   in the body's or ground's axes;
// - a TorqueActuator between two hinged bodies: +T on A, -T on B, so
//   qA = T t^2 / (2 IA), qA + qB = -T t^2 / (2 IB), total angular momentum 0;
// - refusals (unknown coordinate or body, zero, negative or NaN optimal force,
//   min_control > max_control, an excitation for no muscle or actuator) name
//   file, line and element before any integration;
// - .osim and YAML write -> read keep every actuator and prescribed control.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "actuator/actuator_forces.h"
#include "model/model_impl.h"
#include "muscle/workspace.h"
#include "plugin/registry.h"
#include "simulation/excitation.h"
#include "simulation/simulation.h"
#include "spec/model_error.h"
#include "spec/validate.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

double cell(const Table& t, size_t row, const std::string& column) {
    const int c = t.findColumn(column);
    if (c < 0) throw std::runtime_error("no column '" + column + "'");
    return t.number(row, c);
}

TransformAxisSpec axis(Vec3d a, const std::string& coordinate = "") {
    TransformAxisSpec t;
    t.axis = a;
    t.coordinate = coordinate;
    t.function = coordinate.empty() ? FunctionSpec::constant(0) : FunctionSpec::identity();
    return t;
}

CoordinateSpec freeCoordinate(const std::string& name, MotionType motion = MotionType::Rotational) {
    CoordinateSpec c;
    c.name = name;
    c.motion = motion;
    c.rangeMin = -1e3;
    c.rangeMax = 1e3;
    c.clamped = false;  // no limit springs
    return c;
}

// A joint with all six axes constant but `moving` (0..2 rotations, 3..5 translations) on `coordinate`.
JointSpec joint(const std::string& name, const std::string& parent, const std::string& child, int moving,
                const CoordinateSpec& coordinate) {
    JointSpec j;
    j.name = name;
    j.parent = parent;
    j.child = child;
    j.transform = {axis({0, 0, 1}), axis({1, 0, 0}), axis({0, 1, 0}),
                   axis({1, 0, 0}), axis({0, 1, 0}), axis({0, 0, 1})};
    j.transform[moving].coordinate = coordinate.name;
    j.transform[moving].function = FunctionSpec::identity();
    j.coordinates.push_back(coordinate);
    return j;
}

SegmentSpec body(const std::string& name, double mass, std::array<double, 6> inertia) {
    SegmentSpec s;
    s.name = name;
    s.mass = mass;
    s.inertia = inertia;
    return s;
}

ModelSpec bare(const std::string& name) {
    ModelSpec spec;
    spec.name = name;
    spec.sourceFile = name + ".yaml";
    spec.gravity = {0, 0, 0};
    spec.dynamics.jointDamping = 0.0;
    return spec;
}

// A wheel of inertia I about z on a hinge to ground, driven by a CoordinateActuator.
constexpr double kI = 0.3, kF = 5.0;
ModelSpec hinge(double minControl = -std::numeric_limits<double>::infinity(),
                double maxControl = std::numeric_limits<double>::infinity()) {
    ModelSpec spec = bare("hinge");
    spec.segments.push_back(body("wheel", 2.0, {0.2, 0.25, kI, 0, 0, 0}));
    spec.joints.push_back(joint("pin", "ground", "wheel", 0, freeCoordinate("theta")));
    ActuatorSpec a;
    a.name = "motor";
    a.kind = ActuatorKind::Coordinate;
    a.coordinate = "theta";
    a.optimalForce = kF;
    a.minControl = minControl;
    a.maxControl = maxControl;
    a.where = {"hinge.yaml", 7};
    spec.actuators.push_back(a);
    return spec;
}

SimulationOptions run(double duration, std::map<std::string, double> u) {
    SimulationOptions o;
    o.duration = duration;
    o.reportInterval = duration / 4;
    o.accuracy = 1e-10;
    for (const auto& [name, v] : u) o.excitations[name] = makeConstant(v);
    return o;
}

TEST(CoordinateActuator, TurnsAFreeHingeAsTheClosedForm) {
    const SimulationResult r = simulate(hinge(), run(1.0, {{"motor", 0.4}}));
    ASSERT_TRUE(r.completed) << r.failure;
    for (size_t row = 0; row < r.states.numRows(); ++row) {
        const double t = cell(r.states, row, "time");
        EXPECT_NEAR(cell(r.states, row, "theta"), kF * 0.4 / kI * t * t / 2, 1e-9) << t;
        EXPECT_NEAR(cell(r.states, row, "theta_u"), kF * 0.4 / kI * t, 1e-9) << t;
        EXPECT_DOUBLE_EQ(cell(r.actuators, row, "motor.control"), 0.4);
        EXPECT_DOUBLE_EQ(cell(r.actuators, row, "motor.actuation"), kF * 0.4);
    }
    // Negative controls push the other way (unbounded by default).
    const SimulationResult back = simulate(hinge(), run(1.0, {{"motor", -2.0}}));
    EXPECT_NEAR(cell(back.states, back.states.numRows() - 1, "theta"), -kF * 2.0 / kI / 2, 1e-9);
}

TEST(CoordinateActuator, ClampsItsControlToMinAndMaxControl) {
    const SimulationResult hi = simulate(hinge(-0.2, 0.25), run(1.0, {{"motor", 0.9}}));
    ASSERT_TRUE(hi.completed) << hi.failure;
    const size_t last = hi.states.numRows() - 1;
    EXPECT_NEAR(cell(hi.states, last, "theta"), kF * 0.25 / kI / 2, 1e-9);
    EXPECT_DOUBLE_EQ(cell(hi.actuators, last, "motor.control"), 0.25);
    const SimulationResult lo = simulate(hinge(-0.2, 0.25), run(1.0, {{"motor", -3.0}}));
    EXPECT_NEAR(cell(lo.states, last, "theta"), -kF * 0.2 / kI / 2, 1e-9);
    // A control over time crossing the bound: u = 2t clamped at 0.25 from t = 0.125:
    // theta(1) = F/I (integral of the clamped u twice) = F/I [ (2/6) tc^3 + 0.25 (1 - tc)^2 / 2 + 0.25 tc^2 ... ]
    SimulationOptions o = run(1.0, {});
    o.excitations["motor"] = makeFunction(FunctionSpec::linear(2.0, 0.0));
    const SimulationResult ramp = simulate(hinge(-0.2, 0.25), o);
    ASSERT_TRUE(ramp.completed) << ramp.failure;
    const double tc = 0.125, a = kF / kI;
    // theta(1) for theta'' = a min(2t, 0.25): up to tc, theta = a t^3 / 3; after, constant acceleration.
    const double q = a * tc * tc * tc / 3, w = a * tc * tc;
    const double expected = q + w * (1 - tc) + a * 0.25 * (1 - tc) * (1 - tc) / 2;
    EXPECT_NEAR(cell(ramp.states, last, "theta"), expected, 1e-7);
}

TEST(CoordinateActuator, ThePrescribedControlIsTheDefaultAndAnExcitationOverridesIt) {
    ModelSpec spec = hinge();
    ControlSpec c;
    c.target = "motor";
    c.function = FunctionSpec::constant(0.6);
    spec.controls.push_back(c);
    const SimulationResult byModel = simulate(spec, run(1.0, {}));
    EXPECT_NEAR(cell(byModel.states, byModel.states.numRows() - 1, "theta"), kF * 0.6 / kI / 2, 1e-9);
    const SimulationResult byRun = simulate(spec, run(1.0, {{"motor", 0.1}}));
    EXPECT_NEAR(cell(byRun.states, byRun.states.numRows() - 1, "theta"), kF * 0.1 / kI / 2, 1e-9);
}

TEST(CoordinateActuator, OneModelRunsDifferentControls) {
    const ModelSpec spec = hinge();
    SimulationOptions o = run(0.5, {{"motor", 0.3}});
    const Model model(spec, simulationModelOptions(o));
    Workspace workspace(model);
    for (double u : {0.3, -0.7, 0.0, 1.5}) {
        o.excitations["motor"] = makeConstant(u);
        const SimulationResult r = simulate(model, workspace, o);
        EXPECT_NEAR(cell(r.states, r.states.numRows() - 1, "theta"), kF * u / kI * 0.25 / 2, 1e-9) << u;
    }
}

// A box of mass m on a slider along ground x.
constexpr double kM = 3.0;
ModelSpec slider(Vec3d direction, bool forceIsGlobal) {
    ModelSpec spec = bare("slider");
    spec.segments.push_back(body("box", kM, {0.1, 0.1, 0.1, 0, 0, 0}));
    // The box's frame is turned 90 deg about z in the joint, so that its axes are not ground's.
    JointSpec j = joint("rail", "ground", "box", 3, freeCoordinate("x", MotionType::Translational));
    j.frameInChild.orientation = {0, 0, M_PI / 2};
    spec.joints.push_back(j);
    ActuatorSpec a;
    a.name = "push";
    a.kind = ActuatorKind::Point;
    a.body = "box";
    a.point = {0.05, 0.2, 0};
    a.direction = direction;
    a.forceIsGlobal = forceIsGlobal;
    a.optimalForce = 10.0;
    spec.actuators.push_back(a);
    return spec;
}

TEST(PointActuator, PushesABoxOnASliderAsFOverM) {
    // In ground's axes: the x part of the (made unit) direction (1, 1, 0) drives the slider.
    const SimulationResult global = simulate(slider({1, 1, 0}, true), run(1.0, {{"push", 0.5}}));
    ASSERT_TRUE(global.completed) << global.failure;
    const size_t last = global.states.numRows() - 1;
    EXPECT_NEAR(cell(global.states, last, "x"), 10.0 * 0.5 / std::sqrt(2.0) / kM / 2, 1e-9);
    // In the box's axes: X_child is turned +90 deg about z (the box's frame is
    // the joint's M turned by its inverse), so the box's -y... found from the
    // rotation itself: ground x = R_GB^T applied to the box's axes.
    // The box's frame B relative to the joint frame M: X_BM rotates +90 deg
    // about z, so R_GB = R_GM R_MB = Rz(-90): box y points along ground +x.
    const SimulationResult local = simulate(slider({0, 1, 0}, false), run(1.0, {{"push", 0.5}}));
    ASSERT_TRUE(local.completed) << local.failure;
    EXPECT_NEAR(std::abs(cell(local.states, last, "x")), 10.0 * 0.5 / kM / 2, 1e-9);
    // The box's x points across the rail: no motion.
    const SimulationResult across = simulate(slider({1, 0, 0}, false), run(1.0, {{"push", 0.5}}));
    EXPECT_NEAR(cell(across.states, last, "x"), 0.0, 1e-12);
}

// Two wheels on one z axis: A on ground, B on A, both centred on the axis.
constexpr double kIA = 0.2, kIB = 0.05, kT = 3.0;
ModelSpec twoWheels(bool torqueIsGlobal) {
    ModelSpec spec = bare("wheels");
    spec.segments.push_back(body("a", 1.0, {0.1, 0.1, kIA, 0, 0, 0}));
    spec.segments.push_back(body("b", 1.0, {0.1, 0.1, kIB, 0, 0, 0}));
    spec.joints.push_back(joint("pa", "ground", "a", 0, freeCoordinate("qa")));
    spec.joints.push_back(joint("pb", "a", "b", 0, freeCoordinate("qb")));
    ActuatorSpec t;
    t.name = "twist";
    t.kind = ActuatorKind::Torque;
    t.bodyA = "a";
    t.bodyB = "b";
    t.axis = {0, 0, 2};
    t.torqueIsGlobal = torqueIsGlobal;
    spec.actuators.push_back(t);
    return spec;
}

TEST(TorqueActuator, ActsAndReactsBetweenTwoBodies) {
    for (bool global : {true, false}) {
        const SimulationResult r = simulate(twoWheels(global), run(1.0, {{"twist", kT}}));
        ASSERT_TRUE(r.completed) << r.failure;
        for (size_t row = 0; row < r.states.numRows(); ++row) {
            const double t = cell(r.states, row, "time");
            const double qa = cell(r.states, row, "qa"), qb = cell(r.states, row, "qb");
            EXPECT_NEAR(qa, kT / kIA * t * t / 2, 1e-9) << t;
            EXPECT_NEAR(qa + qb, -kT / kIB * t * t / 2, 1e-9) << t;
            // Angular momentum about z: IA wA + IB (wA + wB) = 0 throughout.
            const double wa = cell(r.states, row, "qa_u"), wb = cell(r.states, row, "qb_u");
            EXPECT_NEAR(kIA * wa + kIB * (wa + wb), 0.0, 1e-9) << t;
        }
    }
}

// ---------------------------------------------------------------------------
// Refusals, before any integration.

std::string errorOf(const ModelSpec& spec) {
    try {
        validateModelSpec(spec);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

TEST(ActuatorRefusals, NameFileLineAndElement) {
    const auto expectRefused = [](ModelSpec spec, const std::string& words) {
        const std::string e = errorOf(spec);
        EXPECT_NE(e.find("hinge.yaml"), std::string::npos) << e;
        EXPECT_NE(e.find("7"), std::string::npos) << e;
        EXPECT_NE(e.find("coordinate actuator 'motor'"), std::string::npos) << e;
        EXPECT_NE(e.find(words), std::string::npos) << e;
    };
    ModelSpec s = hinge();
    s.actuators[0].coordinate = "phi";
    expectRefused(s, "coordinate 'phi' is not a coordinate of the model");
    for (double f : {0.0, -2.0, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
        s = hinge();
        s.actuators[0].optimalForce = f;
        expectRefused(s, "optimal_force must be finite and > 0");
    }
    expectRefused(hinge(1.0, 0.5), "min_control (1) must not exceed max_control (0.5)");
    s = hinge();
    s.actuators[0].kind = ActuatorKind::Point;
    s.actuators[0].body = "wheel_typo";
    const std::string e = errorOf(s);
    EXPECT_NE(e.find("point actuator 'motor'"), std::string::npos) << e;
    EXPECT_NE(e.find("body 'wheel_typo' is not a segment of the model"), std::string::npos) << e;
    s = twoWheels(true);
    s.actuators[0].bodyB = "c";
    EXPECT_NE(errorOf(s).find("bodyB 'c' is not a segment"), std::string::npos) << errorOf(s);
    s = hinge();
    s.actuators[0].name = "wheel_motor";
    ControlSpec c;
    c.target = "nothing";
    c.function = FunctionSpec::constant(1);
    c.where = {"hinge.yaml", 9};
    s.controls.push_back(c);
    EXPECT_NE(errorOf(s).find("'nothing' is neither a muscle nor an actuator"), std::string::npos) << errorOf(s);
}

TEST(ActuatorRefusals, AnExcitationForNoMuscleOrActuatorBeforeTheRun) {
    try {
        simulate(hinge(), run(1.0, {{"motr", 0.2}}));
        FAIL() << "an excitation of no actuator was accepted";
    } catch (const ModelError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("hinge.yaml"), std::string::npos) << w;
        EXPECT_NE(w.find("'motr'"), std::string::npos) << w;
        EXPECT_NE(w.find("no muscle or actuator"), std::string::npos) << w;
    }
}

TEST(ActuatorRefusals, ControlsOutsideTheirRangeOnTheCommandLine) {
    EXPECT_THROW(parseControl("0.6", -0.5, 0.5), ModelError);
    EXPECT_THROW(parseControl("sin:0:0.7:1", -0.5, 0.5), ModelError);
    EXPECT_NO_THROW(parseControl("-40", -std::numeric_limits<double>::infinity(), 1.0));
    EXPECT_THROW(parseExcitation("1.2"), ModelError);  // muscles keep [0, 1]
}

// ---------------------------------------------------------------------------
// Round trips through the .osim and YAML writers.

ModelSpec everyKind() {
    ModelSpec spec = twoWheels(false);
    spec.segments.push_back(body("box", kM, {0.1, 0.1, 0.1, 0, 0, 0}));
    spec.joints.push_back(joint("rail", "ground", "box", 3, freeCoordinate("x", MotionType::Translational)));
    spec.actuators.push_back(slider({0.3, 1, 0}, true).actuators[0]);
    spec.actuators.back().pointIsGlobal = true;
    spec.actuators.push_back(hinge(-0.5, 2.0).actuators[0]);
    spec.actuators.back().coordinate = "qb";
    spec.actuators.back().optimalForce = 123.25;
    ActuatorSpec free = spec.actuators[0];
    free.name = "lonely";
    free.bodyB.clear();
    free.torqueIsGlobal = true;
    spec.actuators.push_back(free);
    ControlSpec c;
    c.target = "motor";
    c.controller = "ramp_up";
    c.function = FunctionSpec::piecewiseLinear({0, 0.5, 1}, {0, 1.5, 0.25});
    spec.controls.push_back(c);
    return spec;
}

void expectSameActuators(const ModelSpec& a, const ModelSpec& b) {
    ASSERT_EQ(a.actuators.size(), b.actuators.size());
    for (size_t i = 0; i < a.actuators.size(); ++i) {
        const ActuatorSpec &x = a.actuators[i], &y = b.actuators[i];
        EXPECT_EQ(x.name, y.name);
        EXPECT_EQ(x.kind, y.kind) << x.name;
        EXPECT_EQ(x.optimalForce, y.optimalForce) << x.name;
        EXPECT_EQ(x.minControl, y.minControl) << x.name;
        EXPECT_EQ(x.maxControl, y.maxControl) << x.name;
        EXPECT_EQ(x.coordinate, y.coordinate) << x.name;
        EXPECT_EQ(x.body, y.body) << x.name;
        EXPECT_EQ(x.point, y.point) << x.name;
        EXPECT_EQ(x.direction, y.direction) << x.name;
        EXPECT_EQ(x.pointIsGlobal, y.pointIsGlobal) << x.name;
        EXPECT_EQ(x.forceIsGlobal, y.forceIsGlobal) << x.name;
        EXPECT_EQ(x.bodyA, y.bodyA) << x.name;
        EXPECT_EQ(x.bodyB, y.bodyB) << x.name;
        EXPECT_EQ(x.axis, y.axis) << x.name;
        EXPECT_EQ(x.torqueIsGlobal, y.torqueIsGlobal) << x.name;
    }
    ASSERT_EQ(a.controls.size(), b.controls.size());
    for (size_t i = 0; i < a.controls.size(); ++i) {
        EXPECT_EQ(a.controls[i].target, b.controls[i].target);
        EXPECT_EQ(a.controls[i].controller, b.controls[i].controller);
        EXPECT_EQ(a.controls[i].function.kind, b.controls[i].function.kind);
        EXPECT_EQ(a.controls[i].function.x, b.controls[i].function.x);
        EXPECT_EQ(a.controls[i].function.y, b.controls[i].function.y);
    }
}

TEST(ActuatorRoundTrip, OsimAndYamlKeepEveryActuatorAndControl) {
    loadBuildPlugins();
    const ModelSpec spec = everyKind();
    validateModelSpec(spec);
    for (const char* ext : {".osim", ".yaml"}) {
        const std::string path = ::testing::TempDir() + "/actuators_round_trip" + ext;
        writeModelFile(spec, path);
        const ModelSpec back = readModelFile(path);
        SCOPED_TRACE(ext);
        expectSameActuators(spec, back);
        // And the model read back runs as the original does.
        const SimulationResult r0 = simulate(spec, run(0.5, {{"twist", 1.0}, {"push", 2.0}, {"lonely", -1.0}}));
        const SimulationResult r1 = simulate(back, run(0.5, {{"twist", 1.0}, {"push", 2.0}, {"lonely", -1.0}}));
        ASSERT_TRUE(r0.completed && r1.completed);
        for (const char* q : {"qa", "qb", "x"})
            EXPECT_NEAR(cell(r0.states, 4, q), cell(r1.states, 4, q), 1e-12) << q;
        EXPECT_NEAR(cell(r0.actuators, 2, "motor.control"), 0.75, 1e-12);  // the ramp at 0.25 s, within [-0.5, 2]
    }
}

}  // namespace
}  // namespace sinew::test
