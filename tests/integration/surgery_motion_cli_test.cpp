// `sinew surgery --motion`: a plan's effect over the frames of a motion, checked
// by physics rather than against stored numbers. A tendon lengthening changes
// the tendon slack length only: the path (musculotendon length, moment arms) is
// the same at every frame, and with a rigid tendon the tendon is exactly the
// amount longer and the fibre's projection along it exactly that much shorter.
// Moving an insertion along its own segment changes the path length by the
// change of the last straight stretch, computed here from the model's own
// point locations. Plus the refusals (docs/surgery-plans.md, "What `sinew
// surgery` writes").
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <dirent.h>
#include <map>
#include <sstream>

#include "support/command.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

// A CSV as written by plugins/csv: a label line, then rows; cells as text.
struct Csv {
    std::vector<std::string> labels;
    std::vector<std::vector<std::string>> rows;
    size_t col(const std::string& name) const {
        const auto it = std::find(labels.begin(), labels.end(), name);
        EXPECT_NE(it, labels.end()) << "no column " << name;
        return static_cast<size_t>(it - labels.begin());
    }
    double number(size_t r, const std::string& name) const { return std::stod(rows[r][col(name)]); }
};

Csv readCsv(const std::string& path) {
    Csv csv;
    std::istringstream in(slurp(path));
    for (std::string line; std::getline(in, line);) {
        std::vector<std::string> cells;
        std::istringstream s(line);
        for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
        if (csv.labels.empty()) csv.labels = cells;
        else csv.rows.push_back(cells);
    }
    return csv;
}

void writeFile(const std::string& path, const std::string& text) {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr) << path;
    std::fputs(text.c_str(), f);
    std::fclose(f);
}

int filesIn(const std::string& dir) {
    int n = 0;
    DIR* d = ::opendir(dir.c_str());
    while (dirent* e = d ? ::readdir(d) : nullptr) n += e->d_name[0] != '.';
    if (d) ::closedir(d);
    return n;
}

// One second of a walking-like swing of the right leg (degrees): the hip from
// 30 degrees of flexion to 10 of extension (delp1990 stops at 11), the knee between 5 and 65 degrees of
// flexion, the ankle +-5 degrees; 41 frames.
std::string walkLikeMotion(const std::string& dir) {
    std::ostringstream m;
    m << "walk\nversion=1\ninDegrees=yes\nendheader\ntime\thip_flexion_r\tknee_angle_r\tankle_angle_r\n";
    for (int i = 0; i <= 40; ++i) {
        const double t = i / 40.0, w = 2 * M_PI * t;
        m << t << '\t' << 10 + 20 * std::cos(w) << '\t' << -35 + 30 * std::cos(w + 1.0) << '\t' << 5 * std::sin(w)
          << '\n';
    }
    const std::string path = dir + "/walk.mot";
    writeFile(path, m.str());
    return path;
}

const MuscleSpec& muscleOf(const ModelSpec& spec, const std::string& name) {
    for (const auto& m : spec.muscles)
        if (m.name == name) return m;
    ADD_FAILURE() << "no muscle " << name;
    return spec.muscles.front();
}

TEST(SurgeryMotion, TendonLengtheningKeepsThePathAndShortensTheFibresByTheAmount) {
    const std::string dir = tempDir();
    const std::string motion = walkLikeMotion(dir);
    // 2 cm for semimembranosus, 10 % of its own tendon slack length for semitendinosus.
    const double amount = 0.02, percent = 10;
    writeFile(dir + "/plan.yaml",
              "sinew_surgery_plan: 1\nname: medial-hamstrings\noperations:\n"
              "  - op: lengthen_tendon\n    muscles: [semimem_r]\n    amount: 2 cm\n"
              "  - op: lengthen_tendon\n    muscle: semiten_r\n    amount: 10 %\n");
    const double semitenTs = muscleOf(delp1990Spec(), "semiten_r").parameter("tendon_slack_length", 0.0);
    const std::map<std::string, double> expected = {
        {"semimem_r", amount}, {"semiten_r", percent / 100 * semitenTs}, {"bifemlh_r", 0.0}};

    for (const bool rigid : {true, false}) {
        SCOPED_TRACE(rigid ? "rigid tendon" : "compliant tendon");
        const std::string out = dir + (rigid ? "/rigid" : "/compliant");
        const CommandResult r = sinew("surgery delp1990 " + dir + "/plan.yaml --motion " + motion +
                                      " --muscles semimem_r,semiten_r,bifemlh_r --out " + out +
                                      (rigid ? " --rigid-tendon" : ""));
        ASSERT_EQ(r.code, 0) << r.output;
        EXPECT_NE(r.output.find("41 frames"), std::string::npos) << r.output;
        const Csv c = readCsv(out + "/motion_comparison.csv");
        ASSERT_EQ(c.rows.size(), 41u * 3);
        ASSERT_EQ(c.labels[0], "time");
        ASSERT_EQ(c.labels[1], "frame");
        ASSERT_EQ(c.labels[2], "muscle");
        // Every quantity has its pre, post and change, and the change is post - pre.
        std::vector<std::string> quantities;
        for (size_t k = 3; k < c.labels.size(); k += 3) {
            ASSERT_EQ(c.labels[k].rfind("pre_", 0), 0u) << c.labels[k];
            const std::string q = c.labels[k].substr(4);
            ASSERT_EQ(c.labels[k + 1], "post_" + q);
            ASSERT_EQ(c.labels[k + 2], "change_" + q);
            quantities.push_back(q);
        }
        for (const char* q : {"mt_length", "fiber_length", "tendon_length", "moment_arm:knee_angle_r",
                              "moment_arm:hip_flexion_r", "moment:knee_angle_r"})
            EXPECT_NE(std::find(quantities.begin(), quantities.end(), q), quantities.end()) << q;
        // Coordinates no selected muscle spans are not compared.
        EXPECT_EQ(std::find(quantities.begin(), quantities.end(), "moment_arm:ankle_angle_r"), quantities.end());

        double worstPath = 0, worstTendon = 0, worstFibre = 0;
        int slackFrames = 0;
        for (size_t i = 0; i < c.rows.size(); ++i) {
            const std::string muscle = c.rows[i][2];
            for (const auto& q : quantities)
                EXPECT_NEAR(c.number(i, "change_" + q), c.number(i, "post_" + q) - c.number(i, "pre_" + q),
                            1e-9 * std::max(1.0, std::fabs(c.number(i, "pre_" + q))));
            // The path is untouched: length and every moment arm, exactly.
            worstPath = std::max(worstPath, std::fabs(c.number(i, "change_mt_length")));
            for (const auto& q : quantities)
                if (q.rfind("moment_arm:", 0) == 0) worstPath = std::max(worstPath, std::fabs(c.number(i, "change_" + q)));
            // In both states the fibre along the tendon plus the tendon is the path.
            for (const char* side : {"pre_", "post_"}) {
                const double along = c.number(i, std::string(side) + "fiber_length") *
                                     std::cos(c.number(i, std::string(side) + "pennation_angle") * M_PI / 180);
                EXPECT_NEAR(along + c.number(i, std::string(side) + "tendon_length"),
                            c.number(i, std::string(side) + "mt_length"), 1e-9)
                    << muscle << " row " << i;
            }
            const double lengthened = expected.at(muscle);
            // Where the lengthened tendon is longer than the path, the muscle is
            // slack: no force, the fibre folded (pennation 90 degrees) and the
            // tendon the whole path (a rigid tendon's rule).
            const bool slack = c.number(i, "post_tendon_force") == 0.0 &&
                               c.number(i, "post_mt_length") < c.number(i, "pre_tendon_length") + lengthened;
            if (slack) {
                ++slackFrames;
                EXPECT_NEAR(c.number(i, "post_tendon_length"), c.number(i, "post_mt_length"), 1e-9);
                EXPECT_NEAR(c.number(i, "post_pennation_angle"), 90.0, 1e-6);
            } else if (rigid || lengthened == 0.0) {
                worstTendon = std::max(worstTendon, std::fabs(c.number(i, "change_tendon_length") - lengthened));
                const double preAlong = c.number(i, "pre_fiber_length") *
                                        std::cos(c.number(i, "pre_pennation_angle") * M_PI / 180);
                const double postAlong = c.number(i, "post_fiber_length") *
                                         std::cos(c.number(i, "post_pennation_angle") * M_PI / 180);
                worstFibre = std::max(worstFibre, std::fabs(postAlong - preAlong + lengthened));
            } else {
                // A compliant tendon stretches less when the shorter fibre pulls less.
                EXPECT_LT(c.number(i, "change_fiber_length"), 0.0) << muscle << " row " << i;
                EXPECT_GT(c.number(i, "change_tendon_length"), 0.0) << muscle << " row " << i;
            }
        }
        std::printf("%s: |change of path length and moment arms| <= %.2g m, |tendon change - amount| <= %.2g m, "
                    "|fibre change along the tendon + amount| <= %.2g m; %d (frame, muscle) slack after\n",
                    rigid ? "rigid" : "compliant", worstPath, worstTendon, worstFibre, slackFrames);
        EXPECT_EQ(worstPath, 0.0);
        EXPECT_LT(worstTendon, 1e-9);
        EXPECT_LT(worstFibre, 1e-9);
        // pre.csv and post.csv are `sinew analyze --out FILE.csv` tables.
        const Csv pre = readCsv(out + "/pre.csv");
        EXPECT_EQ(pre.labels[0], "time");
        EXPECT_EQ(pre.rows.size(), 41u * 3);
        EXPECT_TRUE(exists(out + "/post.csv"));
        EXPECT_TRUE(exists(out + "/model.yaml"));
        EXPECT_TRUE(exists(out + "/motion_mt_length.png"));
        EXPECT_TRUE(exists(out + "/motion_fiber_length.png"));
    }
}

// semiten_r's last two points are fixed on the tibia, so moving its insertion on
// the tibia changes the path by the change of that stretch, at every frame:
// |P3 - P4'| - |P3 - P4|.
TEST(SurgeryMotion, InsertionMoveChangesThePathByTheGeometricAmount) {
    const MuscleSpec& semiten = muscleOf(delp1990Spec(), "semiten_r");
    const size_t n = semiten.path.size();
    ASSERT_GE(n, 2u);
    const PathPointSpec &before = semiten.path[n - 2], &insertion = semiten.path[n - 1];
    ASSERT_EQ(before.segment, "tibia_r");
    ASSERT_EQ(insertion.segment, "tibia_r");
    // 1.5 cm distally and 0.5 cm anteriorly: an advancement down the tibia.
    const Vec3d moved{insertion.location[0] + 0.005, insertion.location[1] - 0.015, insertion.location[2]};
    auto distance = [](const Vec3d& a, const Vec3d& b) {
        return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
    };
    const double geometric = distance(before.location, moved) - distance(before.location, insertion.location);
    ASSERT_GT(std::fabs(geometric), 0.005);

    const std::string dir = tempDir();
    const std::string motion = walkLikeMotion(dir);
    char plan[512];
    std::snprintf(plan, sizeof plan,
                  "sinew_surgery_plan: 1\nname: semiten-advancement\noperations:\n"
                  "  - op: move_point\n    muscle: semiten_r\n    point: %s\n    segment: tibia_r\n"
                  "    location: [%.17g, %.17g, %.17g]\n",
                  insertion.name.c_str(), moved[0], moved[1], moved[2]);
    writeFile(dir + "/plan.yaml", plan);
    const CommandResult r = sinew("surgery delp1990 " + dir + "/plan.yaml --motion " + motion +
                                  " --muscles semiten_r,semimem_r --y mt_length,moment_arm:knee_angle_r --out " + dir +
                                  "/out");
    ASSERT_EQ(r.code, 0) << r.output;
    const Csv c = readCsv(dir + "/out/motion_comparison.csv");
    ASSERT_EQ(c.rows.size(), 41u * 2);
    double worst = 0, largestMomentArmChange = 0;
    for (size_t i = 0; i < c.rows.size(); ++i) {
        if (c.rows[i][2] == "semimem_r") {
            EXPECT_EQ(c.number(i, "change_mt_length"), 0.0);  // not operated on
            continue;
        }
        worst = std::max(worst, std::fabs(c.number(i, "change_mt_length") - geometric));
        largestMomentArmChange = std::max(largestMomentArmChange, std::fabs(c.number(i, "change_moment_arm:knee_angle_r")));
    }
    std::printf("semiten_r insertion moved: geometric change %.6f m, max |path change - geometric| = %.2g m; "
                "max |knee moment arm change| %.2g m\n",
                geometric, worst, largestMomentArmChange);
    EXPECT_LT(worst, 1e-9);  // the CSV's 10 significant digits
    // A stretch between two points of one segment adds length but no moment
    // arm (it moves rigidly with the tibia): the knee moment arm is unchanged.
    EXPECT_EQ(largestMomentArmChange, 0.0);
    EXPECT_TRUE(exists(dir + "/out/motion_moment_arm_knee_angle_r.png"));
}

TEST(SurgeryMotion, ACycleGivesPercentsAndKeepsItsFrames) {
    const std::string dir = tempDir();
    const std::string motion = walkLikeMotion(dir);
    const std::string plan = std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/hamstring-lengthening.yaml";
    const CommandResult r = sinew("surgery delp1990 " + plan + " --motion " + motion +
                                  " --cycle 0.25:0.75 --muscles semimem_r --out " + dir + "/out");
    ASSERT_EQ(r.code, 0) << r.output;
    const Csv c = readCsv(dir + "/out/motion_comparison.csv");
    ASSERT_EQ(c.labels[1], "gait_cycle_percent");
    ASSERT_EQ(c.rows.size(), 21u);  // frames at 0.25, 0.275, ..., 0.75
    for (size_t i = 0; i < c.rows.size(); ++i) {
        EXPECT_NEAR(c.number(i, "gait_cycle_percent"), 100.0 * (c.number(i, "time") - 0.25) / 0.5, 1e-9);
        EXPECT_EQ(c.number(i, "frame"), static_cast<double>(i));
    }
    EXPECT_NEAR(c.number(0, "gait_cycle_percent"), 0.0, 1e-9);
    EXPECT_NEAR(c.number(20, "gait_cycle_percent"), 100.0, 1e-9);
}

TEST(SurgeryMotion, RefusalsWriteNothing) {
    const std::string dir = tempDir();
    const std::string motion = walkLikeMotion(dir);
    const std::string plan = std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/hamstring-lengthening.yaml";
    const std::string out = " --out " + dir + "/out";
    // A motion and a sweep at once, or cycle options without a motion: usage errors.
    EXPECT_EQ(sinew("surgery delp1990 " + plan + " --motion " + motion + " --vary knee_angle_r=-90:0:5" + out).code, 2);
    EXPECT_EQ(sinew("surgery delp1990 " + plan + " --cycle 0:1 --vary knee_angle_r=-90:0:5" + out).code, 2);
    const CommandResult backwards = sinew("surgery delp1990 " + plan + " --motion " + motion + " --cycle 1:0" + out);
    EXPECT_EQ(backwards.code, 1);
    EXPECT_NE(backwards.output.find("T0 < T1"), std::string::npos) << backwards.output;
    // A cycle with no frames of the motion in it.
    const CommandResult empty = sinew("surgery delp1990 " + plan + " --motion " + motion + " --cycle 5:6" + out);
    EXPECT_EQ(empty.code, 1);
    EXPECT_NE(empty.output.find("0 frame(s) of the motion lie in that time range"), std::string::npos) << empty.output;
    // A quantity that is not compared.
    const CommandResult y = sinew("surgery delp1990 " + plan + " --motion " + motion +
                                  " --muscles semimem_r --y moment_arm:ankle_angle_r" + out);
    EXPECT_EQ(y.code, 1);
    EXPECT_NE(y.output.find("--y moment_arm:ankle_angle_r: not a compared quantity"), std::string::npos) << y.output;
    // A frame out of range: the rules of `sinew analyze`, with file, line, column and time.
    writeFile(dir + "/far.mot", "inDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t-10\n0.5\t-170\n");
    const CommandResult far = sinew("surgery delp1990 " + plan + " --motion " + dir + "/far.mot" + out);
    EXPECT_EQ(far.code, 1);
    EXPECT_NE(far.output.find("far.mot:5: column 'knee_angle_r': frame at time 0.5 s: unreachable pose"),
              std::string::npos)
        << far.output;
    // Coordinates the motion lacks are held at their defaults, with a warning; a
    // cycle with one frame is refused.
    writeFile(dir + "/knee.mot", "inDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t-10\n0.5\t-20\n");
    const CommandResult partial = sinew("surgery delp1990 " + plan + " --motion " + dir + "/knee.mot --cycle 0:0.1" + out);
    EXPECT_EQ(partial.code, 1);
    EXPECT_NE(partial.output.find("not in the motion, held at their defaults"), std::string::npos) << partial.output;
    EXPECT_NE(partial.output.find("1 frame(s) of the motion lie in that time range"), std::string::npos) << partial.output;
    EXPECT_EQ(filesIn(dir), 3);  // the three motions, no output folder
}

// OpenSim's own subject: the scaled gait2354 (its hamstrings lumped into
// bifemlh_r) over OpenSim's IK of the walk, hamstrings lengthened 2 cm.
TEST(SurgeryMotion, Subject01WalkHamstringLengthening) {
    std::string dir;
    if (!referenceDir("opensim-pipelines/gait2354", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const std::string out = tempDir();
    writeFile(out + "/plan.yaml",
              "sinew_surgery_plan: 1\nname: hamstrings\noperations:\n"
              "  - op: lengthen_tendon\n    muscle: bifemlh_r\n    amount: 2 cm\n");
    const CommandResult r =
        sinew("surgery " + dir + "/subject01_simbody.osim " + out + "/plan.yaml --motion " + dir +
              "/OutputReference/subject01_walk1_ik.mot --muscles bifemlh_r,psoas_r --rigid-tendon --out " + out + "/s");
    ASSERT_EQ(r.code, 0) << r.output;
    const Csv c = readCsv(out + "/s/motion_comparison.csv");
    ASSERT_EQ(c.rows.size(), 73u * 2);  // 0.4 to 1.6 s at 60 Hz, two muscles
    double worst = 0;
    for (size_t i = 0; i < c.rows.size(); ++i) {
        const bool operated = c.rows[i][2] == "bifemlh_r";
        EXPECT_EQ(c.number(i, "change_mt_length"), 0.0);
        EXPECT_EQ(c.number(i, "change_moment_arm:knee_angle_r"), 0.0);
        worst = std::max(worst, std::fabs(c.number(i, "change_tendon_length") - (operated ? 0.02 : 0.0)));
    }
    EXPECT_LT(worst, 1e-9);
}

}  // namespace
}  // namespace sinew::test
