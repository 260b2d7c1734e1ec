// Contact and passive force elements (engine/model/force_elements.h) against
// closed forms and integrations written here:
// - a sphere dropped on a half-space (HuntCrossleyForce) rests where the Hertz
//   force equals its weight: Simbody's (and so OpenSim's) convention gives two
//   surfaces of the same stiffness E the effective modulus E/2^(3/2), so
//   f = (4/3) sqrt(R) (E / 2^(3/2)) x^(3/2) and the rest penetration is
//   x = (m g / ((4/3) sqrt(R) E / 2^(3/2)))^(2/3);
// - the coefficient of restitution of an impact at v0 equals the one of the 1-d
//   impact ODE m x'' = -k x^(3/2) (1 + (3/2) c x') integrated here (RK4), and is
//   1 - c v0 to first order (Hunt & Crossley 1975);
// - the same drop with SmoothSphereHalfSpaceForce rests where its smoothed
//   Hertz force (SimTK::SmoothSphereHalfSpaceForce's formula, solved here by
//   bisection) equals the weight;
// - a rotational bushing on a pin and a point-to-point spring on a slider
//   oscillate at sqrt(k / I) and sqrt(k / m);
// - CoordinateLimitForce's moment is OpenSim's formula (written out here from
//   CoordinateLimitForce.cpp with its file units, degrees), and its potential's
//   slope is minus the moment;
// - bad input is refused before integration: unknown segment and geometry,
//   negative stiffness and radius, NaN.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>

#include "model/model_impl.h"
#include "simulation/simulation.h"
#include "spec/validate.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kG = 9.80665;
constexpr double kDeg = M_PI / 180.0;

std::string sci(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3e", v);
    return buf;
}

double cell(const Table& t, size_t row, const std::string& column) {
    const int c = t.findColumn(column);
    if (c < 0) throw std::runtime_error("no column '" + column + "'");
    return t.number(row, c);
}

// A ball of mass m on a vertical slider (coordinate "height", its centre's y),
// a sphere of radius R on it and a floor half-space y < 0.
ModelSpec ballOnSlider(double m, double R, double height) {
    ModelSpec spec;
    spec.name = "ball";
    SegmentSpec ball;
    ball.name = "ball";
    ball.mass = m;
    ball.inertia = {0.4 * m * R * R, 0.4 * m * R * R, 0.4 * m * R * R, 0, 0, 0};
    spec.segments.push_back(ball);
    JointSpec j;
    j.name = "slider";
    j.parent = "ground";
    j.child = "ball";
    CoordinateSpec c;
    c.name = "height";
    c.motion = MotionType::Translational;
    c.defaultValue = height;
    c.rangeMin = -10;
    c.rangeMax = 10;
    c.clamped = false;
    j.coordinates.push_back(c);
    j.transform[0].axis = {1, 0, 0};
    j.transform[1].axis = {0, 1, 0};
    j.transform[2].axis = {0, 0, 1};
    j.transform[3].axis = {1, 0, 0};
    j.transform[4].axis = {0, 1, 0};
    j.transform[4].coordinate = "height";
    j.transform[4].function = FunctionSpec::identity();
    j.transform[5].axis = {0, 0, 1};
    for (auto& t : j.transform)
        if (t.coordinate.empty()) t.function = FunctionSpec::constant(0.0);
    spec.joints.push_back(j);
    spec.dynamics.jointLimitStiffness = 0;
    ContactGeometrySpec floor;
    floor.name = "floor";
    floor.kind = ContactGeometryKind::HalfSpace;
    floor.segment = "ground";
    floor.frame.orientation = {0, 0, -M_PI / 2};
    spec.contactGeometry.push_back(floor);
    ContactGeometrySpec sphere;
    sphere.name = "sphere";
    sphere.kind = ContactGeometryKind::Sphere;
    sphere.segment = "ball";
    sphere.radius = R;
    spec.contactGeometry.push_back(sphere);
    return spec;
}

ForceElementSpec huntCrossley(double E, double c) {
    ForceElementSpec f;
    f.name = "contact";
    f.kind = ForceElementKind::HuntCrossley;
    ContactParametersSpec p;
    p.geometry = {"floor", "sphere"};
    p.stiffness = E;
    p.dissipation = c;
    f.contactParameters.push_back(p);
    return f;
}

// k of f = k x^(3/2): two surfaces of modulus E, sphere radius R on a plane.
double hertzK(double E, double R) { return 4.0 / 3.0 * std::sqrt(R) * E / std::pow(2.0, 1.5); }

SimulationResult run(const ModelSpec& spec, double duration, double accuracy, double interval,
                     std::map<std::string, double> speeds = {}) {
    SimulationOptions o;
    o.duration = duration;
    o.accuracy = accuracy;
    o.reportInterval = interval;
    o.initialSpeeds = std::move(speeds);
    SimulationResult r = simulate(spec, o);
    EXPECT_TRUE(r.completed) << r.failure;
    return r;
}

TEST(HuntCrossleyForce, SphereRestsWhereHertzForceEqualsWeight) {
    const double m = 2.0, R = 0.05, E = 1e7, c = 2.0;
    ModelSpec spec = ballOnSlider(m, R, R + 0.01);
    spec.forceElements.push_back(huntCrossley(E, c));
    const SimulationResult r = run(spec, 3.0, 1e-8, 0.01);
    const double x = R - cell(r.states, r.states.numRows() - 1, "height");
    const double expected = std::pow(m * kG / hertzK(E, R), 2.0 / 3.0);
    EXPECT_NEAR(x, expected, 1e-6 * expected) << "rest penetration " << x << " m, closed form " << expected;
    RecordProperty("relative_error", sci(std::abs(x - expected) / expected));
    EXPECT_NEAR(cell(r.states, r.states.numRows() - 1, "height_u"), 0.0, 1e-6);
}

// The 1-d impact: penetration x from 0 at rate v0 until it is 0 again; the
// exit rate over v0 (RK4 at a step far below the contact time).
double restitutionOfOde(double m, double k, double c, double v0) {
    double x = 0, v = v0;
    const double h = 1e-7;
    const auto acc = [&](double xx, double vv) { return xx > 0 ? -k * std::pow(xx, 1.5) * (1 + 1.5 * c * vv) / m : 0.0; };
    for (int i = 0; i < 100000000; ++i) {
        const double k1x = v, k1v = acc(x, v);
        const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
        const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
        const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
        x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
        v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (x <= 0 && v < 0) return -v / v0;
    }
    return NAN;
}

TEST(HuntCrossleyForce, RestitutionMatchesTheImpactOde) {
    const double m = 1.0, R = 0.05, E = 1e7, c = 0.2, v0 = 1.0;
    ModelSpec spec = ballOnSlider(m, R, R + 1e-3);
    spec.gravity = {0, 0, 0};
    spec.forceElements.push_back(huntCrossley(E, c));
    const SimulationResult r = run(spec, 0.05, 1e-9, 0.05, {{"height", -v0}});
    const double vOut = cell(r.states, r.states.numRows() - 1, "height_u");
    ASSERT_GT(cell(r.states, r.states.numRows() - 1, "height"), R) << "the ball must have left the floor";
    const double e = vOut / v0;
    const double eOde = restitutionOfOde(m, hertzK(E, R), c, v0);
    EXPECT_NEAR(e, eOde, 1e-5) << "Sinew " << e << ", impact ODE " << eOde << ", first order 1 - c v0 = " << 1 - c * v0;
    // Hunt & Crossley's first-order law, e = 1 - c v0, within its second-order
    // error: the ODE gives e = 1 - c v0 + b (c v0)^2 with b from 0.99 (c v0 -> 0)
    // to 0.82 (c v0 = 0.2), close to 1 / (1 + c v0).
    EXPECT_NEAR(e, 1 - c * v0, (c * v0) * (c * v0));
    RecordProperty("restitution", sci(e));
    RecordProperty("restitution_ode", sci(eOde));
    RecordProperty("restitution_difference", sci(e - eOde));
}

TEST(SmoothSphereHalfSpaceForce, SphereRestsWhereSmoothHertzForceEqualsWeight) {
    const double m = 2.0, R = 0.05, E = 1e7, c = 2.0;
    ModelSpec spec = ballOnSlider(m, R, R + 0.01);
    ForceElementSpec f;
    f.name = "contact";
    f.kind = ForceElementKind::SmoothSphereHalfSpace;
    f.sphere = "sphere";
    f.halfSpace = "floor";
    f.material.stiffness = E;
    f.material.dissipation = c;
    f.transitionVelocity = 0.01;
    spec.forceElements.push_back(f);
    const SimulationResult r = run(spec, 3.0, 1e-8, 0.01);
    const double x = R - cell(r.states, r.states.numRows() - 1, "height");
    // SimTK::SmoothSphereHalfSpaceForce at rest: k = E^(2/3) / 2,
    // fh = (4/3) k sqrt(R k) (x^2 + cf)^(3/4) (1/2 + tanh(bd x) / 2),
    // times (1/2 + tanh(bv (2 / (3 c))) / 2) for the dissipation's smoothing at v = 0.
    const double k = 0.5 * std::pow(E, 2.0 / 3.0), cf = f.constantContactForce, bd = f.hertzSmoothing,
                 bv = f.huntCrossleySmoothing;
    const auto force = [&](double d) {
        return 4.0 / 3.0 * k * std::sqrt(R * k) * std::pow(d * d + cf, 0.75) * (0.5 + 0.5 * std::tanh(bd * d)) *
               (0.5 + 0.5 * std::tanh(bv * (2.0 / (3.0 * c))));
    };
    // (Soft as it is here, the smoothing holds the sphere up a few mm above the plane: x < 0.)
    double lo = -0.02, hi = 0.05;
    for (int i = 0; i < 200; ++i) (force(0.5 * (lo + hi)) < m * kG ? lo : hi) = 0.5 * (lo + hi);
    EXPECT_NEAR(x, lo, 1e-6 * std::abs(lo)) << "rest penetration " << x << " m, closed form " << lo;
    RecordProperty("relative_error", sci(std::abs(x - lo) / std::abs(lo)));
}

// The time between the first and the third upward zero crossings of column
// `q` about `centre`: one period... averaged over what the run holds.
double period(const Table& t, const std::string& q, double centre) {
    std::vector<double> up;
    for (size_t i = 1; i < t.numRows(); ++i) {
        const double a = cell(t, i - 1, q) - centre, b = cell(t, i, q) - centre;
        if (a < 0 && b >= 0) {
            const double ta = cell(t, i - 1, "time"), tb = cell(t, i, "time");
            up.push_back(ta + (tb - ta) * (-a) / (b - a));
        }
    }
    if (up.size() < 2) return NAN;
    return (up.back() - up.front()) / static_cast<double>(up.size() - 1);
}

// The ball (3 kg, radius 0.1) on a pin about z instead, coordinate `name`, no
// gravity and no contact geometry.
ModelSpec ballOnPin(const std::string& name) {
    ModelSpec spec = ballOnSlider(3.0, 0.1, 0.0);
    spec.contactGeometry.clear();
    spec.gravity = {0, 0, 0};
    JointSpec& j = spec.joints[0];
    j.coordinates[0].name = name;
    j.coordinates[0].motion = MotionType::Rotational;
    j.transform[4].coordinate.clear();
    j.transform[4].function = FunctionSpec::constant(0.0);
    j.transform[2].coordinate = name;
    j.transform[2].function = FunctionSpec::identity();
    return spec;
}

TEST(BushingForce, RotationalOscillationAtItsClosedFormFrequency) {
    // A pin about z (coordinate "angle") with a bushing to ground: k_z / I_zz.
    ModelSpec spec = ballOnPin("angle");
    const double Izz = 0.4 * 3.0 * 0.01, k = 5.0;
    ForceElementSpec b;
    b.name = "bushing";
    b.kind = ForceElementKind::Bushing;
    b.segment1 = "ground";
    b.segment2 = "ball";
    b.rotationalStiffness = {0, 0, k};
    spec.forceElements.push_back(b);
    SimulationOptions o;
    o.duration = 3.0;
    o.accuracy = 1e-9;
    o.reportInterval = 0.001;
    o.initialValues["angle"] = 5 * kDeg;  // small: the x-y-z angle is the pin angle exactly about z alone
    const SimulationResult r = simulate(spec, o);
    ASSERT_TRUE(r.completed) << r.failure;
    const double T = period(r.states, "angle", 0.0), expected = 2 * M_PI * std::sqrt(Izz / k);
    EXPECT_NEAR(T, expected, 1e-5 * expected) << "period " << T << " s, closed form " << expected;
    RecordProperty("relative_error", sci(std::abs(T - expected) / expected));
}

TEST(PointToPointSpring, OscillationAtItsClosedFormFrequency) {
    // The slider's ball hangs from a ground point 1 m above on a spring of rest
    // length 0.5 m, no gravity: the ball oscillates about 0.5 m below it.
    const double m = 2.0, k = 800.0;
    ModelSpec spec = ballOnSlider(m, 0.05, 0.3);
    spec.contactGeometry.clear();
    spec.gravity = {0, 0, 0};
    ForceElementSpec s;
    s.name = "spring";
    s.kind = ForceElementKind::PointToPointSpring;
    s.segment1 = "ground";
    s.frame1.translation = {0, 1.0, 0};
    s.segment2 = "ball";
    s.stiffness = k;
    s.restLength = 0.5;
    spec.forceElements.push_back(s);
    const SimulationResult r = run(spec, 2.0, 1e-9, 0.0005);
    const double T = period(r.states, "height", 0.5), expected = 2 * M_PI * std::sqrt(m / k);
    EXPECT_NEAR(T, expected, 1e-5 * expected) << "period " << T << " s, closed form " << expected;
    RecordProperty("relative_error", sci(std::abs(T - expected) / expected));
}

// OpenSim's CoordinateLimitForce as its file states it: stiffness in N m/deg,
// limits and transition in degrees, damping in N m/(deg/s)
// (CoordinateLimitForce.cpp extendConnectToModel and calcLimitForce).
double openSimLimitMoment(double q, double u) {
    const double Kup = 20, qup = 0, Klow = 30, qlow = -140, damping = 1, trans = 5;  // file values
    const double w = kDeg;
    const auto step = [](double y0, double y1, double x0, double x1, double x) {
        if (x <= x0) return y0;
        if (x >= x1) return y1;
        const double s = (x - x0) / (x1 - x0);
        return y0 + (y1 - y0) * (10 * s * s * s - 15 * s * s * s * s + 6 * s * s * s * s * s);
    };
    const double kUp = step(0, Kup / w, w * qup, w * (qup + trans), q);
    const double kLow = step(Klow / w, 0, w * (qlow - trans), w * qlow, q);
    return -kUp * (q - w * qup) + kLow * (w * qlow - q) - damping / w * (kUp / (Kup / w) + kLow / (Klow / w)) * u;
}

TEST(CoordinateLimitForce, MomentIsOpenSimsFormula) {
    ModelSpec spec = ballOnPin("knee");
    spec.joints[0].coordinates[0].rangeMin = -3;
    spec.joints[0].coordinates[0].rangeMax = 3;
    ForceElementSpec f;
    f.name = "knee_limit";
    f.kind = ForceElementKind::CoordinateLimit;
    f.coordinate = "knee";
    f.upperStiffness = 20 / kDeg, f.upperLimit = 0;
    f.lowerStiffness = 30 / kDeg, f.lowerLimit = -140 * kDeg;
    f.damping = 1 / kDeg, f.transition = 5 * kDeg;
    spec.forceElements.push_back(f);
    ModelOptions mo;
    mo.dynamics = true;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();
    double worst = 0;
    for (double qDeg : {-150.0, -143.0, -141.0, -139.0, -60.0, 0.5, 2.5, 4.9, 5.0, 12.0})
        for (double u : {-2.0, 0.0, 1.5}) {
            SimTK::State s = m.defaultState;
            s.updQ()[m.qIndex[0]] = qDeg * kDeg;
            s.updU()[m.uIndex[0]] = u;
            m.system.realize(s, SimTK::Stage::Dynamics);
            const double sinew = m.system.getMobilityForces(s, SimTK::Stage::Dynamics)[m.uIndex[0]];
            const double opensim = openSimLimitMoment(qDeg * kDeg, u);
            worst = std::max(worst, std::abs(sinew - opensim));
            EXPECT_NEAR(sinew, opensim, 1e-9 * (1 + std::abs(opensim))) << qDeg << " deg, " << u << " rad/s";
            if (u != 0) continue;
            // The potential's slope is minus the moment (central difference).
            const double h = 1e-6;
            const auto energy = [&](double q) {
                SimTK::State t = m.defaultState;
                t.updQ()[m.qIndex[0]] = q;
                m.system.realize(t, SimTK::Stage::Dynamics);
                return m.system.calcPotentialEnergy(t);
            };
            const double slope = (energy(qDeg * kDeg + h) - energy(qDeg * kDeg - h)) / (2 * h);
            EXPECT_NEAR(-slope, opensim, 1e-5 * (1 + std::abs(opensim))) << qDeg << " deg";
        }
    RecordProperty("largest_moment_difference_Nm", sci(worst));
}

void expectRefused(const ModelSpec& spec, const std::string& words) {
    try {
        validateModelSpec(spec);
        ADD_FAILURE() << "accepted; expected: " << words;
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
}

TEST(ForceElements, BadInputIsRefusedNamingTheElement) {
    ModelSpec base = ballOnSlider(1.0, 0.05, 0.1);
    base.forceElements.push_back(huntCrossley(1e7, 0.5));
    EXPECT_NO_THROW(validateModelSpec(base));
    ModelSpec s = base;
    s.contactGeometry[1].segment = "tibia";
    expectRefused(s, "contact geometry 'sphere': segment: unknown segment 'tibia'");
    s = base;
    s.contactGeometry[1].radius = -0.01;
    expectRefused(s, "radius must be > 0, got -0.01");
    s = base;
    s.forceElements[0].contactParameters[0].geometry.push_back("nowhere");
    expectRefused(s, "force element 'contact': geometry: unknown contact geometry 'nowhere'");
    s = base;
    s.forceElements[0].contactParameters[0].stiffness = -5;
    expectRefused(s, "stiffness must be >= 0, got -5");
    s = base;
    s.forceElements[0].contactParameters[0].dissipation = NAN;
    expectRefused(s, "dissipation must be >= 0, got nan");
    s = base;
    ForceElementSpec limit;
    limit.name = "limit";
    limit.kind = ForceElementKind::CoordinateLimit;
    limit.coordinate = "nothing";
    limit.upperStiffness = limit.lowerStiffness = limit.transition = 1;
    s.forceElements.push_back(limit);
    expectRefused(s, "force element 'limit': unknown coordinate 'nothing'");
}

}  // namespace
}  // namespace sinew::test
