// Threading through a ring (engine/path/wrap_torus): a symmetric case in closed
// form, the path against a brute-force shortest path over the torus
// (tests/support/shortest_path_search), tangency, OpenSim's no-wrap and quadrant
// rules, and wrapped moment arms against central differences on a moving body.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "path/wrap_torus.h"
#include "support/moment_arm_check.h"
#include "support/shortest_path_search.h"

namespace sinew::test {
namespace {

using SimTK::Vec3;

constexpr double kTube = 0.01, kRing = 0.05;

Vec3 centreCirclePoint(const Vec3& x) {
    const double rho = std::hypot(x[0], x[1]);
    return Vec3(kRing * x[0] / rho, kRing * x[1] / rho, 0);
}

SearchSurface torusSurface() {
    SearchSurface s;
    s.w = [](const Vec3& x) { return x - centreCirclePoint(x); };
    s.dw = [](const Vec3& x, const Vec3& v) {
        const double rho = std::hypot(x[0], x[1]);
        const Vec3 t(-x[1] / rho, x[0] / rho, 0);
        return v - (kRing / rho) * SimTK::dot(t, v) * t;
    };
    s.retract = [](const Vec3& x) {
        const Vec3 c = centreCirclePoint(x), d = x - c;
        return c + kTube * d / d.norm();
    };
    return s;
}

double total(const WrapResult& r, const Vec3& p, const Vec3& s) {
    return (r.t1 - p).norm() + r.arc + (s - r.t2).norm();
}

double tangencyError(const Vec3& t, const Vec3& other) {
    const Vec3 n = t - centreCirclePoint(t), d = other - t;
    return std::fabs(SimTK::dot(n, d)) / (n.norm() * d.norm());
}

double distanceToTorus(const Vec3& x) { return (x - centreCirclePoint(x)).norm() - kTube; }

// Seeded between the tangent points by the torus angles (the tube angle through
// its inner side, phi in [0, 2 pi)).
SearchResult bruteForce(const Vec3& p, const Vec3& s, const WrapResult& r) {
    const auto angles = [](const Vec3& x, double& theta, double& phi) {
        theta = std::atan2(x[1], x[0]);
        phi = std::atan2(x[2], std::hypot(x[0], x[1]) - kRing);
        if (phi < 0) phi += 2 * M_PI;
    };
    double th1, ph1, th2, ph2;
    angles(r.t1, th1, ph1);
    angles(r.t2, th2, ph2);
    std::vector<Vec3> seed;
    for (int i = 0; i <= 4; ++i) {
        const double t = i / 4.0, th = th1 + t * (th2 - th1), ph = ph1 + t * (ph2 - ph1);
        const Vec3 radial(std::cos(th), std::sin(th), 0);
        seed.push_back(kRing * radial + kTube * (std::cos(ph) * radial + std::sin(ph) * Vec3(0, 0, 1)));
    }
    return searchShortestPath(torusSurface(), p, s, seed);
}

TEST(wrapTorus, SymmetricCaseIsTheMeridianArcThroughTheHole) {
    // P and S outside the ring, mirror images in z: the path goes through the
    // hole over the tube's inner side, in the meridian plane y = 0. Relative to
    // the tube's centre (R, 0, 0): P' = (0.04, 0.04), S' = (0.04, -0.04).
    const Vec3 p(0.09, 0, 0.04), s(0.09, 0, -0.04);
    const WrapResult r = wrapTorus(p, s, kTube, kRing, WrapQuadrant());
    ASSERT_TRUE(r.wrapped);
    const double d = std::hypot(0.04, 0.04);
    const double sweep = 2 * M_PI - 2 * (M_PI / 4 + std::acos(kTube / d));
    EXPECT_NEAR(total(r, p, s), 2 * std::sqrt(d * d - kTube * kTube) + kTube * sweep, 1e-10);
    EXPECT_NEAR(r.t1[1], 0, 1e-12);
    EXPECT_LT(r.t1[0], kRing);  // on the inner side
    // OpenSim's local cylinder is exact here.
    const WrapResult cyl = wrapTorusCylinder(p, s, kTube, kRing, WrapQuadrant());
    ASSERT_TRUE(cyl.wrapped);
    EXPECT_NEAR(total(cyl, p, s), total(r, p, s), 1e-10);
}

TEST(wrapTorus, MatchesBruteForceShortestPathAndMeetsTheSurfaceTangentially) {
    const struct {
        Vec3 p, s;
    } cases[] = {
        {{0.09, 0.02, 0.04}, {0.07, -0.03, -0.05}},   // round the outside: pulled through the hole
        {{0.03, 0.01, 0.06}, {0.065, -0.01, -0.05}},  // through the tube's inner side
        {{0.02, 0.05, 0.05}, {0.06, 0.0, -0.04}},
        {{0.05, 0.03, 0.08}, {0.045, -0.02, -0.07}},  // across the tube
    };
    double worst = 0, worstTangency = 0, worstCylinder = 0;
    int compared = 0;
    for (const auto& c : cases) {
        SCOPED_TRACE(testing::Message() << "P " << c.p << " S " << c.s);
        const WrapResult r = wrapTorus(c.p, c.s, kTube, kRing, WrapQuadrant());
        ASSERT_TRUE(r.wrapped);
        const double L = total(r, c.p, c.s);
        const SearchResult b = bruteForce(c.p, c.s, r);
        EXPECT_NEAR(L, b.length, 1e-5);
        EXPECT_NEAR(distanceToTorus(r.t1), 0, 1e-9);
        EXPECT_NEAR(distanceToTorus(r.t2), 0, 1e-9);
        EXPECT_LT(tangencyError(r.t1, c.p), 1e-9);
        EXPECT_LT(tangencyError(r.t2, c.s), 1e-9);
        // Through the hole: the tangent points on the tube's inner half.
        EXPECT_LT(std::hypot(r.t1[0], r.t1[1]), kRing + 1e-12);
        worst = std::max(worst, std::fabs(L - b.length));
        worstTangency = std::max({worstTangency, tangencyError(r.t1, c.p), tangencyError(r.t2, c.s)});
        worstCylinder = std::max(worstCylinder,
                                 std::fabs(total(wrapTorusCylinder(c.p, c.s, kTube, kRing, WrapQuadrant()), c.p, c.s) - L));
        ++compared;
    }
    std::printf("torus vs brute-force shortest path: %d cases, max length error %.2g m, max tangency |cos| %.2g; "
                "OpenSim's local cylinder differs by up to %.2g m\n",
                compared, worst, worstTangency, worstCylinder);
}

// The straight part's least clearance from the tube (m; < 0 inside).
double clearance(const Vec3& a, const Vec3& b) {
    double least = 1e9;
    for (int i = 1; i < 1000; ++i) least = std::min(least, distanceToTorus(a + (i / 1000.0) * (b - a)));
    return least;
}

TEST(wrapTorus, BothEndsOnOneSideLoopRoundTheTube) {
    // Threaded: the path goes down through the hole and back up round the tube.
    // (The brute-force search collapses there, its chords cutting the tube.)
    const Vec3 p(0.1, 0.0, 0.03), s(0.08, 0.03, 0.02);
    const WrapResult r = wrapTorus(p, s, kTube, kRing, WrapQuadrant());
    ASSERT_TRUE(r.wrapped);
    EXPECT_GT(r.arc, kTube * M_PI);  // more than half round the tube
    EXPECT_NEAR(distanceToTorus(r.t1), 0, 1e-9);
    EXPECT_NEAR(distanceToTorus(r.t2), 0, 1e-9);
    EXPECT_LT(tangencyError(r.t1, p), 1e-9);
    EXPECT_LT(tangencyError(r.t2, s), 1e-9);
    EXPECT_GT(clearance(p, r.t1), -1e-12);
    EXPECT_GT(clearance(r.t2, s), -1e-12);
    // OpenSim's local cylinder path (its tangent points off the tube) is another path.
    const WrapResult cyl = wrapTorusCylinder(p, s, kTube, kRing, WrapQuadrant());
    ASSERT_TRUE(cyl.wrapped);
    // Measured: its tangent points lie 2 mm and 29 mm off the tube, its length 71 mm
    // from the geodesic's, which is why the torus replaces it.
    EXPECT_GT(std::max(std::fabs(distanceToTorus(cyl.t1)), std::fabs(distanceToTorus(cyl.t2))), 1e-3);
}

TEST(wrapTorus, OpenSimsNoWrapAndQuadrantRules) {
    const WrapQuadrant all;
    // Straight through the hole, clear of the tube: no wrap.
    EXPECT_FALSE(wrapTorus({0.0, 0.01, 0.05}, {0.01, 0.0, -0.05}, kTube, kRing, all).wrapped);
    // P inside the tube.
    EXPECT_FALSE(wrapTorus({0.05, 0.0, 0.005}, {0.09, 0.0, -0.04}, kTube, kRing, all).wrapped);
    // The nearest centre-circle point must be on the quadrant's side: at +x here.
    const Vec3 p(0.09, 0, 0.04), s(0.09, 0, -0.04);
    EXPECT_TRUE(wrapTorus(p, s, kTube, kRing, parseQuadrant("+x")).wrapped);
    EXPECT_FALSE(wrapTorus(p, s, kTube, kRing, parseQuadrant("-x")).wrapped);
    // OpenSim's sign of 0 is +: the centre circle's z = 0 passes "+z", never "-z".
    EXPECT_TRUE(wrapTorus(p, s, kTube, kRing, parseQuadrant("+z")).wrapped);
    EXPECT_FALSE(wrapTorus(p, s, kTube, kRing, parseQuadrant("-z")).wrapped);
}

TEST(wrapTorus, FiniteEverywhereIncludingDegenerateSegments) {
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    std::vector<std::pair<Vec3, Vec3>> segments;
    for (int i = 0; i < 400; ++i) segments.push_back({Vec3(u(rng), u(rng), u(rng)), Vec3(u(rng), u(rng), u(rng))});
    segments.push_back({Vec3(0, 0, 0.05), Vec3(0, 0, -0.05)});          // along the axis
    segments.push_back({Vec3(0.05, 0, 0.05), Vec3(0.05, 0, -0.05)});    // through the tube's centre circle
    segments.push_back({Vec3(0.04, 0, 0.05), Vec3(0.04, 0, -0.05)});    // tangent to the inner side
    segments.push_back({Vec3(-0.08, 0, 0), Vec3(0.08, 0, 0)});          // in the ring's plane
    int wrapped = 0;
    for (const char* qn : {"all", "+x", "-y"})
        for (const auto& [p, s] : segments) {
            const WrapResult r = wrapTorus(p, s, kTube, kRing, parseQuadrant(qn));
            if (!r.wrapped) continue;
            ++wrapped;
            SCOPED_TRACE(testing::Message() << qn << " P " << p << " S " << s);
            ASSERT_TRUE(std::isfinite(r.arc) && r.arc >= 0);
            for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(r.t1[k]) && std::isfinite(r.t2[k]));
            EXPECT_GE(total(r, p, s), (s - p).norm() - 1e-12);
        }
    EXPECT_GT(wrapped, 100);
    std::printf("torus: %d of %zu random and degenerate segments wrap, all finite\n", wrapped, 3 * segments.size());
}

// An arm on a ball-like joint; a ring on it, its axis along the arm; a muscle
// from ground threaded through the ring to the arm.
ModelSpec ringArm() {
    ModelSpec spec;
    spec.name = "ring_arm";
    SegmentSpec arm;
    arm.name = "arm";
    arm.mass = 1;
    arm.inertia = {0.01, 0.01, 0.01, 0, 0, 0};
    spec.segments.push_back(arm);
    JointSpec j;
    j.name = "ball";
    j.parent = "ground";
    j.child = "arm";
    const char* names[3] = {"q1", "q2", "q3"};
    for (int k = 0; k < 3; ++k) {
        CoordinateSpec q;
        q.name = names[k];
        q.rangeMin = -0.5;
        q.rangeMax = 0.5;
        j.coordinates.push_back(q);
    }
    const Vec3d axes[6] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < 6; ++k) {
        j.transform[k].axis = axes[k];
        j.transform[k].function = k < 3 ? FunctionSpec::identity() : FunctionSpec::constant(0);
        if (k < 3) j.transform[k].coordinate = names[k];
    }
    spec.joints.push_back(j);
    WrapSurfaceSpec w;
    w.name = "ring";
    w.kind = WrapSurfaceKind::Torus;
    w.segment = "arm";
    w.innerRadius = 0.008;
    w.outerRadius = 0.03;
    w.frame.translation = {0.1, 0.0, 0.0};
    w.frame.orientation = {0.1, M_PI / 2, 0.2};  // the ring's axis nearly along the arm
    spec.wrapSurfaces.push_back(w);
    MuscleSpec m;
    m.name = "tendon";
    m.parameters = {{"max_isometric_force", 100}, {"optimal_fiber_length", 0.1}, {"tendon_slack_length", 0.2}};
    PathPointSpec o, i;
    o.name = "origin";
    o.segment = "ground";
    o.location = {-0.2, 0.0, 0.01};
    i.name = "insertion";
    i.segment = "arm";
    i.location = {0.3, 0.06, 0.0};
    m.path = {o, i};
    m.wraps.push_back(PathWrapSpec{"ring", -1, -1, {}});
    spec.muscles.push_back(m);
    return spec;
}

TEST(wrapTorus, WrappedMomentArmsMatchCentralDifferences) {
    const ModelSpec spec = ringArm();
    ModelSpec straight = spec;
    straight.muscles[0].wraps.clear();
    const Model model(spec), unwrapped(straight);
    const MomentArmCheck c = checkMomentArms(model, 200, 11);
    EXPECT_LT(c.maxError, 1e-8) << c.worst;
    EXPECT_GT(c.nonZeroSpanned, 300);
    GeometryWorkspace a(model), b(unwrapped);
    int wrapped = 0;
    for (int i = 0; i < 200; ++i) {
        const std::vector<double> q = {-0.5 + 1.0 * i / 200.0, 0.5 * std::sin(i), 0.5 * std::cos(3.0 * i)};
        a.setPose(q);
        b.setPose(q);
        wrapped += a.length(0) > b.length(0) + 1e-6;
    }
    EXPECT_GT(wrapped, 60);
    std::printf("torus: %d of 200 poses wrap; moment arms vs central differences: max error %.2g m\n", wrapped,
                c.maxError);
}

}  // namespace
}  // namespace sinew::test
