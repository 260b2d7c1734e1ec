// `sinew analyze`: OpenSim's MuscleAnalysis over a motion, checked against
// OpenSim's own outputs (../shared/reference/opensim-outputs, README sections 1
// and 2), and its refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <dirent.h>
#include <sstream>
#include <sys/stat.h>

#include "motion/motion_file.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

int filesIn(const std::string& dir) {
    int n = 0;
    DIR* d = ::opendir(dir.c_str());
    while (dirent* e = d ? ::readdir(d) : nullptr) n += e->d_name[0] != '.';
    if (d) ::closedir(d);
    return n;
}

TEST(AnalyzeCli, Gait1018WalkingLengthsAsOpenSimInMuscleAnalysisFiles) {
    std::string dir;
    if (!referenceDir("opensim-outputs/gait1018_lengths", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const std::string out = tempDir();
    const CommandResult r = sinew("analyze " + dir + "/walk_gait1018_subject01.osim --motion " + dir +
                                  "/walk_gait1018_state_reference.mot --geometry-only --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string prefix = out + "/walk_gait1018_state_reference_MuscleAnalysis_";
    const MotionTable lengths = readMotionFile(prefix + "Length.sto");
    const MotionTable expected = readMotionFile(dir + "/std_testGeometryPathWrapping_walk_gait1018_muscle_lengths.sto");
    ASSERT_EQ(lengths.rows.size(), 151u);
    ASSERT_EQ(lengths.labels.size(), expected.labels.size());
    double maxError = 0;
    for (size_t i = 0; i < lengths.rows.size(); ++i) {
        EXPECT_NEAR(lengths.time[i], expected.time[i], 1e-8);
        for (size_t k = 0; k < lengths.labels.size(); ++k) {
            ASSERT_EQ("/forceset/" + lengths.labels[k] + "|length", expected.labels[k]);
            maxError = std::max(maxError, std::fabs(lengths.rows[i][k] - expected.rows[i][k]));
        }
    }
    std::printf("sinew analyze, gait1018 walking: max |L - L_OpenSim| = %.3g m\n", maxError);
    EXPECT_LT(maxError, 1e-6);
    // Moment arms only about the coordinates the muscles span: the legs' joints,
    // not the pelvis translations or the back.
    EXPECT_TRUE(exists(prefix + "MomentArm_knee_angle_r.sto"));
    EXPECT_TRUE(exists(prefix + "MomentArm_hip_flexion_l.sto"));
    EXPECT_FALSE(exists(prefix + "MomentArm_pelvis_tx.sto"));
    EXPECT_FALSE(exists(prefix + "MomentArm_lumbar_extension.sto"));
    EXPECT_EQ(filesIn(out), 7);
}

TEST(AnalyzeCli, BothLegsFiberLengthsAsOpenSimInCsv) {
    std::string dir;
    if (!referenceDir("opensim-outputs/bothlegs_plotter", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const std::string out = tempDir() + "/rf.csv";
    // The states file also holds speeds, activations and fiber-length seeds (ignored
    // with a warning) and the coupled patella coordinates (functions of the knee).
    const CommandResult r = sinew("analyze " + dir + "/BothLegs.osim --motion " + dir +
                                  "/plotterGeneratedStates.sto --muscles RF,VASINT --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("columns that are not coordinates of the model are ignored"), std::string::npos);
    const MotionTable expected = readMotionFile(dir + "/std_BothLegs_fiberLength.sto");
    // One row per frame and muscle: time, pose, ..., muscle (text), ..., fiber_length, ...
    std::vector<std::vector<std::string>> rows;
    {
        std::istringstream in(slurp(out));
        for (std::string line; std::getline(in, line);) {
            std::vector<std::string> cells;
            std::istringstream s(line);
            for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
            rows.push_back(cells);
        }
    }
    ASSERT_EQ(rows.size(), 201u);  // labels + 100 frames x 2 muscles
    const auto& labels = rows[0];
    ASSERT_EQ(labels[0], "time");
    const size_t fiber = std::find(labels.begin(), labels.end(), "fiber_length") - labels.begin();
    const size_t muscleColumn = std::find(labels.begin(), labels.end(), "muscle") - labels.begin();
    ASSERT_LT(fiber, labels.size());
    double maxError = 0;
    for (size_t i = 1; i < rows.size(); ++i) {
        const size_t frame = (i - 1) / 2, muscle = (i - 1) % 2;  // RF, VASINT in the order asked
        EXPECT_EQ(rows[i][muscleColumn], muscle == 0 ? "RF" : "VASINT");
        EXPECT_EQ(std::stod(rows[i][0]), expected.time[frame]);
        maxError = std::max(maxError, std::fabs(std::stod(rows[i][fiber]) - expected.rows[frame][muscle]));
    }
    std::printf("sinew analyze, BothLegs knee sweep: max |fiber length - OpenSim| = %.3g m\n", maxError);
    EXPECT_LT(maxError, 1e-4);
}

// OpenSim's scaled subject01 (gait2354) over OpenSim's IK of its walk. No
// MuscleAnalysis output of OpenSim exists for it (../shared/reference READMEs),
// so the check is physics: the model has no wrap surfaces, so every moment arm
// is -dL/dq, here against central differences of the lengths `sinew analyze`
// writes for the walk with one coordinate moved by +-h at every frame. And the
// signs gait analysis expects: the hamstrings extend the hip and flex the knee
// (negative moment arms in OpenSim's signs), the psoas flexes the hip.
TEST(AnalyzeCli, Subject01WalkMomentArmsAreLengthDerivatives) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const std::string model = dir + "/subject01_simbody.osim", ik = dir + "/OutputReference/subject01_walk1_ik.mot";
    const MotionTable walk = readMotionFile(ik);
    ASSERT_TRUE(walk.inDegrees);
    const std::string out = tempDir();
    auto analyze = [&](const std::string& motion, const std::string& folder) {
        ASSERT_EQ(::mkdir(folder.c_str(), 0755), 0);
        const CommandResult r = sinew("analyze " + model + " --motion " + motion + " --geometry-only --out " + folder);
        ASSERT_EQ(r.code, 0) << r.output;
    };
    analyze(ik, out + "/walk");
    const std::string prefix = out + "/walk/subject01_walk1_ik_MuscleAnalysis_";
    const MotionTable length = readMotionFile(prefix + "Length.sto");
    ASSERT_EQ(length.rows.size(), walk.rows.size());
    ASSERT_EQ(length.labels.size(), 54u);
    for (size_t i = 0; i < walk.rows.size(); ++i) EXPECT_NEAR(length.time[i], walk.time[i], 1e-8);

    const double h = 0.05;  // degrees
    for (const std::string coordinate : {"hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_adduction_l"}) {
        SCOPED_TRACE(coordinate);
        const size_t column = std::find(walk.labels.begin(), walk.labels.end(), coordinate) - walk.labels.begin();
        ASSERT_LT(column, walk.labels.size());
        std::vector<MotionTable> moved;
        for (const double sign : {1.0, -1.0}) {
            const std::string name = coordinate + (sign > 0 ? "_plus" : "_minus");
            std::ostringstream m;
            m << name << "\nversion=1\nnRows=" << walk.rows.size() << "\nnColumns=" << walk.labels.size() + 1
              << "\ninDegrees=yes\nendheader\ntime";
            for (const auto& l : walk.labels) m << '\t' << l;
            m << '\n';
            m.precision(17);
            for (size_t i = 0; i < walk.rows.size(); ++i) {
                m << walk.time[i];
                for (size_t j = 0; j < walk.labels.size(); ++j)
                    m << '\t' << walk.rows[i][j] + (j == column ? sign * h : 0.0);
                m << '\n';
            }
            const std::string file = out + "/" + name + ".mot";
            std::FILE* f = std::fopen(file.c_str(), "w");
            std::fputs(m.str().c_str(), f);
            std::fclose(f);
            analyze(file, out + "/" + name);
            moved.push_back(readMotionFile(out + "/" + name + "/" + name + "_MuscleAnalysis_Length.sto"));
        }
        const MotionTable arm = readMotionFile(prefix + "MomentArm_" + coordinate + ".sto");
        ASSERT_EQ(arm.labels, length.labels);
        double worst = 0, largest = 0;
        for (size_t i = 0; i < arm.rows.size(); ++i)
            for (size_t k = 0; k < arm.labels.size(); ++k) {
                const double fd = -(moved[0].rows[i][k] - moved[1].rows[i][k]) / (2 * h * M_PI / 180);
                worst = std::max(worst, std::fabs(arm.rows[i][k] - fd));
                largest = std::max(largest, std::fabs(arm.rows[i][k]));
            }
        std::printf("subject01 walk, moment arms about %s: max |r - (-dL/dq)| = %.2g m (largest |r| %.3f m)\n",
                    coordinate.c_str(), worst, largest);
        EXPECT_LT(worst, 1e-6);
        EXPECT_GT(largest, 0.01);
    }
    const MotionTable hip = readMotionFile(prefix + "MomentArm_hip_flexion_r.sto");
    const MotionTable knee = readMotionFile(prefix + "MomentArm_knee_angle_r.sto");
    auto at = [&](const MotionTable& t, const std::string& muscle) {
        return static_cast<size_t>(std::find(t.labels.begin(), t.labels.end(), muscle) - t.labels.begin());
    };
    for (size_t i = 0; i < hip.rows.size(); ++i) {
        EXPECT_LT(hip.rows[i][at(hip, "bifemlh_r")], 0.0);
        EXPECT_LT(knee.rows[i][at(knee, "bifemlh_r")], 0.0);
        EXPECT_GT(hip.rows[i][at(hip, "psoas_r")], 0.0);
        EXPECT_EQ(knee.rows[i][at(knee, "psoas_r")], 0.0);  // it does not cross the knee
    }
}

TEST(AnalyzeCli, BadInputExitsOneAndWritesNothing) {
    const std::string dir = tempDir();
    const std::string motion = dir + "/bad.mot";
    {
        std::FILE* f = std::fopen(motion.c_str(), "w");
        std::fputs("endheader\ntime\tknee_angle_r\n0\t-10\n0.1\tx\n", f);
        std::fclose(f);
    }
    const CommandResult bad = sinew("analyze delp1990 --motion " + motion + " --out " + dir + "/out.csv");
    EXPECT_EQ(bad.code, 1);
    EXPECT_NE(bad.output.find("bad.mot:4: column 'knee_angle_r': expected a finite number, got 'x'"), std::string::npos)
        << bad.output;
    // A missing --out folder is made (with its parents), but not under a file.
    const CommandResult noFolder = sinew("analyze delp1990 --motion " + motion + " --out " + motion + "/missing");
    EXPECT_EQ(noFolder.code, 1);
    EXPECT_NE(noFolder.output.find("not a folder"), std::string::npos) << noFolder.output;
    EXPECT_EQ(filesIn(dir), 1);  // only the motion
}

TEST(AnalyzeCli, UnreachableFrameNamesItsTime) {
    const std::string dir = tempDir();
    const std::string motion = dir + "/far.mot";
    std::FILE* f = std::fopen(motion.c_str(), "w");
    std::fputs("inDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t-10\n0.5\t-170\n", f);
    std::fclose(f);
    const CommandResult r = sinew("analyze delp1990 --motion " + motion + " --out " + dir + "/out.csv");
    EXPECT_EQ(r.code, 1);
    // The file, the row's line, the column and the frame's time.
    EXPECT_NE(r.output.find("far.mot:5: column 'knee_angle_r': frame at time 0.5 s: unreachable pose: -170 deg"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(dir + "/out.csv"));
}

TEST(AnalyzeCli, HeaderCountsThatDisagreeWithTheDataAreWarned) {
    const std::string dir = tempDir();
    const std::string motion = dir + "/short.mot";
    std::FILE* f = std::fopen(motion.c_str(), "w");
    std::fputs("short\nversion=1\nnRows=3\nnColumns=2\ninDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t-10\n"
               "0.5\t-20\n",
               f);
    std::fclose(f);
    const CommandResult r =
        sinew("analyze delp1990 --geometry-only --muscles rect_fem_r --motion " + motion + " --out " + dir + "/out.csv");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: " + motion + ":3: the header says nRows=3 but the file has 2 rows of data"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("nColumns"), std::string::npos) << r.output;  // that count agrees
}

// The 20 .sto files of a run appear together or not at all: with a folder in
// the way of one of them (a failure after the first file has been written),
// none is left behind, and an old file of the same name is as it was.
TEST(AnalyzeCli, AFailureAfterTheFirstFileLeavesNothing) {
    const std::string dir = tempDir();
    const std::string motion = dir + "/knee.mot";
    std::FILE* f = std::fopen(motion.c_str(), "w");
    std::fputs("inDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t-10\n0.5\t-20\n", f);
    std::fclose(f);
    const std::string out = dir + "/out";
    ASSERT_EQ(::mkdir(out.c_str(), 0755), 0);
    const std::string prefix = out + "/knee_MuscleAnalysis_";
    f = std::fopen((prefix + "Length.sto").c_str(), "w");
    std::fputs("old", f);
    std::fclose(f);
    ASSERT_EQ(::mkdir((prefix + "TendonForce.sto").c_str(), 0755), 0);
    const CommandResult r = sinew("analyze delp1990 --muscles rect_fem_r --motion " + motion + " --out " + out);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("TendonForce.sto"), std::string::npos) << r.output;
    EXPECT_EQ(slurp(prefix + "Length.sto"), "old");
    EXPECT_EQ(filesIn(out), 2);  // the old Length.sto and the folder in the way
    DIR* d = ::opendir(out.c_str());
    while (dirent* e = d ? ::readdir(d) : nullptr)
        EXPECT_NE(std::string(e->d_name).rfind(".sinew-output", 0), 0u) << "left behind: " << e->d_name;
    if (d) ::closedir(d);
    // And without the obstacle, the set is written.
    ASSERT_EQ(::rmdir((prefix + "TendonForce.sto").c_str()), 0);
    const CommandResult ok = sinew("analyze delp1990 --muscles rect_fem_r --motion " + motion + " --out " + out);
    EXPECT_EQ(ok.code, 0) << ok.output;
    EXPECT_GT(filesIn(out), 10);
    EXPECT_NE(slurp(prefix + "Length.sto"), "old");
}

}  // namespace
}  // namespace sinew::test
