// Wrapping over cylinders and spheres (engine/path/wrap_geometry, path_points):
// closed forms (a cable round a pulley on the joint axis has a moment arm of
// exactly the radius; OpenSim's tangent heights on a cylinder), OpenSim's
// quadrant and range rules, and wrapped moment arms against central
// differences: of the length for the sphere (its path is the shortest), of the
// length with the points held on their bodies for the cylinder (OpenSim's
// definition), and the force element against them, also over two and three
// cylinders in a row.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/model.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/geometry_workspace.h"
#include "path/wrap_geometry.h"
#include "support/moment_arm_check.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kRadius = 0.05;

PathPointSpec point(const std::string& name, const std::string& segment, Vec3d at) {
    PathPointSpec p;
    p.name = name;
    p.segment = segment;
    p.location = at;
    return p;
}

// An arm on a pin about ground's z at the origin; a wrap surface of radius 5 cm
// centred on the pin axis, fixed on `surfaceSegment`; a muscle from (-0.4, 0, 0)
// on ground to (0.2, 0, 0) on the arm, with an optional middle point on ground.
ModelSpec pulleyModel(WrapSurfaceKind kind, const std::string& quadrant, const std::string& surfaceSegment = "arm",
                      bool middlePoint = false, double insertionZ = 0.0) {
    ModelSpec spec;
    spec.name = "pulley";
    SegmentSpec arm;
    arm.name = "arm";
    arm.mass = 1;
    arm.inertia = {0.01, 0.01, 0.01, 0, 0, 0};
    spec.segments.push_back(arm);
    JointSpec j;
    j.name = "pin";
    j.parent = "ground";
    j.child = "arm";
    CoordinateSpec q;
    q.name = "q";
    q.rangeMin = -M_PI;
    q.rangeMax = M_PI;
    j.coordinates.push_back(q);
    const Vec3d axes[6] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < 6; ++k) {
        j.transform[k].axis = axes[k];
        j.transform[k].function = k == 0 ? FunctionSpec::identity() : FunctionSpec::constant(0);
        if (k == 0) j.transform[k].coordinate = "q";
    }
    spec.joints.push_back(j);
    WrapSurfaceSpec w;
    w.name = "pulley";
    w.kind = kind;
    w.segment = surfaceSegment;
    w.radius = kRadius;
    w.length = 0.1;
    w.quadrant = quadrant;
    spec.wrapSurfaces.push_back(w);
    MuscleSpec m;
    m.name = "cable";
    m.parameters = {{"max_isometric_force", 100}, {"optimal_fiber_length", 0.1}, {"tendon_slack_length", 0.2}};
    m.path = {point("origin", "ground", {-0.4, 0, 0})};
    if (middlePoint) m.path.push_back(point("middle", "ground", {-0.3, -0.05, 0}));
    m.path.push_back(point("insertion", "arm", {0.2, 0, insertionZ}));
    PathWrapSpec pw;
    pw.surface = "pulley";
    m.wraps.push_back(pw);
    spec.muscles.push_back(m);
    return spec;
}

// Length (m) and moment arm about q of the only muscle at q (rad).
std::pair<double, double> lengthAndArm(const Model& model, double q) {
    GeometryWorkspace ws(model);
    ws.setPose({q});
    double arm = 0;
    const double L = ws.lengthAndMomentArms(0, &arm);
    return {L, arm};
}

// The pulley model's pin made ball-like: q within +-0.6 rad, and rotations q2, q3
// about x and y within +-`range`.
void turnAboutThreeAxes(ModelSpec& spec, double range) {
    JointSpec& j = spec.joints[0];
    j.coordinates[0].rangeMin = -0.6;
    j.coordinates[0].rangeMax = 0.6;
    for (const char* name : {"q2", "q3"}) {
        CoordinateSpec c;
        c.name = name;
        c.rangeMin = -range;
        c.rangeMax = range;
        j.coordinates.push_back(c);
    }
    j.transform[1].coordinate = "q2";
    j.transform[1].function = FunctionSpec::identity();
    j.transform[2].coordinate = "q3";
    j.transform[2].function = FunctionSpec::identity();
}

TEST(wrap, CablePastAPulleyOnTheAxisHasTheRadiusAsMomentArm) {
    for (WrapSurfaceKind kind : {WrapSurfaceKind::Cylinder, WrapSurfaceKind::Sphere}) {
        for (const char* segment : {"arm", "ground"}) {
            SCOPED_TRACE(std::string(kind == WrapSurfaceKind::Cylinder ? "cylinder" : "sphere") + " on " + segment);
            // "+y": the cable goes over the top. Turning the arm clockwise (q < 0)
            // winds it on: dL/dq = -r, so the moment arm is +r, whichever body
            // the pulley is fixed to (it is round about the axis).
            const Model model(pulleyModel(kind, "+y", segment));
            const auto [L0, r0] = lengthAndArm(model, 0.0);
            // At q = 0 the cable leaves P and S tangentially over the top:
            // L = sqrt(0.4^2 - r^2) + sqrt(0.2^2 - r^2) + r (pi - acos(r/0.4) - acos(r/0.2)).
            const double expected = std::sqrt(0.16 - kRadius * kRadius) + std::sqrt(0.04 - kRadius * kRadius) +
                                    kRadius * (M_PI - std::acos(kRadius / 0.4) - std::acos(kRadius / 0.2));
            EXPECT_NEAR(L0, expected, 1e-14);
            for (double q : {-1.0, -0.5, 0.0, 0.3}) {
                const auto [L, r] = lengthAndArm(model, q);
                EXPECT_NEAR(r, kRadius, 1e-13) << q;
                EXPECT_NEAR(L, L0 - kRadius * q, 1e-13) << q;
            }
        }
    }
}

TEST(wrap, QuadrantChoosesTheSideAndStraightPathsDoNotWrap) {
    // "-y": under the pulley, so turning the arm counter-clockwise winds the cable on.
    const Model under(pulleyModel(WrapSurfaceKind::Cylinder, "-y"));
    EXPECT_NEAR(lengthAndArm(under, 0.2).second, -kRadius, 1e-13);
    // Unconstrained ("all"): at q = 0.3 the straight line cuts the pulley above its
    // axis, so the cable takes the short way over the top; at -0.3, under it.
    const Model free(pulleyModel(WrapSurfaceKind::Cylinder, "all"));
    EXPECT_NEAR(lengthAndArm(free, 0.3).second, kRadius, 1e-13);
    EXPECT_NEAR(lengthAndArm(free, -0.3).second, -kRadius, 1e-13);
    // At 0.5 it passes above the pulley: the straight line's moment arm, larger than r.
    EXPECT_GT(lengthAndArm(free, 0.5).second, kRadius + 0.01);
    // Far enough round the straight line clears the pulley: no wrap, the chord length.
    const double q = 2.5;
    const double chord = std::hypot(0.2 * std::cos(q) + 0.4, 0.2 * std::sin(q));
    EXPECT_NEAR(lengthAndArm(free, q).first, chord, 1e-14);
    // With "+y" (OpenSim's WrapCylinder rule, in the surface's frame; the
    // pulley model's insertion sits on the boundary y = 0): an end on that side
    // and the stretch passing the cylinder on the same side, no wrap; the ends
    // on either side with the stretch passing under, the path must go over the
    // top, the long way round.
    const WrapQuadrant top = parseQuadrant("+y");
    EXPECT_FALSE(wrapCylinder({0.32, 0.24, 0}, {0.2, 0.01, 0}, kRadius, 0.1, top).wrapped);
    const WrapResult round = wrapCylinder({0.32, 0.24, 0}, {0.2, -0.01, 0}, kRadius, 0.1, top);
    ASSERT_TRUE(round.wrapped);
    EXPECT_EQ(round.status, WrapStatus::Wrapped);
    EXPECT_LT(round.t1[0], 0);  // over the top to the left, round, and up to S from below
    EXPECT_GT(round.t1[1], 0);
    EXPECT_LT(round.t2[1], 0);
    const SimTK::Vec3 p(0.32, 0.24, 0), s(0.2, -0.01, 0);
    EXPECT_GT((round.t1 - p).norm() + round.arc + (s - round.t2).norm() - (s - p).norm(), 2 * kRadius);
    // The same stretch without a quadrant clears the cylinder.
    EXPECT_FALSE(wrapCylinder({0.32, 0.24, 0}, {0.2, -0.01, 0}, kRadius, 0.1, parseQuadrant("all")).wrapped);
}

TEST(wrap, CylinderTangentPointsTakeOpenSimsHeights) {
    // P = (-a, d, -h) and S = (a, d, h) over the top ("+y") of a cylinder of
    // radius r on z: the tangent points are where the tangents from P and S
    // touch, at the heights of the plane through P, S and the apex (0, r, 0),
    // z = (h/a) x (WrapCylinder::wrapLine); the arc is the spiral between them.
    const double a = 0.12, d = 0.01, h = 0.05, r = kRadius;
    const WrapResult w = wrapCylinder({-a, d, -h}, {a, d, h}, r, 0.2, parseQuadrant("+y"));
    ASSERT_TRUE(w.wrapped);
    const double rho = std::hypot(a, d), touch = std::atan2(d, -a) - std::acos(r / rho);
    const double x1 = r * std::cos(touch), y1 = r * std::sin(touch);
    EXPECT_NEAR(w.t1[0], x1, 1e-15);
    EXPECT_NEAR(w.t1[1], y1, 1e-15);
    EXPECT_NEAR(w.t1[2], h / a * x1, 1e-15);
    EXPECT_NEAR(w.t2[0], -x1, 1e-15);
    EXPECT_NEAR(w.t2[1], y1, 1e-15);
    EXPECT_NEAR(w.t2[2], -h / a * x1, 1e-15);
    const double turn = 2 * touch - M_PI;
    EXPECT_NEAR(w.arc, std::hypot(r * turn, 2 * h / a * x1), 1e-15);
    // That is not the shortest path round (a helix: a straight line unrolled).
    const double straight = std::sqrt(rho * rho - r * r), planar = 2 * straight + r * turn;
    const double wrapped = 2 * (SimTK::Vec3(-a, d, -h) - w.t1).norm() + w.arc;
    const double helix = std::hypot(planar, 2 * h);
    const double helixZ1 = -h + 2 * h * straight / planar;
    EXPECT_GT(std::fabs(w.t1[2] - helixZ1), 1e-4);
    EXPECT_GT(wrapped - helix, 1e-6);
    // Sliding the tangent points to tangency with the spiral (OpenSim does it for
    // a muscle with several wraps) comes within 0.1 degrees of the helix.
    const WrapResult slid = wrapCylinder({-a, d, -h}, {a, d, h}, r, 0.2, parseQuadrant("+y"), true);
    ASSERT_TRUE(slid.wrapped);
    EXPECT_NEAR(slid.t1[2], helixZ1, 0.1 * M_PI / 180 * straight);
    EXPECT_LT(std::fabs(slid.t1[2] - helixZ1), std::fabs(w.t1[2] - helixZ1));
    std::printf("tangent height %.6f m (OpenSim's plane), %.6f m slid, %.6f m on the helix\n", w.t1[2], slid.t1[2],
                helixZ1);
    // A path entirely beyond the cylinder's end does not touch it.
    ModelSpec off = pulleyModel(WrapSurfaceKind::Cylinder, "+y", "arm", false, 0.0);
    off.wrapSurfaces[0].frame.translation = {0, 0, 0.2};  // the 10 cm cylinder spans z in [0.15, 0.25]
    const double q = 0.1;
    EXPECT_NEAR(lengthAndArm(Model(off), q).first, std::hypot(0.2 * std::cos(q) + 0.4, 0.2 * std::sin(q)), 1e-14);
}

TEST(wrap, RangeLimitsTheStretchesAWrapMayBend) {
    // Origin -> middle (ground, a little below) -> insertion: with the wrap limited to
    // points 1-2 the pulley is never reached (that stretch is far from it); with 2-3
    // it is. (With a quadrant, a stretch on the wrong side is wrapped however far:
    // OpenSim's rule, which is what ranges are for.)
    ModelSpec spec = pulleyModel(WrapSurfaceKind::Cylinder, "all", "arm", true);
    spec.muscles[0].wraps[0].rangeBegin = 1;
    spec.muscles[0].wraps[0].rangeEnd = 2;
    const Model first(spec);
    spec.muscles[0].wraps[0].rangeBegin = 2;
    spec.muscles[0].wraps[0].rangeEnd = 3;
    const Model second(spec);
    const double q = 0.0;
    const double straight = std::hypot(0.1, 0.05) + std::hypot(0.5, 0.05);
    EXPECT_NEAR(lengthAndArm(first, q).first, straight, 1e-14);
    EXPECT_GT(lengthAndArm(second, q).first, straight + 1e-3);
}

// The length of muscle 0 of a pulley model at pose q with the path's points as
// they are at pose `at`: each held at its station on its segment (a tangent
// point on the surface's), each arc as long as at `at`.
double lengthWithPointsHeld(const Model& model, const std::vector<double>& at, const std::vector<double>& q) {
    const ModelSpec& spec = model.spec();
    GeometryWorkspace ws(model);
    ws.setPose(at);
    std::vector<int> index;
    const auto points = ws.activePointsInGround(0, &index);
    double arcs = ws.length(0);
    std::vector<std::string> segment;
    for (size_t i = 0; i < points.size(); ++i) {
        segment.push_back(index[i] >= 0 ? spec.muscles[0].path[index[i]].segment : spec.wrapSurfaces[0].segment);
        if (i > 0 && !(index[i] < 0 && index[i - 1] < 0))
            arcs -= std::hypot(points[i][0] - points[i - 1][0], points[i][1] - points[i - 1][1],
                               points[i][2] - points[i - 1][2]);
    }
    // Each point's station on its segment, then where that is at q.
    const auto pose = [&](const std::string& name, SimTK::Mat33& R, SimTK::Vec3& p) {
        std::array<double, 9> r;
        std::array<double, 3> o;
        ws.segmentPose(name, r, o);
        R = SimTK::Mat33(r[0], r[1], r[2], r[3], r[4], r[5], r[6], r[7], r[8]);
        p = SimTK::Vec3(o[0], o[1], o[2]);
    };
    std::vector<SimTK::Vec3> station;
    for (size_t i = 0; i < points.size(); ++i) {
        SimTK::Mat33 R;
        SimTK::Vec3 p;
        pose(segment[i], R, p);
        station.push_back(~R * (SimTK::Vec3(points[i][0], points[i][1], points[i][2]) - p));
    }
    ws.setPose(q);
    double L = arcs;
    SimTK::Vec3 previous;
    for (size_t i = 0; i < points.size(); ++i) {
        SimTK::Mat33 R;
        SimTK::Vec3 p;
        pose(segment[i], R, p);
        const SimTK::Vec3 x = p + R * station[i];
        if (i > 0 && !(index[i] < 0 && index[i - 1] < 0)) L += (x - previous).norm();
        previous = x;
    }
    return L;
}

TEST(wrap, WrappedMomentArmsAreOpenSims) {
    // A 3-D case: the arm on a ball-like joint (three rotations), the pulley tilted
    // on the arm, the insertion off the plane; poses near the pulley, so that
    // most of them wrap; every coordinate.
    ModelSpec spec = pulleyModel(WrapSurfaceKind::Cylinder, "all", "arm", true, 0.03);
    turnAboutThreeAxes(spec, 0.8);
    spec.wrapSurfaces[0].frame.orientation = {0.3, -0.2, 0.1};
    ModelSpec sphere = spec;
    sphere.wrapSurfaces[0].kind = WrapSurfaceKind::Sphere;
    ModelSpec straight = spec;
    straight.muscles[0].wraps.clear();
    const Model unwrapped(straight);
    for (const ModelSpec* s : {&spec, &sphere}) {
        const bool cylinder = s == &spec;
        const Model model(*s);
        // The sphere's path is the shortest round it: its moment arms are -dL/dq.
        if (!cylinder) {
            const MomentArmCheck c = checkMomentArms(model, 200, 3);
            EXPECT_LT(c.maxError, 1e-8) << c.worst;
            EXPECT_GT(c.nonZeroSpanned, 100);
        }
        // OpenSim's moment arm (MomentArmSolver: unit tension along the path,
        // the tangent points as points of the surface's body) is -dL/dq with the
        // points held on their bodies. The cylinder's path is OpenSim's, not the
        // shortest: its full -dL/dq differs.
        GeometryWorkspace a(model), b(unwrapped);
        int wrapped = 0;
        double held = 0, full = 0;
        const double h = 1e-5;
        for (int i = 0; i < 200; ++i) {
            const std::vector<double> q = {-0.6 + 1.2 * i / 200.0, 0.4 * std::sin(i), 0.4 * std::cos(3.0 * i)};
            a.setPose(q);
            b.setPose(q);
            wrapped += a.length(0) > b.length(0) + 1e-6;
            double arms[3];
            a.lengthAndMomentArms(0, arms);
            for (int k = 0; k < 3; ++k) {
                std::vector<double> qp = q, qm = q;
                qp[k] += h;
                qm[k] -= h;
                const double heldArm = -(lengthWithPointsHeld(model, q, qp) - lengthWithPointsHeld(model, q, qm)) / (2 * h);
                a.setPose(qp);
                const double Lp = a.length(0);
                a.setPose(qm);
                const double Lm = a.length(0);
                a.setPose(q);
                held = std::max(held, std::fabs(arms[k] - heldArm));
                full = std::max(full, std::fabs(arms[k] + (Lp - Lm) / (2 * h)));
            }
        }
        EXPECT_GT(wrapped, 60);  // about half do
        EXPECT_LT(held, 1e-8);
        if (cylinder) EXPECT_GT(full, 1e-4);
        std::printf("%s: %d of 200 poses wrap; moment arms vs the points held on their bodies: max error %.2g m; vs "
                    "-dL/dq: %.2g m\n",
                    cylinder ? "cylinder" : "sphere", wrapped, held, full);
    }
}

// The generalized forces (per mobility) of the first muscle's force element at
// coordinates q, at full activation: J^T of its body forces plus its mobility forces.
SimTK::Vector muscleGeneralizedForces(const Model::Impl& m, const std::vector<double>& q) {
    SimTK::State s = m.defaultState;
    for (size_t k = 0; k < q.size(); ++k) s.updQ()[m.qIndex[k]] = q[k];
    m.system.realize(s, SimTK::Stage::Position);
    SimTK::Vector_<SimTK::SpatialVec> bodyForces(m.matter.getNumBodies(), SimTK::SpatialVec(SimTK::Vec3(0)));
    SimTK::Vector_<SimTK::Vec3> particles;
    SimTK::Vector mobility(s.getNU(), 0.0), generalized;
    m.muscleForces[0]->calcForce(s, bodyForces, particles, mobility);
    m.matter.multiplyBySystemJacobianTranspose(s, bodyForces, generalized);
    return generalized + mobility;
}

TEST(wrap, ForceElementPullsTheSurfaceWithTheTension) {
    // The force element applies -T g at the tangent points, on the surface's body:
    // its generalized forces must be T times the wrapped moment arms.
    loadBuildPlugins();
    ModelSpec spec = pulleyModel(WrapSurfaceKind::Cylinder, "all", "arm", true, 0.03);
    spec.muscles[0].model = "thelen2003";
    spec.muscles[0].parameters["tendon_slack_length"] = 0.3;  // taut over the pulley
    const Model model(spec, ModelOptions{true, false});
    const Model::Impl& m = model.impl();
    GeometryWorkspace ws(model);
    double worst = 0, largest = 0;
    for (double q : {-0.5, -0.2, 0.1, 0.4}) {
        ws.setPose({q});
        const SimTK::Vector tau = muscleGeneralizedForces(m, {q});
        double arm = 0;
        const double L = ws.lengthAndMomentArms(0, &arm);
        const double T = model.muscleModel(0).equilibrium(L, 1.0).tendonForce;
        worst = std::max(worst, std::fabs(tau[m.uIndex[0]] - T * arm));
        largest = std::max(largest, std::fabs(T * arm));
    }
    EXPECT_GT(largest, 1.0);  // N m
    EXPECT_LT(worst, 1e-9 * largest);
}

// Cylinders in a row: the pulley (tilted, on the arm, which turns about three
// axes) wraps the cable first; then a small idler on ground, over which the
// stretch from the origin to the pulley's first tangent point must pass ("+y");
// with `three`, a smaller one still over the stretch from the origin to the
// idler. OpenSim applies them in rounds and keeps some tangent points'
// locations from an earlier round (path_points.h), so these moment arms are
// not -dL/dq; Rajagopal's gastrocnemii check them against OpenSim itself
// (tests/validation/opensim_rajagopal_wrap_test.cpp).
ModelSpec chainedModel(bool three = false) {
    ModelSpec spec = pulleyModel(WrapSurfaceKind::Cylinder, "+y", "arm", false, 0.03);
    turnAboutThreeAxes(spec, 0.5);
    spec.wrapSurfaces[0].frame.orientation = {0.2, -0.1, 0.1};
    WrapSurfaceSpec idler = spec.wrapSurfaces[0];
    idler.name = "idler";
    idler.segment = "ground";
    idler.radius = 0.02;
    idler.length = 0.3;
    idler.frame.translation = {-0.2, 0.045, 0};
    idler.frame.orientation = {0.1, 0.2, 0};
    spec.wrapSurfaces.push_back(idler);
    PathWrapSpec pw;
    pw.surface = "idler";
    spec.muscles[0].wraps.push_back(pw);
    if (three) {
        idler.name = "idler2";
        idler.radius = 0.008;
        idler.frame.translation = {-0.3, 0.025, 0};
        spec.wrapSurfaces.push_back(idler);
        pw.surface = "idler2";
        spec.muscles[0].wraps.push_back(pw);
    }
    return spec;
}

TEST(wrap, ChainedWrapsForceElementGivesTensionTimesMomentArms) {
    // The force element pulls every point as the moment arms take it: J^T F
    // equals T r for every coordinate.
    loadBuildPlugins();
    for (bool three : {false, true}) {
        ModelSpec spec = chainedModel(three);
        spec.muscles[0].model = "thelen2003";
        spec.muscles[0].parameters["tendon_slack_length"] = 0.3;
        const Model model(spec, ModelOptions{true, false});
        const Model::Impl& m = model.impl();
        GeometryWorkspace ws(model);
        double worst = 0, largest = 0;
        int chained = 0;
        const size_t all = three ? 8 : 6;  // origin, 2 tangent points per surface, insertion
        for (int i = 0; i < 20; ++i) {
            const std::vector<double> q = {-0.5 + 0.05 * i, 0.4 * std::sin(i), 0.4 * std::cos(2.0 * i)};
            ws.setPose(q);
            const SimTK::Vector forces = muscleGeneralizedForces(m, q);
            double arms[3] = {0, 0, 0};
            const double L = ws.lengthAndMomentArms(0, arms);
            const double T = model.muscleModel(0).equilibrium(L, 1.0).tendonForce;
            chained += ws.activePointsInGround(0).size() == all;
            for (int k = 0; k < 3; ++k) {
                const double tau = forces[m.uIndex[k]];
                worst = std::max(worst, std::fabs(tau - T * arms[k]));
                largest = std::max(largest, std::fabs(T * arms[k]));
            }
        }
        EXPECT_GT(chained, 5);  // the check means something only if poses wrap every surface
        EXPECT_GT(largest, 1.0);  // N m
        EXPECT_LT(worst, 1e-9 * largest);
        std::printf("%s cylinders in a row: %d of 20 poses wrap all; generalized forces vs T r: max difference %.2g "
                    "of %.3g N m\n",
                    three ? "three" : "two", chained, worst, largest);
    }
}

}  // namespace
}  // namespace sinew::test
