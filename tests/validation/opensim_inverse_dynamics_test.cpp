// OpenSim's inverse dynamics of subject01's walk reproduced (issue 15).
//
// Oracle: ../shared/reference/opensim-pipelines/gait2354/ (README there):
// subject01_simbody.osim with subject01_Setup_InverseDynamics.xml (6 Hz
// low-pass, 0.4-1.6 s, the ground reactions of subject01_walk1_grf.xml), the
// motion OutputReference/subject01_walk1_ik.mot (the one the stored result was
// computed from), against OutputReference/ResultsInverseDynamics/inverse_dynamics.sto.
// Acceptance: every generalized force within 2% of its range over the trial
// (or 1 N m / 1 N, whichever is larger), frame by frame. OpenSim 4.6 itself
// reproduces the file to 7e-5 (OpenSim46/); so does Sinew (worst 6.7e-5 N m,
// 1.2e-6 of the range, pelvis_tilt), checked here to 1e-3 N m.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "inverse/inverse_dynamics.h"
#include "model/model.h"
#include "motion/external_loads.h"
#include "motion/motion_file.h"
#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

TEST(opensim_inverse_dynamics, Subject01WalkMatchesOpenSim) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    const InverseDynamicsSetup setup = readInverseDynamicsSetup(dir + "/subject01_Setup_InverseDynamics.xml");
    EXPECT_EQ(setup.modelFile, dir + "/subject01_simbody.osim");
    EXPECT_EQ(setup.externalLoadsFile, dir + "/subject01_walk1_grf.xml");
    EXPECT_EQ(setup.lowpassCutoff, 6.0);
    EXPECT_EQ(setup.startTime, 0.4);
    EXPECT_EQ(setup.endTime, 1.6);
    ASSERT_EQ(setup.forcesToExclude, std::vector<std::string>{"Muscles"});
    EXPECT_EQ(setup.outputGenForceFile, "inverse_dynamics.sto");

    const Model model(withoutMuscles(readModelFile(setup.modelFile)));
    const MotionTable motion = readMotionFile(dir + "/OutputReference/subject01_walk1_ik.mot");
    InverseDynamicsOptions options;
    options.lowpassCutoff = setup.lowpassCutoff;
    options.startTime = setup.startTime;
    options.endTime = setup.endTime;
    options.externalLoads = std::make_shared<const ExternalLoads>(readExternalLoads(setup.externalLoadsFile));
    ASSERT_EQ(options.externalLoads->forces().size(), 2u);
    EXPECT_EQ(options.externalLoads->forces()[0].appliedToBody, "calcn_r");
    const Table got = inverseDynamics(model, motion, options);

    const MotionTable want = readMotionFile(dir + "/OutputReference/ResultsInverseDynamics/inverse_dynamics.sto");
    ASSERT_EQ(got.numRows(), want.rows.size());
    ASSERT_EQ(got.numColumns(), want.labels.size() + 1);
    double worstPercent = 0;
    std::string worstName;
    for (size_t j = 0; j < want.labels.size(); ++j) {
        const int c = got.findColumn(want.labels[j]);
        ASSERT_GE(c, 0) << want.labels[j];
        double lo = INFINITY, hi = -INFINITY, worst = 0;
        for (size_t i = 0; i < want.rows.size(); ++i) {
            lo = std::min(lo, want.rows[i][j]);
            hi = std::max(hi, want.rows[i][j]);
        }
        const double range = hi - lo, tolerance = std::max(0.02 * range, 1.0);
        for (size_t i = 0; i < want.rows.size(); ++i) {
            EXPECT_NEAR(got.number(i, 0), want.time[i], 5e-8) << "frame " << i;
            const double e = std::abs(got.number(i, c) - want.rows[i][j]);
            worst = std::max(worst, e);
            EXPECT_LE(e, tolerance) << want.labels[j] << " at t = " << want.time[i];
        }
        // Far inside it: the file's 8 printed digits are about 1e-5 of the largest values.
        EXPECT_LT(worst, 1e-3) << want.labels[j];
        const double percent = range > 0 ? 100 * worst / range : 0;
        if (percent > worstPercent) {
            worstPercent = percent;
            worstName = want.labels[j];
        }
        std::printf("  %-26s worst %.3g %s (%.3g%% of its range %.4g)\n", want.labels[j].c_str(), worst,
                    want.labels[j].find("_force") != std::string::npos ? "N" : "N m", percent, range);
    }
    std::printf("subject01 walk, %zu frames: worst %.3g%% of range (%s)\n", want.rows.size(), worstPercent,
                worstName.c_str());

    // OpenSim 4.6 run on the same files here (OpenSim46/): the same numbers, to the 8 decimals it prints.
    const MotionTable os46 = readMotionFile(dir + "/OpenSim46/inverse_dynamics_from_OutputReference_ik.sto");
    ASSERT_EQ(os46.rows.size(), got.numRows());
    double worst46 = 0;
    for (size_t j = 0; j < os46.labels.size(); ++j) {
        const int c = got.findColumn(os46.labels[j]);
        ASSERT_GE(c, 0) << os46.labels[j];
        for (size_t i = 0; i < os46.rows.size(); ++i)
            worst46 = std::max(worst46, std::abs(got.number(i, c) - os46.rows[i][j]));
    }
    std::printf("against OpenSim 4.6 on the same motion: worst %.3g (N m or N)\n", worst46);
    EXPECT_LT(worst46, 1e-6);
}

}  // namespace
}  // namespace sinew::test
