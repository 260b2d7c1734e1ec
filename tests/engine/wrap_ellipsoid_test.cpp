// Wrapping over an ellipsoid (engine/path/wrap_ellipsoid): the path against a
// brute-force shortest path over the surface (tests/support/shortest_path_search,
// a polyline minimised vertex by vertex), tangency of the straight parts, the
// sphere wrap for a sphere, OpenSim's no-wrap and quadrant rules, and wrapped
// moment arms against central differences on a moving body.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "path/wrap_ellipsoid.h"
#include "support/moment_arm_check.h"
#include "support/shortest_path_search.h"

namespace sinew::test {
namespace {

using SimTK::Vec3;

Vec3 divide(const Vec3& x, const Vec3& a) { return {x[0] / a[0], x[1] / a[1], x[2] / a[2]}; }
Vec3 times(const Vec3& x, const Vec3& a) { return {x[0] * a[0], x[1] * a[1], x[2] * a[2]}; }

SearchSurface ellipsoidSurface(const Vec3& a) {
    const Vec3 inv2(1 / (a[0] * a[0]), 1 / (a[1] * a[1]), 1 / (a[2] * a[2]));
    SearchSurface s;
    s.w = [=](const Vec3& x) { return times(x, inv2); };
    s.dw = [=](const Vec3&, const Vec3& v) { return times(v, inv2); };
    s.retract = [=](const Vec3& x) {
        const Vec3 y = divide(x, a);
        return times(y / y.norm(), a);
    };
    return s;
}

double total(const WrapResult& r, const Vec3& p, const Vec3& s) {
    return (r.t1 - p).norm() + r.arc + (s - r.t2).norm();
}

// |cos| of the angle between the straight part at a tangent point and the normal there.
double tangencyError(const Vec3& a, const Vec3& t, const Vec3& other) {
    const Vec3 n = divide(divide(t, a), a);
    const Vec3 d = other - t;
    return std::fabs(SimTK::dot(n, d)) / (n.norm() * d.norm());
}

// The brute-force search seeded with points between the wrap's tangent points
// (the scaled sphere's great circle, the short way): it finds its own.
SearchResult bruteForce(const Vec3& a, const Vec3& p, const Vec3& s, const WrapResult& r) {
    const Vec3 u = divide(r.t1, a), v = divide(r.t2, a);
    const double angle = std::acos(std::min(1.0, SimTK::dot(u, v)));
    std::vector<Vec3> seed;
    for (int i = 0; i <= 4; ++i) {
        const double t = i / 4.0;
        const Vec3 y = angle > 1e-9 ? (std::sin((1 - t) * angle) * u + std::sin(t * angle) * v) / std::sin(angle)
                                    : u;
        seed.push_back(times(y, a));
    }
    return searchShortestPath(ellipsoidSurface(a), p, s, seed);
}

struct Case {
    Vec3 p, s;
};

// P, S pairs around an ellipsoid of semi-axes near 3 cm, whose segments cross it.
const Case kCases[] = {
    {{-0.08, 0.01, 0.005}, {0.07, 0.004, -0.01}},
    {{-0.05, 0.004, 0.002}, {0.045, 0.0, -0.004}},
    {{-0.06, 0.035, 0.01}, {0.02, -0.06, 0.015}},
    {{0.01, 0.09, 0.02}, {-0.015, -0.07, -0.01}},
    {{-0.07, -0.02, 0.03}, {0.06, 0.03, -0.01}},
};

TEST(wrapEllipsoid, MatchesBruteForceShortestPathAndMeetsTheSurfaceTangentially) {
    const Vec3 shapes[] = {{0.03, 0.03, 0.03}, {0.03, 0.0301, 0.0299}, {0.036, 0.03, 0.025},
                           {0.045, 0.025, 0.02}, {0.06, 0.02, 0.015}};
    double worst = 0, worstTangency = 0;
    int compared = 0;
    for (const Vec3& a : shapes) {
        for (const Case& c : kCases) {
            const WrapResult r = wrapEllipsoid(c.p, c.s, a, WrapQuadrant());
            if (!r.wrapped) continue;
            SCOPED_TRACE(testing::Message() << "radii " << a << " P " << c.p << " S " << c.s);
            const double L = total(r, c.p, c.s);
            const SearchResult b = bruteForce(a, c.p, c.s, r);
            EXPECT_NEAR(L, b.length, 1e-5);
            // Shortest: never longer than the polyline the search found, beyond its own error.
            EXPECT_LT(L, b.finestLength + 1e-5);
            worst = std::max(worst, std::fabs(L - b.length));
            worstTangency = std::max({worstTangency, tangencyError(a, r.t1, c.p), tangencyError(a, r.t2, c.s)});
            EXPECT_LT(tangencyError(a, r.t1, c.p), 1e-9);
            EXPECT_LT(tangencyError(a, r.t2, c.s), 1e-9);
            // On the surface (T2 within the geodesic's Runge-Kutta error).
            EXPECT_NEAR(divide(r.t1, a).norm(), 1.0, 1e-12);
            EXPECT_NEAR(divide(r.t2, a).norm(), 1.0, 1e-6);
            // Never longer than the planar curve it starts from.
            EXPECT_LE(L, total(wrapEllipsoidPlanar(c.p, c.s, a, WrapQuadrant()), c.p, c.s) + 1e-10);
            ++compared;
        }
    }
    EXPECT_GE(compared, 20);
    std::printf("ellipsoid vs brute-force shortest path: %d cases, max length error %.2g m, max tangency "
                "|cos| %.2g\n",
                compared, worst, worstTangency);
}

TEST(wrapEllipsoid, ASphereOrNearlyOneGivesTheSphereWrap) {
    const double r = 0.03;
    for (const Case& c : kCases) {
        const WrapResult sphere = wrapSphere(c.p, c.s, r, WrapQuadrant());
        ASSERT_TRUE(sphere.wrapped);
        const WrapResult exact = wrapEllipsoid(c.p, c.s, Vec3(r), WrapQuadrant());
        ASSERT_TRUE(exact.wrapped);
        EXPECT_NEAR(total(exact, c.p, c.s), total(sphere, c.p, c.s), 1e-10);  // Runge-Kutta's error
        EXPECT_NEAR((exact.t1 - sphere.t1).norm(), 0, 1e-10);
        EXPECT_NEAR((exact.t2 - sphere.t2).norm(), 0, 1e-10);
        // Radii 1e-7 apart: the path moves by about that much, no more.
        const WrapResult nearly = wrapEllipsoid(c.p, c.s, Vec3(r, r * (1 + 1e-7), r * (1 - 1e-7)), WrapQuadrant());
        ASSERT_TRUE(nearly.wrapped);
        EXPECT_NEAR(total(nearly, c.p, c.s), total(sphere, c.p, c.s), 1e-8);
        EXPECT_NEAR((nearly.t1 - sphere.t1).norm(), 0, 1e-7);
    }
}

TEST(wrapEllipsoid, OpenSimsNoWrapRules) {
    const Vec3 a(0.04, 0.03, 0.02);
    const WrapQuadrant all;
    // Crossing: wraps.
    ASSERT_TRUE(wrapEllipsoid({-0.08, 0.01, 0}, {0.08, 0.01, 0}, a, all).wrapped);
    // P inside.
    EXPECT_FALSE(wrapEllipsoid({-0.03, 0.01, 0}, {0.08, 0.01, 0}, a, all).wrapped);
    // S inside.
    EXPECT_FALSE(wrapEllipsoid({-0.08, 0.01, 0}, {0.0, 0.0, 0.019}, a, all).wrapped);
    // The segment passes beside it (y = 0.031 > b), or stops short of it.
    EXPECT_FALSE(wrapEllipsoid({-0.08, 0.031, 0}, {0.08, 0.031, 0}, a, all).wrapped);
    EXPECT_FALSE(wrapEllipsoid({-0.08, 0.01, 0}, {-0.05, 0.01, 0}, a, all).wrapped);
    // A quadrant does not make a passing segment wrap (unlike a cylinder's).
    EXPECT_FALSE(wrapEllipsoid({-0.08, 0.031, 0}, {0.08, 0.031, 0}, a, parseQuadrant("-y")).wrapped);
    // Through it, P and S almost in the same direction from the centre (OpenSim: within 1e-4 of collinear).
    EXPECT_FALSE(wrapEllipsoid({0.2, 0.0, 0.0}, {0.0399, 0.0001, 0.0}, a, all).wrapped);
}

TEST(wrapEllipsoid, QuadrantChoosesTheSide) {
    const Vec3 a(0.04, 0.03, 0.02);
    const Vec3 p(-0.08, 0.002, 0.006), s(0.08, -0.001, 0.004);
    // Unconstrained: OpenSim's side, that of the surface point nearest the
    // chord's middle: over +z (the segment passes above the centre).
    const WrapResult free = wrapEllipsoid(p, s, a, WrapQuadrant());
    ASSERT_TRUE(free.wrapped);
    EXPECT_GT(free.t1[2], 0);
    EXPECT_GT(free.t2[2], 0);
    // "+z" is the same; "-z" goes under, longer.
    const WrapResult over = wrapEllipsoid(p, s, a, parseQuadrant("+z"));
    ASSERT_TRUE(over.wrapped);
    EXPECT_NEAR(total(over, p, s), total(free, p, s), 1e-15);
    const WrapResult under = wrapEllipsoid(p, s, a, parseQuadrant("-z"));
    ASSERT_TRUE(under.wrapped);
    EXPECT_LT(under.t1[2], 0);
    EXPECT_LT(under.t2[2], 0);
    EXPECT_GT(total(under, p, s), total(free, p, s) + 1e-4);
    EXPECT_LT(tangencyError(a, under.t1, p), 1e-9);
    EXPECT_NEAR(total(under, p, s), bruteForce(a, p, s, under).length, 1e-5);
    EXPECT_NEAR(total(free, p, s), bruteForce(a, p, s, free).length, 1e-5);
}

TEST(wrapEllipsoid, FiniteEverywhereIncludingDegenerateSegments) {
    // Random segments round shapes from a sphere to a needle, every quadrant,
    // and the degenerate ones: through the centre, tangent, ends just off the
    // surface. Every result is finite; a wrapped path is never shorter than
    // the segment and its tangent points are on the surface.
    std::mt19937 rng(13);
    std::uniform_real_distribution<double> u(-1, 1);
    const Vec3 shapes[] = {{0.03, 0.03, 0.03}, {0.035, 0.02, 0.02}, {0.06, 0.02, 0.015}, {0.1, 0.01, 0.01}};
    const char* quadrants[] = {"all", "+x", "-y", "+z"};
    int wrapped = 0, count = 0;
    for (const Vec3& a : shapes)
        for (const char* qn : quadrants) {
            const WrapQuadrant q = parseQuadrant(qn);
            std::vector<std::pair<Vec3, Vec3>> segments;
            for (int i = 0; i < 150; ++i)
                segments.push_back({times(Vec3(u(rng), u(rng), u(rng)), 3 * a), times(Vec3(u(rng), u(rng), u(rng)), 3 * a)});
            const Vec3 x(a[0] * 2, 0, 0);
            segments.push_back({x, -x});                                     // through the centre along x
            segments.push_back({Vec3(0, 2 * a[1], 0), Vec3(0, -2 * a[1], 0)});  // along y
            segments.push_back({Vec3(-2 * a[0], a[1], 0), Vec3(2 * a[0], a[1], 0)});  // tangent
            segments.push_back({Vec3(a[0] * (1 + 1e-12), 0, 0), Vec3(-2 * a[0], 0.5 * a[1], 0.1 * a[2])});
            segments.push_back({Vec3(a[0], 0, 0), Vec3(-2 * a[0], 0.1 * a[1], 0)});  // P on the surface
            for (const auto& [p, s] : segments) {
                const WrapResult r = wrapEllipsoid(p, s, a, q);
                ++count;
                if (!r.wrapped) continue;
                ++wrapped;
                SCOPED_TRACE(testing::Message() << "radii " << a << " " << qn << " P " << p << " S " << s);
                ASSERT_TRUE(std::isfinite(r.arc) && r.arc >= 0);
                for (int k = 0; k < 3; ++k) ASSERT_TRUE(std::isfinite(r.t1[k]) && std::isfinite(r.t2[k]));
                EXPECT_GE(total(r, p, s), (s - p).norm() - 1e-12);
                EXPECT_NEAR(divide(r.t1, a).norm(), 1.0, 1e-6);
                EXPECT_NEAR(divide(r.t2, a).norm(), 1.0, 1e-6);
            }
        }
    EXPECT_GT(wrapped, count / 10);
    std::printf("ellipsoid: %d of %d random and degenerate segments wrap, all finite\n", wrapped, count);
}

// An arm on a ball-like joint about ground's origin; an ellipsoid on the arm
// near the joint; a muscle from ground over it to the arm.
ModelSpec ellipsoidArm(const std::string& quadrant) {
    ModelSpec spec;
    spec.name = "ellipsoid_arm";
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
        q.rangeMin = k == 0 ? -0.8 : -0.4;
        q.rangeMax = k == 0 ? 0.8 : 0.4;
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
    w.name = "condyle";
    w.kind = WrapSurfaceKind::Ellipsoid;
    w.segment = "arm";
    w.dimensions = {0.05, 0.035, 0.025};
    w.frame.orientation = {0.2, -0.3, 0.4};
    w.frame.translation = {0.005, -0.004, 0.003};
    w.quadrant = quadrant;
    spec.wrapSurfaces.push_back(w);
    MuscleSpec m;
    m.name = "cable";
    m.parameters = {{"max_isometric_force", 100}, {"optimal_fiber_length", 0.1}, {"tendon_slack_length", 0.2}};
    PathPointSpec o, i;
    o.name = "origin";
    o.segment = "ground";
    o.location = {-0.25, 0.02, 0.01};
    i.name = "insertion";
    i.segment = "arm";
    i.location = {0.2, 0.015, -0.02};
    m.path = {o, i};
    m.wraps.push_back(PathWrapSpec{"condyle", -1, -1, {}});
    spec.muscles.push_back(m);
    return spec;
}

TEST(wrapEllipsoid, WrappedMomentArmsMatchCentralDifferences) {
    for (const char* quadrant : {"all", "-y", "+z"}) {
        SCOPED_TRACE(quadrant);
        const ModelSpec spec = ellipsoidArm(quadrant);
        ModelSpec straight = spec;
        straight.muscles[0].wraps.clear();
        const Model model(spec), unwrapped(straight);
        const MomentArmCheck c = checkMomentArms(model, 200, 7);
        EXPECT_LT(c.maxError, 1e-8) << c.worst;
        EXPECT_GT(c.nonZeroSpanned, 300);
        GeometryWorkspace a(model), b(unwrapped);
        int wrapped = 0;
        for (int i = 0; i < 200; ++i) {
            const std::vector<double> q = {-0.8 + 1.6 * i / 200.0, 0.4 * std::sin(i), 0.4 * std::cos(3.0 * i)};
            a.setPose(q);
            b.setPose(q);
            wrapped += a.length(0) > b.length(0) + 1e-6;
        }
        EXPECT_GT(wrapped, 30);
        std::printf("ellipsoid (%s): %d of 200 poses wrap; moment arms vs central differences: max error %.2g m\n",
                    quadrant, wrapped, c.maxError);
    }
}

}  // namespace
}  // namespace sinew::test
