// arm26.osim's wrap ellipsoids (OpenSim's WrapEllipsoid, with quadrants z and -y)
// are applied: no "not applied" warning, BIClong and TRIlong longer than straight
// where they wrap, moment arms against central differences, and how far Sinew's
// shortest path is from the planar curve of OpenSim's construction.
#include <gtest/gtest.h>

#include <cstdio>

#include "model/model.h"
#include "model/model_impl.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/moment_arm_check.h"
#include "path/wrap_ellipsoid.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

TEST(osim_wrap, Arm26EllipsoidsBendBicepsAndTricepsWithExactMomentArms) {
    loadBuildPlugins();
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const ModelSpec spec = readModelFile(dir + "/arm26.osim");
    for (const std::string& w : spec.importWarnings) EXPECT_EQ(w.find("not applied"), std::string::npos) << w;
    const WrapSurfaceSpec* bic = spec.findWrapSurface("BIClonghh");
    const WrapSurfaceSpec* tri = spec.findWrapSurface("TRIlonghh");
    ASSERT_NE(bic, nullptr);
    ASSERT_NE(tri, nullptr);
    EXPECT_EQ(bic->kind, WrapSurfaceKind::Ellipsoid);
    EXPECT_EQ(bic->quadrant, "-y");
    EXPECT_EQ(tri->quadrant, "+z");
    EXPECT_EQ(tri->dimensions[0], 0.035);
    // The same model with the ellipsoids made inactive: their paths go straight there.
    ModelSpec straight = spec;
    for (auto& w : straight.wrapSurfaces)
        if (w.kind == WrapSurfaceKind::Ellipsoid) w.active = false;
    const Model wrapped(spec), unwrapped(straight);
    GeometryWorkspace a(wrapped), b(unwrapped);
    const int shoulder = wrapped.coordinateIndex("r_shoulder_elev"), elbow = wrapped.coordinateIndex("r_elbow_flex");
    for (const char* muscle : {"BIClong", "TRIlong"}) {
        const int m = wrapped.findMuscle(muscle);
        int wraps = 0;
        double most = 0;
        for (int i = 0; i <= 20; ++i)
            for (int j = 0; j <= 4; ++j) {
                std::vector<double> q = wrapped.defaultPose();
                q[shoulder] = -1.5 + 4.6 * i / 20.0;
                q[elbow] = 2.4 * j / 4.0;
                a.setPose(q);
                b.setPose(q);
                const double longer = a.length(m) - b.length(m);
                EXPECT_GT(longer, -1e-12) << muscle;  // wrapping never shortens
                wraps += longer > 1e-6;
                most = std::max(most, longer);
            }
        EXPECT_GT(wraps, 5) << muscle;
        std::printf("arm26 %s: over its ellipsoid at %d of 105 poses, up to %.2f mm longer than straight\n", muscle,
                    wraps, 1e3 * most);
    }
    // Exact against central differences where the paths are stationary: with the
    // cylinders left out, since Sinew's cylinders are OpenSim's (wrap_geometry.h),
    // whose moment arms are those of OpenSim's unit tension, not -dL/dq; TRIlong
    // then wraps over its ellipsoid alone.
    ModelSpec ellipsoidsOnly = spec;
    for (auto& w : ellipsoidsOnly.wrapSurfaces)
        if (w.kind == WrapSurfaceKind::Cylinder) w.active = false;
    const MomentArmCheck c = checkMomentArms(Model(ellipsoidsOnly), 200, 5);
    EXPECT_LT(c.maxError, 1e-8) << c.worst;
    std::printf("arm26 moment arms vs central differences: max error %.2g m (%ld comparisons; %s)\n", c.maxError,
                c.comparisons, c.worst.c_str());
}

// How far Sinew's shortest path over BIClong's ellipsoid is from a planar
// curve like OpenSim's: in the plane through P, S and c1, round c1's side
// (wrapEllipsoidPlanar; OpenSim's "midpoint" method, where arm26 asks for
// "hybrid", which blends in a fan of closest points, so this measures the
// construction, not OpenSim's exact numbers). Same wrap decision both ways.
TEST(osim_wrap, Arm26BicepsShortestPathAgainstThePlanarCurve) {
    loadBuildPlugins();
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    ModelSpec spec = readModelFile(dir + "/arm26.osim");
    const WrapSurfaceSpec surface = *spec.findWrapSurface("BIClonghh");
    for (auto& w : spec.wrapSurfaces) w.active = false;  // the straight stretch's ends
    const Model model(spec);
    GeometryWorkspace ws(model);
    const int m = model.findMuscle("BIClong");
    const int shoulder = model.coordinateIndex("r_shoulder_elev"), elbow = model.coordinateIndex("r_elbow_flex");
    const SimTK::Rotation R_SW(SimTK::BodyRotationSequence, surface.frame.orientation[0], SimTK::XAxis,
                               surface.frame.orientation[1], SimTK::YAxis, surface.frame.orientation[2], SimTK::ZAxis);
    const SimTK::Vec3 p_SW(surface.frame.translation[0], surface.frame.translation[1], surface.frame.translation[2]);
    const SimTK::Vec3 radii(surface.dimensions[0], surface.dimensions[1], surface.dimensions[2]);
    const WrapQuadrant q = parseQuadrant(surface.quadrant);
    int wrapped = 0;
    double most = 0, sum = 0, shorter = 0;
    for (int i = 0; i <= 60; ++i) {
        std::vector<double> pose = model.defaultPose();
        pose[shoulder] = -1.5 + 4.6 * i / 60.0;
        pose[elbow] = 1.0;
        ws.setPose(pose);
        std::array<double, 9> R;
        std::array<double, 3> o;
        ws.segmentPose(surface.segment, R, o);
        const SimTK::Mat33 R_GS(R[0], R[1], R[2], R[3], R[4], R[5], R[6], R[7], R[8]);
        const auto points = ws.activePointsInGround(m);
        // The wrap's range is points 2-3.
        const auto inW = [&](const std::array<double, 3>& x) {
            return ~R_SW * (~R_GS * (SimTK::Vec3(x[0], x[1], x[2]) - SimTK::Vec3(o[0], o[1], o[2])) - p_SW);
        };
        const SimTK::Vec3 P = inW(points[1]), S = inW(points[2]);
        const WrapResult g = wrapEllipsoid(P, S, radii, q), planar = wrapEllipsoidPlanar(P, S, radii, q);
        ASSERT_EQ(g.wrapped, planar.wrapped);
        if (!g.wrapped) continue;
        const double lg = (g.t1 - P).norm() + g.arc + (S - g.t2).norm();
        const double lp = (planar.t1 - P).norm() + planar.arc + (S - planar.t2).norm();
        ++wrapped;
        most = std::max(most, std::fabs(lp - lg));
        sum += std::fabs(lp - lg);
        shorter = std::min(shorter, lp - lg);  // round the far side the stationary path can be longer
    }
    EXPECT_GT(wrapped, 10);
    std::printf("arm26 BIClong over BIClonghh, shoulder swept at 57 deg elbow flexion: %d of 61 poses wrap; planar "
                "curve and Sinew's path differ by %.3f mm on average, %.3f mm at most (planar shorter by up to %.3f mm)\n",
                wrapped, 1e3 * sum / std::max(1, wrapped), 1e3 * most, std::fabs(1e3 * shorter));
}

}  // namespace
}  // namespace sinew::test
