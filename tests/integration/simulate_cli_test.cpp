// `sinew simulate` as a user runs it: the .sto files OpenSim reads (legacy
// header, degrees for rotational coordinates), excitations from the command
// line, prescribed motion from OpenSim motion files (the real gait1018
// walking motion: legacy header, degrees, path-style labels; and the same
// frames as a version-3 .sto in radians with plain labels, and as CSV), bad
// input refused before anything is written, and a diverging run that exits
// non-zero with finite rows only.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>

#include "motion/motion_file.h"
#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

int columnOf(const MotionTable& t, const std::string& label) {
    for (size_t j = 0; j < t.labels.size(); ++j)
        if (t.labels[j] == label) return static_cast<int>(j);
    ADD_FAILURE() << t.file << ": no column '" << label << "'";
    return 0;
}

double value(const MotionTable& t, size_t row, const std::string& label) { return t.rows[row][columnOf(t, label)]; }

std::vector<std::string> firstLines(const std::string& path, int n) {
    std::istringstream in(slurp(path));
    std::vector<std::string> lines;
    std::string line;
    while (static_cast<int>(lines.size()) < n && std::getline(in, line)) lines.push_back(line);
    return lines;
}

bool hasNonFinite(const MotionTable& t) {
    for (const auto& row : t.rows)
        for (double v : row)
            if (!std::isfinite(v)) return true;
    return false;
}

TEST(SimulateCli, WritesOpenSimStorageFilesInDegrees) {
    const std::string out = tempDir() + "/run";
    const CommandResult r = sinew("simulate delp1990 --duration 0.05 --excite all=0.3 --set knee_angle_r=-30 "
                                  "--set hip_flexion_r=20 --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("x real time"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(out + "/prescribed_forces.sto"));  // nothing was prescribed
    for (const char* file : {"states", "muscles", "moments"}) {
        const std::vector<std::string> head = firstLines(out + "/" + file + ".sto", 6);
        ASSERT_EQ(head.size(), 6u) << file;
        EXPECT_EQ(head[0], std::string("delp1990_right_leg_") + file);
        EXPECT_EQ(head[1], "version=1");
        EXPECT_EQ(head[2], "nRows=6");
        EXPECT_EQ(head[3].rfind("nColumns=", 0), 0u) << head[3];
        EXPECT_EQ(head[4], std::string("inDegrees=") + (std::string(file) == "states" ? "yes" : "no"));
        EXPECT_EQ(head[5], "endheader");
    }
    const MotionTable states = readMotionFile(out + "/states.sto");
    ASSERT_EQ(states.rows.size(), 6u);
    EXPECT_DOUBLE_EQ(states.time.back(), 0.05);
    // Degrees: the initial pose as given; the knee, let go at -30 deg, moves
    // by degrees, and its speed column is in deg/s: the change of the angle
    // over the last 10 ms agrees with the mean of the two speeds.
    EXPECT_NEAR(value(states, 0, "knee_angle_r"), -30, 1e-12);
    EXPECT_NEAR(value(states, 0, "hip_flexion_r"), 20, 1e-12);
    const double knee = value(states, 5, "knee_angle_r");
    EXPECT_GT(std::abs(knee + 30), 1.0) << knee;
    const double slope = (knee - value(states, 4, "knee_angle_r")) / 0.01;
    const double meanSpeed = 0.5 * (value(states, 4, "knee_angle_r_u") + value(states, 5, "knee_angle_r_u"));
    EXPECT_NEAR(slope, meanSpeed, 0.1 * std::abs(meanSpeed));
    // Activations are not angles: 0.3 throughout (activation = excitation at t = 0, held).
    EXPECT_NEAR(value(states, 5, "soleus_r.activation"), 0.3, 1e-12);
    const MotionTable muscles = readMotionFile(out + "/muscles.sto");
    EXPECT_NEAR(value(muscles, 5, "soleus_r.excitation"), 0.3, 1e-15);
    EXPECT_GT(value(muscles, 0, "soleus_r.tendon_force"), 100.0);
    const MotionTable moments = readMotionFile(out + "/moments.sto");
    EXPECT_NE(value(moments, 0, "moment:ankle_angle_r"), 0.0);
    EXPECT_FALSE(hasNonFinite(states) || hasNonFinite(muscles) || hasNonFinite(moments));
}

TEST(SimulateCli, StepExcitationGivesTheFirstOrderActivation) {
    const std::string out = tempDir();
    const CommandResult r = sinew("simulate delp1990 --duration 0.05 --report-interval 0.005 --accuracy 1e-8 "
                                  "--rigid-tendon --excite soleus_r=step:0.2:1.0@0.02 --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    const MotionTable m = readMotionFile(out + "/muscles.sto");
    ASSERT_EQ(m.rows.size(), 11u);
    double worst = 0;
    for (size_t i = 0; i < m.rows.size(); ++i) {
        const double t = m.time[i];
        const double expected = t < 0.02 ? 0.2 : 1.0 - 0.8 * std::exp(-(t - 0.02) / 0.01);  // tau_act 10 ms
        worst = std::max(worst, std::abs(value(m, i, "soleus_r.activation") - expected));
        EXPECT_EQ(value(m, i, "soleus_r.excitation"), t < 0.02 ? 0.2 : 1.0);
        EXPECT_EQ(value(m, i, "tib_ant_r.activation"), 0.0);  // not mentioned: 0
    }
    std::printf("CLI step excitation: |a - a_exact| <= %.3g\n", worst);
    EXPECT_LT(worst, 1e-6);
}

// Each bad input exits 1 with a message naming the item, before the output
// folder is made.
TEST(SimulateCli, BadInputIsRefusedAndWritesNothing) {
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"--excite nosuch_r=0.3", "'nosuch_r' is neither a muscle nor an actuator of the model"},
        {"--excite soleus_r=step:0.2@0.1", "excitation 'step:0.2@0.1'"},
        {"--excite soleus_r=1.5", "excitation '1.5' leaves [0, 1]"},
        {"--excite soleus_r", "expected NAME=VALUE, got 'soleus_r'"},
        {"--excite group:nosuch=0.3", "group 'nosuch'"},
        {"--integrator euler", "unknown integrator 'euler'"},
        {"--set nosuch_angle=3", "coordinate 'nosuch_angle'"},
        {"--speed knee_angle_r=fast", "'fast' is not a number"},
    };
    for (const auto& c : cases) {
        const std::string out = tempDir() + "/out";
        const CommandResult r = sinew("simulate delp1990 --duration 0.02 " + c.args + " --out " + out);
        EXPECT_EQ(r.code, 1) << c.args << ": " << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
        EXPECT_FALSE(exists(out)) << c.args << " created " << out;
    }
}

// Numbers that are not finite, and an interval that gives more rows than a
// run may write, are usage errors (exit 2), refused before anything is read.
TEST(SimulateCli, NonFiniteNumbersAndTooManyRowsAreUsageErrors) {
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"--duration 0.02 --rigid-below nan", "--rigid-below: expected a finite number, got 'nan'"},
        {"--duration inf", "--duration: expected a finite number, got 'inf'"},
        {"--duration 0.02 --max-wall-time 1e999", "--max-wall-time: expected a finite number, got '1e999'"},
        {"--duration 1 --report-interval 1e-12", "more than 100000 rows"},
    };
    for (const auto& c : cases) {
        const std::string out = tempDir() + "/out";
        const CommandResult r = sinew("simulate delp1990 " + c.args + " --out " + out);
        EXPECT_EQ(r.code, 2) << c.args << ": " << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << ": " << r.output;
        EXPECT_FALSE(exists(out)) << c.args << " created " << out;
    }
}

// Elapsed wall time of a command, in seconds.
double timed(const std::string& args, CommandResult& r) {
    const auto start = std::chrono::steady_clock::now();
    r = sinew(args);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// --max-wall-time is honoured within 10% with a tiny report interval (rows are
// written as they come, inside the limit). Measured twice: the run's own
// wall time as it reports it, and the process's elapsed time, which may exceed
// 1.1 x the limit by no more than what starting the process, building the
// model and writing a two-row run costs (measured here, with a margin for the
// machine's noise: twice the start-up, plus 0.2 s). Not a speed check: the limit is a behaviour.
TEST(SimulateCli, WallTimeLimitIsHonouredWithATinyReportInterval) {
    const std::string dir = tempDir();
    CommandResult base, r;
    const double startup = timed("simulate delp1990 --duration 0.001 --report-interval 0.001 --out " + dir + "/a", base);
    ASSERT_EQ(base.code, 0) << base.output;
    // 90 001 rows asked for; about a thousand fit in a second.
    const double elapsed = timed("simulate delp1990 --duration 9 --report-interval 1e-4 --excite all=0.2 "
                                 "--max-wall-time 1 --out " + dir + "/b",
                                 r);
    std::printf("start-up and model build %.2f s; run with --max-wall-time 1: %.2f s\n", startup, elapsed);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("over the wall-time limit of 1 s"), std::string::npos) << r.output;
    const size_t at = r.output.find(" s of wall time");
    ASSERT_NE(at, std::string::npos) << r.output;
    const double reported = std::stod(r.output.substr(r.output.rfind(" in ", at) + 4));
    EXPECT_GE(reported, 1.0) << r.output;
    EXPECT_LE(reported, 1.1) << r.output;
    EXPECT_LE(elapsed, 1.1 + 2 * startup + 0.2) << r.output;
    // The rows before the stop are there, and the header counts them.
    const MotionTable states = readMotionFile(dir + "/b/states.sto");
    EXPECT_GT(states.rows.size(), 10u);
    EXPECT_LT(states.time.back(), 9.0);
    EXPECT_TRUE(states.warnings.empty()) << states.warnings.front();
    EXPECT_NEAR(states.time[1] - states.time[0], 1e-4, 1e-12);
}

// Excitations from a file: each refusal names the file, the line, the column
// and, for a value, the time.
TEST(SimulateCli, ExcitationFileRefusalsNameLineColumnAndTime) {
    const std::string dir = tempDir();
    std::ofstream(dir + "/high.sto") << "endheader\ntime\tsoleus_r\n0\t0.5\n0.05\t1.5\n";
    CommandResult r = sinew("simulate delp1990 --duration 0.02 --excitations " + dir + "/high.sto --out " + dir + "/o");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("high.sto:4: column 'soleus_r': excitations must lie in [0, 1], got 1.5 at time 0.05 s"),
              std::string::npos)
        << r.output;
    std::ofstream(dir + "/unknown.csv") << "time,soleus_r,nosuch_r\n0,0.5,0.5\n";
    r = sinew("simulate delp1990 --duration 0.02 --excitations " + dir + "/unknown.csv --out " + dir + "/o");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("unknown.csv:1: column 'nosuch_r': is neither a muscle nor an actuator of the model"), std::string::npos)
        << r.output;
    // A prescribed motion's time that does not increase: its line.
    std::ofstream(dir + "/still.mot") << "inDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t-10\n0.1\t-20\n0.1\t-30\n";
    r = sinew("simulate delp1990 --duration 0.05 --prescribe " + dir + "/still.mot --out " + dir + "/o");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("still.mot:6: column 'time': must increase strictly to be interpolated, got 0.1 s twice"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(dir + "/o"));
}

// Input that only the simulation itself can check (an initial pose outside a
// range) is refused with the same kind of message, no result file and no
// output folder (it is made only to write the results).
TEST(SimulateCli, UnreachableInitialStateWritesNoFile) {
    const std::string out = tempDir() + "/out";
    const CommandResult r = sinew("simulate delp1990 --duration 0.02 --set knee_angle_r=30 --out " + out);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("coordinate 'knee_angle_r': unreachable pose: 30 deg is outside the range [-120, 0] deg"),
              std::string::npos)
        << r.output;
    for (const char* file : {"states", "muscles", "moments", "prescribed_forces"})
        EXPECT_FALSE(exists(out + "/" + file + ".sto")) << file;
    EXPECT_FALSE(exists(out)) << "the output folder was created";
}

// The real OpenSim walking motion (gait1018): legacy header, degrees, path-style labels.
bool walkingMotion(std::string& path) {
    std::string dir;
    if (!referenceDir("opensim-outputs/gait1018_lengths", dir)) return false;
    path = dir + "/walk_gait1018_state_reference.mot";
    return exists(path);
}

TEST(SimulateCli, ReadsTheOpenSimWalkingMotion) {
    std::string path;
    if (!walkingMotion(path)) GTEST_SKIP() << "reference data absent: opensim-outputs/gait1018_lengths";
    const MotionTable t = readMotionFile(path);
    EXPECT_TRUE(t.inDegrees);
    ASSERT_EQ(t.rows.size(), 151u);  // nRows=151
    ASSERT_EQ(t.labels.size(), 10u);  // nColumns=11 with time
    EXPECT_EQ(t.labels[0], "/jointset/ground_pelvis/pelvis_tilt/value");
    EXPECT_EQ(coordinateOfLabel(t.labels[3]), "hip_flexion_r");
    EXPECT_EQ(coordinateOfLabel(t.labels[4]), "knee_angle_r");
    EXPECT_EQ(coordinateOfLabel(t.labels[5]), "ankle_angle_r");
    EXPECT_NEAR(t.time[3], 0.05, 1e-12);
    EXPECT_NEAR(t.time.back(), 2.5, 1e-6);
    EXPECT_DOUBLE_EQ(t.rows[0][3], -29.10815989);  // hip flexion at t = 0, degrees as written
}

// Writes the first `frames` frames of the hip, knee and ankle columns in
// radians with plain labels: as a version-3 .sto, or as CSV.
std::string rewrite(const MotionTable& t, size_t frames, bool csv) {
    const std::string path = tempDir() + (csv ? "/walk.csv" : "/walk.sto");
    std::ofstream out(path);
    out.precision(17);
    const char sep = csv ? ',' : '\t';
    if (!csv) out << "DataType=double\nversion=3\nOpenSimVersion=4.4\ninDegrees=no\nendheader\n";
    const std::vector<std::string> names = {"hip_flexion_r", "knee_angle_r", "ankle_angle_r"};
    out << "time";
    for (const auto& n : names) out << sep << n;
    out << '\n';
    for (size_t i = 0; i < frames; ++i) {
        out << t.time[i];
        for (const auto& n : names)
            for (size_t j = 0; j < t.labels.size(); ++j)
                if (coordinateOfLabel(t.labels[j]) == n) out << sep << t.rows[i][j] * kDeg;
        out << '\n';
    }
    return path;
}

TEST(SimulateCli, PrescribedWalkingMotionGivesTheFileCoordinates) {
    std::string path;
    if (!walkingMotion(path)) GTEST_SKIP() << "reference data absent: opensim-outputs/gait1018_lengths";
    const MotionTable file = readMotionFile(path);
    // Hip flexion alone of the three hip coordinates is prescribed: a
    // constraint, held to the integrator's accuracy (1e-8 here).
    const std::string common =
        "simulate delp1990 --duration 0.15 --report-interval 0.05 --accuracy 1e-8 --rigid-tendon --excite all=0.1";
    const std::string out = tempDir();
    const CommandResult r = sinew(common + " --prescribe " + path + " --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    // The pelvis and left-leg columns are not coordinates of delp1990: a note, not an error.
    EXPECT_NE(r.output.find("note: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("/jointset/ground_pelvis/pelvis_tilt/value"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("/jointset/hip_l/hip_flexion_l/value"), std::string::npos) << r.output;
    const MotionTable states = readMotionFile(out + "/states.sto");
    ASSERT_EQ(states.rows.size(), 4u);
    // Reports at 0, 0.05, 0.1, 0.15 s are frames 0, 3, 6, 9: the spline passes
    // through them, so q is the file's value (degrees in, degrees out).
    double worst = 0;
    for (size_t i = 0; i < states.rows.size(); ++i) {
        ASSERT_NEAR(file.time[3 * i], states.time[i], 1e-7);
        for (const char* c : {"hip_flexion_r", "knee_angle_r", "ankle_angle_r"})
            for (size_t j = 0; j < file.labels.size(); ++j)
                if (coordinateOfLabel(file.labels[j]) == c)
                    worst = std::max(worst, std::abs(value(states, i, c) - file.rows[3 * i][j]));
    }
    std::printf("prescribed walking: |q - file| <= %.3g deg at the frames\n", worst);
    EXPECT_LT(worst, 1e-6);  // the file's times carry 8 digits
    const MotionTable forces = readMotionFile(out + "/prescribed_forces.sto");
    EXPECT_EQ(forces.labels, (std::vector<std::string>{"hip_flexion_r_moment", "knee_angle_r_moment",
                                                        "ankle_angle_r_moment"}));

    // The same frames in radians, plain labels: version-3 .sto and CSV give the same states.
    for (bool csv : {false, true}) {
        const std::string again = tempDir();
        const CommandResult r2 = sinew(common + " --prescribe " + rewrite(file, file.rows.size(), csv) + " --out " + again);
        ASSERT_EQ(r2.code, 0) << r2.output;
        EXPECT_EQ(r2.output.find("note: "), std::string::npos) << r2.output;
        const MotionTable s2 = readMotionFile(again + "/states.sto");
        ASSERT_EQ(s2.rows.size(), states.rows.size());
        // The prescribed coordinates to the constraint tolerance; a free one
        // (hip adduction) to the integrator's accuracy, the inputs differing
        // in their last bits (degrees to radians and back).
        double diff = 0, freeDiff = 0;
        for (size_t i = 0; i < s2.rows.size(); ++i) {
            for (const char* c : {"hip_flexion_r", "knee_angle_r", "ankle_angle_r"})
                diff = std::max(diff, std::abs(value(s2, i, c) - value(states, i, c)));
            freeDiff = std::max(freeDiff, std::abs(value(s2, i, "hip_adduction_r") - value(states, i, "hip_adduction_r")));
        }
        std::printf("prescribed walking from %s in radians: |q - q(.mot)| <= %.3g deg, free hip adduction %.3g deg\n",
                    csv ? "CSV" : "version-3 .sto", diff, freeDiff);
        EXPECT_LT(diff, 1e-9);
        EXPECT_LT(freeDiff, 1e-6);
        EXPECT_GT(std::abs(value(s2, s2.rows.size() - 1, "hip_adduction_r")), 0.1);  // it does move
    }
}

// A model whose knee runs into a stiff limit spring at 20 rad/s with a loose
// accuracy: the run diverges, the exit code is non-zero, the message says
// when, and the files hold only the finite rows before it.
TEST(SimulateCli, DivergenceExitsNonZeroWithFiniteRows) {
    std::string model = slurp(shippedModel("delp1990"));
    const std::string line = "dynamics: {joint_limit_stiffness: 1.0, joint_limit_transition: 5.0, joint_damping: 0.0}";
    const size_t at = model.find(line);
    ASSERT_NE(at, std::string::npos) << "the delp1990 dynamics line changed";
    model.replace(at, line.size(),
                  "dynamics: {joint_limit_stiffness: 1.0e6, joint_limit_transition: 0.573, joint_damping: 0.0}");
    const std::string dir = tempDir();
    std::ofstream(dir + "/model.yaml") << model;
    const CommandResult r = sinew("simulate " + dir + "/model.yaml --duration 0.5 --accuracy 0.5 "
                                  "--speed knee_angle_r=-1146 --out " + dir + "/run");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("error: "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("at t = 0.0"), std::string::npos) << r.output;
    const MotionTable states = readMotionFile(dir + "/run/states.sto");
    EXPECT_GE(states.rows.size(), 1u);
    EXPECT_LT(states.time.back(), 0.5);
    EXPECT_FALSE(hasNonFinite(states));
    EXPECT_FALSE(hasNonFinite(readMotionFile(dir + "/run/muscles.sto")));
    EXPECT_EQ(slurp(dir + "/run/states.sto").find("nan"), std::string::npos);
    // The header counts the rows written before the stop.
    EXPECT_TRUE(states.warnings.empty()) << states.warnings.front();
}

// A diverging CPODES run (a stiff knee-limit spring hit at 20 rad/s): CPODES's
// own message blocks, which it prints on stderr from C code, are captured and
// its last one is part of Sinew's one-line report.
TEST(SimulateCli, DivergingCpodesRunReportsOneLine) {
    std::string model = slurp(shippedModel("delp1990"));
    const std::string line = "dynamics: {joint_limit_stiffness: 1.0, joint_limit_transition: 5.0, joint_damping: 0.0}";
    const size_t at = model.find(line);
    ASSERT_NE(at, std::string::npos) << "the delp1990 dynamics line changed";
    model.replace(at, line.size(),
                  "dynamics: {joint_limit_stiffness: 1.0e6, joint_limit_transition: 0.1, joint_damping: 0.0}");
    const std::string dir = tempDir();
    std::ofstream(dir + "/model.yaml") << model;
    const CommandResult r = sinew("simulate " + dir + "/model.yaml --duration 0.2 --accuracy 0.5 "
                                  "--speed knee_angle_r=-1146 --integrator cpodes --out " + dir + "/run");
    EXPECT_EQ(r.code, 1) << r.output;
    std::istringstream lines(r.output);
    std::string text, error;
    int mentions = 0;
    while (std::getline(lines, text)) {
        if (text.find("CPODES") != std::string::npos) ++mentions;
        if (text.rfind("error: ", 0) == 0) error = text;
    }
    EXPECT_EQ(mentions, 1) << r.output;  // the error line only, no raw block
    // Where it diverges depends on the last bits of the path arithmetic; that
    // CPODES's own time is the one Sinew names does not.
    const std::string diverged = "the simulation diverged at t = ";
    const size_t d = error.find(diverged);
    ASSERT_NE(d, std::string::npos) << error;
    const std::string when = error.substr(d + diverged.size(), error.find(' ', d + diverged.size()) - d - diverged.size());
    EXPECT_NE(error.find("is not finite (CPODES said, once: [CPODES ERROR] CPode At t = " + when), std::string::npos)
        << r.output;
    EXPECT_EQ(error.find("e-324"), std::string::npos) << error;  // no time from a failed state
    EXPECT_FALSE(hasNonFinite(readMotionFile(dir + "/run/states.sto")));
}

}  // namespace
}  // namespace sinew::test
