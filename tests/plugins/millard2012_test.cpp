// The millard2012 muscle model: OpenSim's Millard2012EquilibriumMuscle curves
// (quintic Bezier corners, SmoothSegmentedFunctionFactory) through the points and
// slopes their parameters define, smooth at every join, and their static equilibrium.
#include <gtest/gtest.h>

#include <cmath>

#include "millard2012_muscle.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

using namespace sinew::millard2012;

double slope(const QuinticBezierCurve& c, double x, double h = 1e-7) { return (c.value(x + h) - c.value(x - h)) / (2 * h); }

TEST(millard2012, DefaultCurvesPassThroughTheirDefiningPoints) {
    const CurveParameters p;
    const Curves c = makeCurves(p);
    EXPECT_NEAR(c.active->value(1.0), 1.0, 1e-14);               // peak at l0
    EXPECT_NEAR(slope(*c.active, 1.0), 0.0, 1e-6);
    EXPECT_NEAR(c.active->value(0.2), p.activeMinimumValue, 1e-15);  // floor outside the active range
    EXPECT_NEAR(c.active->value(2.0), p.activeMinimumValue, 1e-15);
    EXPECT_EQ(c.passive->value(1.0), 0.0);                        // no passive force below 1 + e0
    EXPECT_NEAR(c.passive->value(1.7), 1.0, 1e-14);               // F0 at strain 0.7
    EXPECT_NEAR(slope(*c.passive, 1.7 + 1e-3), 2.0 / 0.7, 1e-6);  // then the line of stiffness 2 / (e1 - e0)
    EXPECT_EQ(c.tendon->value(1.0), 0.0);
    const double kIso = 1.375 / 0.049, xToe = 1.049 + (2.0 / 3.0 - 1.0) / kIso;
    EXPECT_NEAR(c.tendon->value(xToe), 2.0 / 3.0, 1e-14);         // end of the toe
    EXPECT_NEAR(c.tendon->value(1.049), 1.0, 1e-14);              // F0 at strain 0.049
    EXPECT_NEAR(slope(*c.tendon, 1.049), kIso, 1e-5);
}

TEST(millard2012, CurvesAreSmoothAcrossTheirJoins) {
    const Curves c = makeCurves({});
    // Left and right slopes agree everywhere (the corners are C2 by construction):
    // at a kink they would differ by O(1); on a smooth curve by about f'' h.
    const double h = 1e-6;
    for (const auto* curve : {c.active.get(), c.passive.get(), c.tendon.get()}) {
        double worst = 0;
        for (double x = 0.3; x < 2.0; x += 0.00025) {
            const double left = (curve->value(x) - curve->value(x - h)) / h;
            const double right = (curve->value(x + h) - curve->value(x)) / h;
            worst = std::max(worst, std::fabs(right - left));
        }
        EXPECT_LT(worst, 0.02);
    }
}

TEST(millard2012, EquilibriumBalancesTendonAndFiber) {
    MuscleSpec m;
    m.name = "m";
    m.model = "millard2012";
    m.parameters = {{"max_isometric_force", 1000}, {"optimal_fiber_length", 0.1},
                    {"tendon_slack_length", 0.25}, {"pennation_angle", 0.2}};
    const Millard2012Muscle muscle(m, false);
    // Damped by default (fiber_damping 0.1): OpenSim then sets the active curve's floor to 0.
    const Curves c = makeCurves(asOpenSimFinalizes({}, true));
    for (double lMT = 0.30; lMT <= 0.42; lMT += 0.01) {
        const MuscleEquilibrium e = muscle.equilibrium(lMT, 0.7);
        EXPECT_LT(std::fabs(e.residual), 1e-6) << lMT;
        EXPECT_NEAR(e.tendonForce, 1000 * c.tendon->value(e.tendonLength / 0.25), 1e-9);
        EXPECT_NEAR(e.activeFiberForce, 700 * c.active->value(e.normalizedFiberLength), 1e-9);
    }
}

TEST(millard2012, InconsistentOptionalPropertiesAreRefused) {
    MuscleSpec m;
    m.name = "m";
    m.parameters = {{"max_isometric_force", 1000}, {"optimal_fiber_length", 0.1}, {"tendon_slack_length", 0.25},
                    {"tendon_curviness", 0.5}};
    try {
        Millard2012Muscle muscle(m, false);
        FAIL() << "expected a ModelError";
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("must all be given or none"), std::string::npos) << e.what();
    }
}

TEST(millard2012, Gait10dof18muscMusclesAllBuild) {
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    ModelOptions options;
    options.muscleForces = true;
    const Model model(readModelFile(dir + "/gait10dof18musc.osim"), options);
    ASSERT_EQ(model.numMuscles(), 18);
    EXPECT_EQ(model.spec().muscles[0].parameter("active_minimum_value", -1), 0.0);  // read from the file
    GeometryWorkspace ws(model);
    ws.setPose(model.defaultPose());
    for (int i = 0; i < model.numMuscles(); ++i) {
        const MuscleEquilibrium e = model.muscleModel(i).equilibrium(ws.length(i), 1.0);
        EXPECT_LT(std::fabs(e.residual), 1e-6) << model.muscleName(i);
    }
}

}  // namespace
}  // namespace sinew::test
