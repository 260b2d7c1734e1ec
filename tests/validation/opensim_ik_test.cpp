// OpenSim's inverse kinematics of its gait2354 walking trial reproduced.
//
// Oracle: ../shared/reference/opensim-pipelines/gait2354/ (README there):
// subject01_walk1.trc with subject01_Setup_IK.xml on subject01_simbody.osim;
// OpenSim's result OutputReference/subject01_walk1_ik.mot (degrees), and
// OpenSim 4.6's per-frame marker errors OpenSim46/subject01_ik_marker_errors.sto.
// Acceptance (issue 15): every coordinate within 0.5 degrees (rotations) and
// 1 mm (translations) at every frame; each frame's RMS marker error at most
// OpenSim's + 0.1 mm. The maxima found are printed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "inverse/inverse_kinematics.h"
#include "inverse/inverse_kinematics_setup.h"
#include "model/model.h"
#include "motion/marker_file.h"
#include "motion/motion_file.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

TEST(opensim_ik, Subject01WalkMatchesOpenSim) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no reference data at " << dir;
    loadBuildPlugins();
    const InverseKinematicsSetup setup = readInverseKinematicsSetup(dir + "/subject01_Setup_IK.xml");
    ASSERT_EQ(setup.modelFile, dir + "/subject01_simbody.osim");
    ASSERT_EQ(setup.markerFile, dir + "/subject01_walk1.trc");
    ASSERT_TRUE(setup.hasTimeRange);
    EXPECT_EQ(setup.startTime, 0.4);
    EXPECT_EQ(setup.endTime, 1.6);
    EXPECT_EQ(setup.markerTasks.size(), 31u);
    ASSERT_EQ(setup.coordinateTasks.size(), 4u);
    EXPECT_EQ(setup.coordinateTasks[0].coordinate, "subtalar_angle_r");
    EXPECT_EQ(setup.coordinateTasks[0].weight, 1000);

    const Model model(readModelFile(setup.modelFile));
    const MarkerTrajectories trial = readMarkerFile(setup.markerFile);
    InverseKinematicsOptions options;
    options.markerWeights = setup.markerTasks;
    options.coordinateTasks = setup.coordinateTasks;
    options.startTime = setup.startTime;
    options.endTime = setup.endTime;
    const InverseKinematicsResult r = solveInverseKinematics(model, trial, options);

    const MotionTable expected = readMotionFile(dir + "/OutputReference/subject01_walk1_ik.mot");
    const MotionTable errors = readMotionFile(dir + "/OpenSim46/subject01_ik_marker_errors.sto");
    ASSERT_TRUE(expected.inDegrees);
    ASSERT_EQ(r.time.size(), expected.rows.size());
    ASSERT_EQ(r.time.size(), errors.rows.size());
    double worstAngle = 0, worstTranslation = 0, worstRmsExcess = -1;
    std::string worstAngleName;
    for (size_t j = 0; j < expected.labels.size(); ++j) {
        const int c = model.findCoordinate(expected.labels[j]);
        ASSERT_GE(c, 0) << expected.labels[j];
        const bool rotational = model.coordinates()[c].motion == MotionType::Rotational;
        for (size_t f = 0; f < r.time.size(); ++f) {
            // The stored .mot has times from the data rate (0.41666667), the .trc and OpenSim 4.6 the Time column (0.417).
            ASSERT_NEAR(r.time[f], expected.time[f], 1e-3);
            if (rotational) {
                const double d = std::fabs(r.poses[f][c] * 180 / M_PI - expected.rows[f][j]);
                EXPECT_LT(d, 0.5) << expected.labels[j] << " at " << r.time[f];
                if (d > worstAngle) {
                    worstAngle = d;
                    worstAngleName = expected.labels[j];
                }
            } else {
                const double d = std::fabs(r.poses[f][c] - expected.rows[f][j]);
                EXPECT_LT(d, 1e-3) << expected.labels[j] << " at " << r.time[f];
                worstTranslation = std::max(worstTranslation, d);
            }
        }
    }
    const int rmsColumn = 1;  // total_squared_error, marker_error_RMS, marker_error_max
    ASSERT_EQ(errors.labels[rmsColumn], "marker_error_RMS");
    double worstRms = 0;
    for (size_t f = 0; f < r.time.size(); ++f) {
        const double excess = r.rmsError[f] - errors.rows[f][rmsColumn];
        EXPECT_LE(excess, 1e-4) << "frame at " << r.time[f];
        worstRmsExcess = std::max(worstRmsExcess, excess);
        worstRms = std::max(worstRms, r.rmsError[f]);
    }
    // Two blocks on two threads (the second starts cold at 1.0 s): the same
    // minimum to what f resolves. f is flat to rounding (1e-16 of itself) over
    // about 1e-8 rad along its least determined direction (lumbar rotation,
    // three markers on the torso), so two starts may stop that far apart.
    options.threads = 2;
    const InverseKinematicsResult two = solveInverseKinematics(model, trial, options);
    double threadDifference = 0;
    for (size_t f = 0; f < r.time.size(); ++f)
        for (size_t c = 0; c < r.poses[f].size(); ++c)
            threadDifference = std::max(threadDifference, std::fabs(r.poses[f][c] - two.poses[f][c]));
    EXPECT_LT(threadDifference, 5e-8);
    std::printf("one thread against two: %.1e (rad or m)\n", threadDifference);
    std::printf("largest differences from OpenSim: %.4f deg (%s), %.2e m; RMS marker error minus OpenSim 4.6's: "
                "at most %.2e m (largest RMS %.4f m)\n",
                worstAngle, worstAngleName.c_str(), worstTranslation, worstRmsExcess, worstRms);
}

TEST(opensim_ik, CommandLineWritesMotionAndErrors) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const std::string out = tempDir();
    const CommandResult run = sinew("ik " + dir + "/subject01_simbody.osim --markers " + dir +
                                    "/subject01_walk1.trc --setup " + dir + "/subject01_Setup_IK.xml --threads 2 --out " +
                                    out + "/walk_ik.mot");
    ASSERT_EQ(run.code, 0) << run.output;
    const MotionTable motion = readMotionFile(out + "/walk_ik.mot");
    EXPECT_TRUE(motion.inDegrees);
    EXPECT_EQ(motion.rows.size(), 73u);
    EXPECT_EQ(motion.labels.size(), 23u);
    const std::string errors = slurp(out + "/walk_ik_marker_errors.sto");
    EXPECT_NE(errors.find("time\ttotal_squared_error\tmarker_error_RMS\tmarker_error_max\tworst_marker"),
              std::string::npos);
    const CommandResult bad = sinew("ik " + dir + "/subject01_simbody.osim --markers " + dir +
                                    "/subject01_walk1.trc --weight Nowhere=2 --out " + out + "/bad.mot");
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.output.find("--weight: the model has no marker 'Nowhere'"), std::string::npos) << bad.output;
    EXPECT_FALSE(exists(out + "/bad.mot"));
}

TEST(opensim_ik, SetupErrorsAndWarningsNamed) {
    const std::string dir = tempDir();
    auto write = [&](const std::string& name, const std::string& text) {
        const std::string path = dir + "/" + name;
        FILE* f = std::fopen(path.c_str(), "w");
        std::fputs(text.c_str(), f);
        std::fclose(f);
        return path;
    };
    const std::string good = write("setup.xml",
                                   "<?xml version=\"1.0\"?>\n<OpenSimDocument Version=\"40000\">\n"
                                   "<InverseKinematicsTool name=\"t\">\n"
                                   "<model_file>m.osim</model_file>\n<marker_file>sub/w.trc</marker_file>\n"
                                   "<IKTaskSet file=\"tasks.xml\"/>\n"
                                   "<time_range>0 1</time_range>\n<accuracy>1e-005</accuracy>\n"
                                   "<constraint_weight>Infinity</constraint_weight>\n"
                                   "</InverseKinematicsTool>\n</OpenSimDocument>\n");
    write("tasks.xml",
          "<IKTaskSet name=\"s\">\n<objects>\n"
          "<IKMarkerTask name=\"A\"><apply>true</apply><weight>2</weight></IKMarkerTask>\n"
          "<IKMarkerTask name=\"B\"><apply>false</apply><weight>1</weight></IKMarkerTask>\n"
          "<IKCoordinateTask name=\"q\"><apply>true</apply><weight>5</weight><value_type>manual_value</value_type>"
          "<value>0.5</value></IKCoordinateTask>\n</objects>\n</IKTaskSet>\n");
    const InverseKinematicsSetup s = readInverseKinematicsSetup(good);
    EXPECT_EQ(s.modelFile, dir + "/m.osim");
    EXPECT_EQ(s.markerFile, dir + "/sub/w.trc");
    EXPECT_TRUE(std::isinf(s.constraintWeight));
    EXPECT_EQ(s.accuracy, 1e-5);
    ASSERT_EQ(s.markerTasks.size(), 1u);
    EXPECT_EQ(s.markerTasks[0].weight, 2);
    EXPECT_EQ(s.markerTasks[0].where.line, 3);
    EXPECT_TRUE(s.hasMarkerTasks);
    ASSERT_EQ(s.coordinateTasks.size(), 1u);
    EXPECT_EQ(s.coordinateTasks[0].valueType, IKCoordinateTask::ValueType::ManualValue);
    EXPECT_EQ(s.coordinateTasks[0].value, 0.5);

    const std::string bad = write("bad.xml",
                                  "<OpenSimDocument Version=\"30000\">\n<InverseKinematicsTool>\n"
                                  "<time_range>2 1</time_range>\n<IKTaskSet><objects>\n"
                                  "<IKCoordinateTask name=\"q\"><value_type>sometimes</value_type></IKCoordinateTask>\n"
                                  "</objects></IKTaskSet>\n</InverseKinematicsTool>\n</OpenSimDocument>\n");
    try {
        readInverseKinematicsSetup(bad);
        ADD_FAILURE() << "no error";
    } catch (const ModelError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("bad.xml:3: InverseKinematicsTool: time_range must be two times"), std::string::npos) << what;
        EXPECT_NE(what.find("bad.xml:5: IKCoordinateTask 'q': value_type must be"), std::string::npos) << what;
    }
}

}  // namespace
}  // namespace sinew::test
