// The thelen2003 muscle model: Thelen (2003) curves as OpenSim evaluates them
// (Thelen2003Muscle.cpp: calcfal, calcfpe, calcfse) and their static equilibrium.
#include <gtest/gtest.h>

#include <cmath>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"
#include "thelen2003_muscle.h"

namespace sinew::test {
namespace {

using namespace sinew::thelen2003;

TEST(thelen2003, CurvesPassThroughTheirDefiningPoints) {
    const CurveShapes s;  // OpenSim defaults
    EXPECT_DOUBLE_EQ(activeForceLength(s, 1.0), 1.0);
    EXPECT_NEAR(activeForceLength(s, 1.0 + std::sqrt(s.kshapeActive)), std::exp(-1.0), 1e-15);
    EXPECT_EQ(passiveForceLength(s, 1.0), 0.0);
    EXPECT_NEAR(passiveForceLength(s, 1.0 + s.fmaxMuscleStrain), 1.0, 1e-15);  // F0 at strain e0M
    EXPECT_EQ(tendonForceStrain(s, 0.0), 0.0);
    EXPECT_NEAR(tendonForceStrain(s, s.fmaxTendonStrain), 1.0, 1e-14);  // F0 at strain e0T
}

TEST(thelen2003, TendonToeMeetsTheLinearPartWithOneTangent) {
    // OpenSim's closed-form eToe (the paper rounds it to 0.609 e0T) makes value and
    // slope continuous where the exponential toe hands over to the line.
    CurveShapes s;
    s.fmaxTendonStrain = 0.049;
    const double e3 = std::exp(3.0), eToe = 99.0 * s.fmaxTendonStrain * e3 / (166.0 * e3 - 67.0);
    EXPECT_NEAR(eToe / s.fmaxTendonStrain, 0.609, 1e-3);
    const double h = 1e-7;
    EXPECT_NEAR(tendonForceStrain(s, eToe - 1e-12), 0.33, 1e-9);
    EXPECT_NEAR(tendonForceStrain(s, eToe + 1e-12), 0.33, 1e-9);
    const double below = (tendonForceStrain(s, eToe) - tendonForceStrain(s, eToe - h)) / h;
    const double above = (tendonForceStrain(s, eToe + h) - tendonForceStrain(s, eToe)) / h;
    EXPECT_NEAR(below, above, 1e-4 * above);
}

MuscleSpec muscle(double alpha0) {
    MuscleSpec m;
    m.name = "m";
    m.model = "thelen2003";
    m.parameters = {{"max_isometric_force", 1000}, {"optimal_fiber_length", 0.1},
                    {"tendon_slack_length", 0.25}, {"pennation_angle", alpha0}};
    return m;
}

TEST(thelen2003, EquilibriumBalancesTendonAndFiber) {
    const Thelen2003Muscle m(muscle(0.3), false);
    for (double lMT = 0.30; lMT <= 0.42; lMT += 0.005) {
        const MuscleEquilibrium e = m.equilibrium(lMT, 1.0);
        EXPECT_LT(std::fabs(e.residual), 1e-6) << lMT;
        EXPECT_NEAR(e.tendonLength + e.fiberLength * std::cos(e.pennationAngle), lMT, 1e-12);
        EXPECT_NEAR(e.fiberLength * std::sin(e.pennationAngle), 0.1 * std::sin(0.3), 1e-12);
        EXPECT_NEAR(e.tendonForce, 1000 * tendonForceStrain({}, (e.tendonLength - 0.25) / 0.25), 1e-9);
        EXPECT_GT(e.tendonForce, 0.0);
    }
    const MuscleEquilibrium slack = m.equilibrium(0.2, 1.0);
    EXPECT_EQ(slack.tendonForce, 0.0);
}

TEST(thelen2003, RigidTendonKeepsTheSlackLength) {
    const Thelen2003Muscle m(muscle(0.0), true);
    const MuscleEquilibrium e = m.equilibrium(0.36, 0.5);
    EXPECT_DOUBLE_EQ(e.tendonLength, 0.25);
    EXPECT_NEAR(e.fiberLength, 0.11, 1e-15);
    EXPECT_NEAR(e.tendonForce, 1000 * (0.5 * activeForceLength({}, 1.1) + passiveForceLength({}, 1.1)), 1e-9);
}

TEST(thelen2003, Gait2392MusclesAllBuild) {
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    ModelOptions options;
    options.muscleForces = true;
    const Model model(readModelFile(dir + "/gait2392_thelen2003muscle.osim"), options);
    ASSERT_EQ(model.numMuscles(), 92);
    GeometryWorkspace ws(model);
    ws.setPose(model.defaultPose());
    for (int i = 0; i < model.numMuscles(); ++i) {
        const MuscleEquilibrium e = model.muscleModel(i).equilibrium(ws.length(i), 1.0);
        EXPECT_TRUE(std::isfinite(e.tendonForce)) << model.muscleName(i);
        EXPECT_LT(std::fabs(e.residual), 1e-6) << model.muscleName(i);
    }
}

}  // namespace
}  // namespace sinew::test
