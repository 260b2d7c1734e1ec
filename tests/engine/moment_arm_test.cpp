// Moment arms r = -dL/dq from the system Jacobian, on a small model built in
// code whose knee translates (spline functions of the knee angle), whose patella
// is driven by coupler splines, with conditional and moving path points.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "support/moment_arm_check.h"
#include "test_models.h"

namespace sinew::test {
namespace {

TEST(MomentArm, JacobianMatchesFiniteDifferencesOnCoupledKnee) {
    Model model(coupledKneeModel());
    const MomentArmCheck r = checkMomentArms(model, 200, 2026);
    std::printf("coupled knee: max |r_jacobian - r_fd| = %.3g m over %ld comparisons (%d poses, %d skipped)\n",
                r.maxError, r.comparisons, r.posesChecked, r.posesSkipped);
    EXPECT_LE(r.maxError, 1e-7) << r.worst;
    EXPECT_GT(r.posesChecked, 150);
    EXPECT_GT(r.nonZeroSpanned, 1000);  // the check is not vacuous
}

TEST(MomentArm, PathPointsOnGroundWork) {
    // A cable from a fixed pulley on ground to the foot: every coordinate moves it.
    ModelSpec spec = coupledKneeModel();
    MuscleSpec cable = spec.muscles.front();
    cable.name = "cable";
    cable.path.resize(2);
    cable.path[0] = {};
    cable.path[0].name = "pulley";
    cable.path[0].segment = "ground";
    cable.path[0].location = {0.3, 0.5, 0.1};
    cable.path[1] = {};
    cable.path[1].name = "foot";
    cable.path[1].segment = "foot";
    cable.path[1].location = {0.1, 0.02, 0.0};
    spec.muscles.push_back(cable);
    Model model(spec);
    EXPECT_EQ(model.spannedCoordinates(model.findMuscle("cable")).size(), 5u);
    const MomentArmCheck r = checkMomentArms(model, 50, 11);
    EXPECT_LE(r.maxError, 1e-7) << r.worst;
}

TEST(MomentArm, KneeTranslationTermMatters) {
    // The same muscles on a knee without translations: moment arms differ by
    // millimetres, so an engine that dropped the translation term would fail
    // the finite-difference test above by far more than its 1e-7 m tolerance.
    Model coupled(coupledKneeModel(true)), hinge(coupledKneeModel(false));
    GeometryWorkspace a(coupled), b(hinge);
    const int knee = coupled.coordinateIndex("knee_angle");
    std::vector<double> q = coupled.defaultPose();
    double largest = 0;
    std::vector<double> ra(q.size()), rb(q.size());
    for (double deg = -110; deg <= 0; deg += 10) {
        q[knee] = deg * M_PI / 180;
        a.setPose(q);
        b.setPose(q);
        for (int m = 0; m < coupled.numMuscles(); ++m) {
            a.lengthAndMomentArms(m, ra.data());
            b.lengthAndMomentArms(m, rb.data());
            largest = std::max(largest, std::abs(ra[knee] - rb[knee]));
        }
    }
    EXPECT_GT(largest, 2e-3);
}

TEST(MomentArm, SpannedCoordinatesAreTheOnesThatMovePointsRelativeToEachOther) {
    Model model(coupledKneeModel());
    auto names = [&](const char* muscle) {
        std::string s;
        for (int c : model.spannedCoordinates(model.findMuscle(muscle))) s += model.coordinates()[c].name + " ";
        return s;
    };
    EXPECT_EQ(names("quad"), "hip_flexion hip_adduction hip_rotation knee_angle ");
    EXPECT_EQ(names("mover"), "knee_angle ");
    EXPECT_EQ(names("calf"), "knee_angle ankle_angle ");
}

TEST(MomentArm, ConditionalPointLeavesThePathOutsideItsRange) {
    Model model(coupledKneeModel());
    GeometryWorkspace ws(model);
    const int quad = model.findMuscle("quad");
    std::vector<double> q = model.defaultPose();
    const int knee = model.coordinateIndex("knee_angle");
    q[knee] = -90 * M_PI / 180;  // inside [-150, -83.65] deg: three points
    ws.setPose(q);
    EXPECT_EQ(ws.activePointsInGround(quad).size(), 3u);
    q[knee] = -80 * M_PI / 180;  // outside: two points
    ws.setPose(q);
    EXPECT_EQ(ws.activePointsInGround(quad).size(), 2u);
}

TEST(MomentArm, LengthIsTheSumOfSegmentLengthsInGround) {
    Model model(coupledKneeModel());
    GeometryWorkspace ws(model);
    std::vector<double> q = model.defaultPose();
    q[model.coordinateIndex("knee_angle")] = -0.5;
    q[model.coordinateIndex("hip_flexion")] = 0.3;
    ws.setPose(q);
    for (int m = 0; m < model.numMuscles(); ++m) {
        const auto pts = ws.activePointsInGround(m);
        double L = 0;
        for (size_t i = 1; i < pts.size(); ++i)
            L += std::hypot(pts[i][0] - pts[i - 1][0], pts[i][1] - pts[i - 1][1], pts[i][2] - pts[i - 1][2]);
        EXPECT_NEAR(ws.length(m), L, 1e-15);
        EXPECT_GT(L, 0.05);
    }
}

}  // namespace
}  // namespace sinew::test
