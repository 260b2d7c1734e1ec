// Wrapping over cylinders and spheres (engine/path/wrap_geometry, path_points):
// closed forms (a cable round a pulley on the joint axis has a moment arm of
// exactly the radius), OpenSim's quadrant and range rules, and wrapped moment
// arms against central differences, also over two and three cylinders in a row.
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
    // With "+y" the same pose clears the pulley over the top: no wrap either.
    EXPECT_NEAR(lengthAndArm(Model(pulleyModel(WrapSurfaceKind::Cylinder, "+y")), q).first, chord, 1e-14);
}

TEST(wrap, CylinderWrapIsAHelix) {
    // The insertion 6 cm along the axis: unrolled, the path is one straight line, so
    // L = sqrt(D^2 + dz^2) with D the planar length of the wrapped path.
    const Model flat(pulleyModel(WrapSurfaceKind::Cylinder, "+y"));
    const Model helix(pulleyModel(WrapSurfaceKind::Cylinder, "+y", "arm", false, 0.06));
    for (double q : {-0.4, 0.0, 0.2}) {
        const double D = lengthAndArm(flat, q).first;
        EXPECT_NEAR(lengthAndArm(helix, q).first, std::hypot(D, 0.06), 1e-14) << q;
    }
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

TEST(wrap, WrappedMomentArmsMatchCentralDifferences) {
    // A 3-D case: the arm on a ball-like joint (three rotations), the pulley tilted
    // on the arm, the insertion off the plane; random poses, every coordinate.
    ModelSpec spec = pulleyModel(WrapSurfaceKind::Cylinder, "all", "arm", true, 0.03);
    // Poses near the pulley, so that most of them wrap.
    turnAboutThreeAxes(spec, 0.8);
    spec.wrapSurfaces[0].frame.orientation = {0.3, -0.2, 0.1};
    ModelSpec sphere = spec;
    sphere.wrapSurfaces[0].kind = WrapSurfaceKind::Sphere;
    ModelSpec straight = spec;
    straight.muscles[0].wraps.clear();
    const Model unwrapped(straight);
    for (const ModelSpec* s : {&spec, &sphere}) {
        const Model model(*s);
        const MomentArmCheck c = checkMomentArms(model, 200, 3);
        EXPECT_LT(c.maxError, 1e-8) << c.worst;
        EXPECT_GT(c.nonZeroSpanned, 100);
        // The check means something only if many of those poses wrap.
        GeometryWorkspace a(model), b(unwrapped);
        int wrapped = 0;
        for (int i = 0; i < 200; ++i) {
            const std::vector<double> q = {-0.6 + 1.2 * i / 200.0, 0.4 * std::sin(i), 0.4 * std::cos(3.0 * i)};
            a.setPose(q);
            b.setPose(q);
            wrapped += a.length(0) > b.length(0) + 1e-6;
        }
        EXPECT_GT(wrapped, 60);  // about half do
        std::printf("%s: %d of 200 poses wrap; moment arms vs central differences: max error %.2g m\n",
                    s == &spec ? "cylinder" : "sphere", wrapped, c.maxError);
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
// idler. The path is then not the shortest over all of them, so its length is
// not stationary in the earlier wraps' tangent points: their motion enters as
// extra terms (with three, the idler's passes on to the pulley's).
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

TEST(wrap, ChainedWrapsHaveExactMomentArms) {
    for (bool three : {false, true}) {
        SCOPED_TRACE(three ? "three cylinders" : "two cylinders");
        const Model model(chainedModel(three));
        const MomentArmCheck c = checkMomentArms(model, 200, 5);
        EXPECT_LT(c.maxError, 1e-8) << c.worst;
        EXPECT_GT(c.nonZeroSpanned, 300);
        // The check means something only if many poses wrap every surface.
        GeometryWorkspace ws(model);
        int chained = 0;
        const size_t all = three ? 8 : 6;  // origin, 2 tangent points per surface, insertion
        for (int i = 0; i < 200; ++i) {
            ws.setPose({-0.6 + 1.2 * i / 200.0, 0.4 * std::sin(i), 0.4 * std::cos(3.0 * i)});
            chained += ws.activePointsInGround(0).size() == all;
        }
        EXPECT_GT(chained, 100);
        std::printf("%s cylinders in a row: %d of 200 poses wrap all; moment arms vs central differences: max error "
                    "%.2g m over %ld comparisons\n",
                    three ? "three" : "two", chained, c.maxError, c.comparisons);
    }
}

TEST(wrap, ChainedWrapsForceElementGivesTensionTimesMomentArms) {
    // The extra terms are applied as forces too: J^T F equals T r for every
    // coordinate, and T times the central-difference moment arms as well (so the
    // force element cannot share a mistake with the Jacobian sum unnoticed).
    loadBuildPlugins();
    for (bool three : {false, true}) {
        ModelSpec spec = chainedModel(three);
        spec.muscles[0].model = "thelen2003";
        spec.muscles[0].parameters["tendon_slack_length"] = 0.3;
        const Model model(spec, ModelOptions{true, false});
        const Model::Impl& m = model.impl();
        GeometryWorkspace ws(model);
        double worst = 0, worstFd = 0, largest = 0;
        for (int i = 0; i < 20; ++i) {
            const std::vector<double> q = {-0.5 + 0.05 * i, 0.4 * std::sin(i), 0.4 * std::cos(2.0 * i)};
            ws.setPose(q);
            const SimTK::Vector forces = muscleGeneralizedForces(m, q);
            double arms[3] = {0, 0, 0};
            const double L = ws.lengthAndMomentArms(0, arms);
            const double T = model.muscleModel(0).equilibrium(L, 1.0).tendonForce;
            for (int k = 0; k < 3; ++k) {
                const double tau = forces[m.uIndex[k]];
                worst = std::max(worst, std::fabs(tau - T * arms[k]));
                largest = std::max(largest, std::fabs(T * arms[k]));
                const double h = 1e-5;
                std::vector<double> qp = q, qm = q;
                qp[k] += h;
                qm[k] -= h;
                ws.setPose(qp);
                const double Lp = ws.length(0);
                ws.setPose(qm);
                const double Lm = ws.length(0);
                ws.setPose(q);
                worstFd = std::max(worstFd, std::fabs(tau + T * (Lp - Lm) / (2 * h)));
            }
        }
        EXPECT_GT(largest, 1.0);  // N m
        EXPECT_LT(worst, 1e-9 * largest);
        EXPECT_LT(worstFd, 1e-8 * largest);
        std::printf("%s cylinders in a row: generalized forces vs T r: max difference %.2g, vs T times central "
                    "differences %.2g, of %.3g N m\n",
                    three ? "three" : "two", worst, worstFd, largest);
    }
}

}  // namespace
}  // namespace sinew::test
