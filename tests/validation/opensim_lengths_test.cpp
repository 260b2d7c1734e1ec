// OpenSim's own musculotendon lengths reproduced from the .osim file it used.
//
// Oracle: ../shared/reference/opensim-outputs/gait1018_lengths/ (README section 2),
// opensim-org/opensim-core @ 0435b081: walk_gait1018_subject01.osim (OpenSim doc
// v30000: joints inside bodies, PinJoints, WeldJoints, MultiplierFunction-scaled
// SimmSplines, MovingPathPoints, ConditionalPathPoints) driven by
// walk_gait1018_state_reference.mot (degrees, path-style labels); OpenSim 4.4.1's
// lengths of all 18 muscles in
// std_testGeometryPathWrapping_walk_gait1018_muscle_lengths.sto. Tolerance 1e-6 m,
// OpenSim's own in testGeometryPathWrapping.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "model/model.h"
#include "motion/motion_file.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

TEST(opensim_lengths, Gait1018WalkingMatchesOpenSim) {
    std::string dir;
    if (!referenceDir("opensim-outputs/gait1018_lengths", dir)) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    const Model model(readModelFile(dir + "/walk_gait1018_subject01.osim"));
    const MotionTable motion = readMotionFile(dir + "/walk_gait1018_state_reference.mot");
    const MotionTable expected =
        readMotionFile(dir + "/std_testGeometryPathWrapping_walk_gait1018_muscle_lengths.sto");
    ASSERT_TRUE(motion.inDegrees);
    ASSERT_EQ(motion.rows.size(), 151u);
    ASSERT_EQ(expected.rows.size(), motion.rows.size());
    ASSERT_EQ(expected.labels.size(), 18u);

    // Column -> coordinate index; degrees to radians for the rotational ones only.
    std::vector<int> coordinate(motion.labels.size(), -1);
    for (size_t j = 0; j < motion.labels.size(); ++j) {
        coordinate[j] = model.findCoordinate(coordinateOfLabel(motion.labels[j]));
        ASSERT_GE(coordinate[j], 0) << motion.labels[j];
    }
    std::vector<int> muscle;
    for (const auto& label : expected.labels) {
        // "/forceset/<muscle>|length"
        const std::string name = label.substr(10, label.find('|') - 10);
        muscle.push_back(model.findMuscle(name));
        ASSERT_GE(muscle.back(), 0) << name;
    }

    GeometryWorkspace ws(model);
    double maxError = 0;
    std::string worst;
    for (size_t i = 0; i < motion.rows.size(); ++i) {
        std::vector<double> pose = model.defaultPose();
        for (size_t j = 0; j < coordinate.size(); ++j) {
            const bool rotational = model.coordinates()[coordinate[j]].motion == MotionType::Rotational;
            pose[coordinate[j]] = motion.rows[i][j] * (rotational && motion.inDegrees ? M_PI / 180.0 : 1.0);
        }
        ws.setPose(pose);
        for (size_t k = 0; k < muscle.size(); ++k) {
            const double error = std::fabs(ws.length(muscle[k]) - expected.rows[i][k]);
            if (error > maxError) {
                maxError = error;
                worst = expected.labels[k] + " at t = " + std::to_string(motion.time[i]);
            }
        }
    }
    std::printf("gait1018 walking, 151 frames x 18 muscles: max |L - L_OpenSim| = %.3g m (%s)\n", maxError,
                worst.c_str());
    EXPECT_LT(maxError, 1e-6) << worst;
}

}  // namespace
}  // namespace sinew::test
