// The sinew command line as a user runs it: outputs, exit codes, messages,
// and no half-written files.
#include <gtest/gtest.h>

#include <algorithm>

#include "support/command.h"
#include "support/plugins.h"

#include <cstdio>
#include <cmath>
#include <cstdlib>
#include <vector>
#include <fstream>
#include <sstream>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

using sinew::test::CommandResult;
using sinew::test::exists;
using sinew::test::sinew;
using sinew::test::slurp;
using sinew::test::tempDir;

TEST(Cli, SweepWritesTheDocumentedColumns) {
    const std::string out = tempDir() + "/knee.csv";
    const CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-120:0:30 --set hip_flexion_r=20 "
                        "--muscles rect_fem_r,group:knee_flexors --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    std::istringstream csv(slurp(out));
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header,
              "pose,hip_flexion_r,hip_adduction_r,hip_rotation_r,knee_angle_r,ankle_angle_r,subtalar_angle_r,"
              "mtp_angle_r,muscle,mt_length,moment_arm:hip_flexion_r,moment_arm:hip_adduction_r,"
              "moment_arm:hip_rotation_r,moment_arm:knee_angle_r,moment_arm:ankle_angle_r,"
              "moment_arm:subtalar_angle_r,moment_arm:mtp_angle_r,fiber_length,normalized_fiber_length,"
              "pennation_angle,tendon_length,active_fiber_force,passive_fiber_force,tendon_force,"
              "moment:hip_flexion_r,moment:hip_adduction_r,moment:hip_rotation_r,moment:knee_angle_r,"
              "moment:ankle_angle_r,moment:subtalar_angle_r,moment:mtp_angle_r");
    std::string line;
    int rows = 0;
    std::string first;
    while (std::getline(csv, line)) {
        if (rows == 0) first = line;
        ++rows;
    }
    // knee -120, -90, -60, -30, 0 (the range ends at -120.0003 deg) x (rect_fem + 7 knee flexors)
    EXPECT_EQ(rows, 5 * 8);
    EXPECT_EQ(first.rfind("0,20,0,0,-120,0,0,0,semimem_r,", 0), 0u) << first;  // model order
    EXPECT_NE(r.output.find("wrote 40 rows"), std::string::npos) << r.output;
}

// Reads a CSV of numbers (text cells as NaN) into rows, with the header.
std::vector<std::vector<double>> readCsv(const std::string& path, std::vector<std::string>& header) {
    std::istringstream in(slurp(path));
    std::string line;
    std::vector<std::vector<double>> rows;
    header.clear();
    auto split = [](const std::string& l) {
        std::vector<std::string> cells;
        std::stringstream ss(l);
        std::string c;
        while (std::getline(ss, c, ',')) cells.push_back(c);
        return cells;
    };
    if (std::getline(in, line)) header = split(line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        for (const auto& c : split(line)) {
            char* end = nullptr;
            const double v = std::strtod(c.c_str(), &end);
            row.push_back(end && *end == '\0' && !c.empty() ? v : std::nan(""));
        }
        rows.push_back(row);
    }
    return rows;
}

int columnOf(const std::vector<std::string>& header, const std::string& name) {
    for (size_t i = 0; i < header.size(); ++i)
        if (header[i] == name) return static_cast<int>(i);
    return -1;
}

TEST(Cli, TotalsAreSumsAndActiveIsTotalMinusPassive) {
    const std::string dir = tempDir();
    const CommandResult r = sinew("sweep delp1990 --vary ankle_angle_r=-30:20:10 --muscles group:plantarflexors "
                                  "--activation 0.8 --out " + dir + "/m.csv --totals " + dir + "/t.csv");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("active_moment:ankle_angle_r"), std::string::npos) << r.output;
    std::vector<std::string> mh, th;
    const auto m = readCsv(dir + "/m.csv", mh);
    const auto t = readCsv(dir + "/t.csv", th);
    ASSERT_EQ(t.size(), 6u);
    ASSERT_EQ(m.size(), 6u * 3u);
    const int mm = columnOf(mh, "moment:ankle_angle_r"), tm = columnOf(th, "moment:ankle_angle_r");
    const int ta = columnOf(th, "active_moment:ankle_angle_r"), tp = columnOf(th, "passive_moment:ankle_angle_r");
    ASSERT_GE(mm, 0);
    ASSERT_GE(tm, 0);
    for (size_t p = 0; p < t.size(); ++p) {
        double sum = 0;
        for (size_t k = 0; k < 3; ++k) sum += m[p * 3 + k][mm];
        EXPECT_NEAR(t[p][tm], sum, 1e-6 * (1 + std::abs(sum)));
        EXPECT_NEAR(t[p][ta] + t[p][tp], t[p][tm], 1e-6 * (1 + std::abs(sum)));
        EXPECT_LT(t[p][tm], 0.0);  // plantarflexors: negative about ankle_angle_r
    }
    // The passive moment does not depend on activation: a = 0 gives only it.
    const CommandResult r0 = sinew("sweep delp1990 --vary ankle_angle_r=-30:20:10 --muscles group:plantarflexors "
                                   "--activation 0 --out " + dir + "/m0.csv --totals " + dir + "/t0.csv");
    ASSERT_EQ(r0.code, 0) << r0.output;
    const auto t0 = readCsv(dir + "/t0.csv", th);
    for (size_t p = 0; p < t.size(); ++p) {
        EXPECT_NEAR(t0[p][tp], t[p][tp], 1e-9 * (1 + std::abs(t[p][tp])));
        EXPECT_NEAR(t0[p][ta], 0.0, 1e-9);
    }
}

TEST(Cli, ActivationOutsideZeroOneIsRefused) {
    const std::string dir = tempDir();
    const CommandResult r = sinew("sweep delp1990 --activation 1.5 --out " + dir + "/x.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("--activation must lie in [0, 1]"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/x.csv"));
}

TEST(Cli, StoAndPlotOutputs) {
    const std::string dir = tempDir();
    CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-120:0:10 --muscles rect_fem_r,vas_int_r --out " +
                            dir + "/knee.sto");
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* q : {"Length", "FiberLength", "TendonForce", "MomentArm_knee_angle_r", "Moment_knee_angle_r"})
        EXPECT_TRUE(exists(dir + "/knee_" + q + ".sto")) << q;
    if (std::system("command -v gnuplot > /dev/null 2>&1") != 0) GTEST_SKIP() << "gnuplot is not installed";
    r = sinew("sweep delp1990 --vary ankle_angle_r=-30:20:5 --muscles group:plantarflexors --plot " + dir +
              "/a.png --y moment:ankle_angle_r --plot-total --out " + dir + "/a.csv");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_GT(slurp(dir + "/a.png").size(), 1000u);
    r = sinew("sweep delp1990 --vary ankle_angle_r=-30:20:5 --vary knee_angle_r=-90,0 --plot " + dir +
              "/b.png --y tendon_force --out " + dir + "/b.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("exactly one varied coordinate"), std::string::npos) << r.output;
}

// Reads an OpenSim .sto: header lines up to endheader, then a tab-separated
// column header and rows of numbers.
std::vector<std::vector<double>> readSto(const std::string& path, std::vector<std::string>& header) {
    std::istringstream in(slurp(path));
    std::string line;
    while (std::getline(in, line) && line != "endheader") {
    }
    std::vector<std::vector<double>> rows;
    header.clear();
    if (std::getline(in, line)) {
        std::stringstream ss(line);
        std::string c;
        while (ss >> c) header.push_back(c);
    }
    while (std::getline(in, line)) {
        std::stringstream ss(line);
        std::vector<double> row;
        double v;
        while (ss >> v) row.push_back(v);
        if (!row.empty()) rows.push_back(row);
    }
    return rows;
}

TEST(Cli, StoFilesParseBackAndMatchTheCsvNumbers) {
    const std::string dir = tempDir();
    const std::string sweep = "sweep delp1990 --vary knee_angle_r=-120:0:15 --muscles rect_fem_r,vas_int_r,semimem_r ";
    ASSERT_EQ(sinew(sweep + "--out " + dir + "/k.csv").code, 0);
    ASSERT_EQ(sinew(sweep + "--out " + dir + "/k.sto").code, 0);
    std::vector<std::string> ch;
    const auto csv = readCsv(dir + "/k.csv", ch);
    const std::vector<std::pair<std::string, std::string>> quantities = {
        {"mt_length", "Length"}, {"tendon_force", "TendonForce"}, {"fiber_length", "FiberLength"},
        {"moment_arm:knee_angle_r", "MomentArm_knee_angle_r"}, {"moment:knee_angle_r", "Moment_knee_angle_r"}};
    int compared = 0;
    for (const auto& [column, quantity] : quantities) {
        std::vector<std::string> sh;
        const auto sto = readSto(dir + "/k_" + quantity + ".sto", sh);
        ASSERT_EQ(sto.size(), 9u) << quantity;  // -120 .. 0 by 15 (the range ends at -120.0003)
        ASSERT_EQ(sh.size(), 4u) << quantity;
        EXPECT_EQ(sh[0], "knee_angle_r");
        const int col = columnOf(ch, column), knee = columnOf(ch, "knee_angle_r");
        for (size_t p = 0; p < sto.size(); ++p) {
            for (int k = 0; k < 3; ++k) {
                const auto& row = csv[p * 3 + k];
                // Rows come in model order: semimem_r, rect_fem_r, vas_int_r.
                const int m = columnOf(sh, k == 0 ? "semimem_r" : k == 1 ? "rect_fem_r" : "vas_int_r");
                ASSERT_GT(m, 0);
                EXPECT_NEAR(sto[p][0], row[knee], 1e-9 * (1 + std::abs(row[knee])));
                EXPECT_NEAR(sto[p][m], row[col], 1e-9 * (1 + std::abs(row[col]))) << quantity << " pose " << p;
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 5 * 9 * 3);
}

TEST(Cli, NoProgressBarWithoutATerminal) {
    // The bar is drawn only when stderr is a terminal (and a sweep lasts more
    // than a second), so logs and CI output stay clean.
    const std::string dir = tempDir();
    const CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-120:0:0.5 --vary hip_flexion_r=-10:90:1 "
                                  "--muscles group:knee_extensors --threads 1 --out " + dir + "/p.csv");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("poses)"), std::string::npos) << r.output;
}

TEST(Cli, SurgeryWritesThePostOperativeModelSweepsAndComparison) {
    const std::string dir = tempDir() + "/postop";
    const std::string plan = std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/achilles-lengthening-tp-transfer.yaml";
    const CommandResult r = sinew("surgery delp1990 " + plan + " --vary ankle_angle_r=-30:20:5 "
                                  "--muscles group:plantarflexors,tib_post_r,tib_ant_r --out " + dir);
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* f : {"model.yaml", "pre.csv", "post.csv", "comparison.csv"}) EXPECT_TRUE(exists(dir + "/" + f)) << f;
    EXPECT_NE(r.output.find("peak negative"), std::string::npos) << r.output;
    // Delp 1990 Figure 9: pre and post moments on one axis (drawn by gnuplot).
    if (std::system("command -v gnuplot > /dev/null 2>&1") == 0) EXPECT_GT(slurp(dir + "/moments.png").size(), 1000u);
    std::vector<std::string> h;
    const auto rows = readCsv(dir + "/comparison.csv", h);
    ASSERT_EQ(rows.size(), 11u);
    for (const char* c : {"pre_moment:ankle_angle_r", "post_moment:ankle_angle_r", "pre_active_moment:ankle_angle_r",
                          "post_active_moment:ankle_angle_r", "pre_passive_moment:ankle_angle_r",
                          "post_passive_moment:ankle_angle_r", "change_percent_moment:ankle_angle_r"})
        EXPECT_GE(columnOf(h, c), 0) << c;
    // The lengthened plantarflexors produce less plantarflexion at neutral.
    const int pre = columnOf(h, "pre_moment:ankle_angle_r"), post = columnOf(h, "post_moment:ankle_angle_r");
    const int ankle = columnOf(h, "ankle_angle_r");
    for (const auto& row : rows)
        if (std::abs(row[ankle]) < 1e-9) EXPECT_GT(row[post], row[pre]);
    // A change relative to a pre-operative 0 (no selected muscle crosses the
    // hip) is an empty field, not "nan"; a change relative to a moment is a number.
    const std::string text = slurp(dir + "/comparison.csv");
    EXPECT_EQ(text.find("nan"), std::string::npos);
    std::istringstream lines(text);
    std::string line;
    std::getline(lines, line);
    std::getline(lines, line);
    std::vector<std::string> cells;
    for (size_t start = 0;; ) {
        const size_t comma = line.find(',', start);
        cells.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    ASSERT_EQ(cells.size(), h.size()) << line;
    EXPECT_EQ(rows[0][columnOf(h, "pre_moment:hip_flexion_r")], 0.0);
    EXPECT_EQ(cells[columnOf(h, "change_percent_moment:hip_flexion_r")], "");
    EXPECT_FALSE(cells[columnOf(h, "change_percent_moment:ankle_angle_r")].empty());
    EXPECT_TRUE(std::isfinite(rows[0][columnOf(h, "change_percent_moment:ankle_angle_r")]));
    // The post-operative model is a model like any other.
    const CommandResult again = sinew("sweep " + dir + "/model.yaml --muscles tib_post_r --out " + dir + "/tp.csv");
    EXPECT_EQ(again.code, 0) << again.output;
}

// A plan path that is a folder gets the message a model folder gets, not a stream error.
TEST(Cli, ASurgeryPlanThatIsAFolderCannotBeOpened) {
    const std::string dir = tempDir();
    const CommandResult r = sinew("surgery delp1990 " + dir + " --out " + dir + "/out");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("error: " + dir + ": cannot open surgery plan file (no such file or not readable)"),
              std::string::npos)
        << r.output;
    const CommandResult model = sinew("info " + dir);
    EXPECT_NE(model.output.find("cannot open model file (no such file or not readable)"), std::string::npos)
        << model.output;
    EXPECT_FALSE(exists(dir + "/out"));
}

// A sweep's .sto outputs (one file per quantity) appear together or not at
// all: a folder in the way of one, found only when it is moved into place,
// leaves none of the others behind.
TEST(Cli, ASweepFailingAfterItsFirstFileLeavesNothing) {
    const std::string dir = tempDir();
    ASSERT_EQ(::mkdir((dir + "/knee_TendonForce.sto").c_str(), 0755), 0);
    const CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-60:0:30 --muscles rect_fem_r --out " + dir +
                                  "/knee.sto --totals " + dir + "/totals.csv");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("knee_TendonForce.sto"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/knee_Length.sto"));
    EXPECT_FALSE(exists(dir + "/totals.csv"));
    ASSERT_EQ(::rmdir((dir + "/knee_TendonForce.sto").c_str()), 0);
    const CommandResult ok = sinew("sweep delp1990 --vary knee_angle_r=-60:0:30 --muscles rect_fem_r --out " + dir +
                                   "/knee.sto --totals " + dir + "/totals.csv");
    EXPECT_EQ(ok.code, 0) << ok.output;
    EXPECT_TRUE(exists(dir + "/knee_Length.sto"));
    EXPECT_TRUE(exists(dir + "/knee_TendonForce.sto"));
    EXPECT_TRUE(exists(dir + "/totals.csv"));
}

TEST(Cli, ABadSurgeryPlanWritesNothing) {
    const std::string dir = tempDir();
    std::ofstream(dir + "/bad.yaml") << "sinew_surgery_plan: 1\nname: bad\noperations:\n"
                                        "  - {op: lengthen_tendon, muscle: solues_r, amount: 1 cm}\n";
    const CommandResult r = sinew("surgery delp1990 " + dir + "/bad.yaml --out " + dir + "/out");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("bad.yaml:4"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("solues_r"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/out"));
}

TEST(Cli, OversizedGridsAndThreadCountsAreHandled) {
    const std::string dir = tempDir();
    // Four axes of 65536 values would wrap a size_t product to 0.
    CommandResult r = sinew("sweep delp1990 --vary hip_flexion_r=0:32.7675:0.0005 --vary hip_adduction_r=-50:-17.2325:0.0005 "
                            "--vary knee_angle_r=-100:-67.2325:0.0005 --vary ankle_angle_r=-30:2.7675:0.0005 "
                            "--muscles soleus_r --out " + dir + "/z.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("poses; the limit is"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/z.csv"));
    r = sinew("sweep delp1990 --vary knee_angle_r=-120:0:0.001 --vary hip_flexion_r=-10:90:0.001 --out " + dir + "/y.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("the limit is"), std::string::npos) << r.output;
    // Far more threads than cores: capped, not a crash.
    r = sinew("sweep delp1990 --vary knee_angle_r=-120:0:1 --muscles soleus_r --threads 200000 --out " + dir + "/t.csv");
    EXPECT_EQ(r.code, 0) << r.output;
}

TEST(Cli, NoOutputIsWrittenWhenAnotherOutputCannotBe) {
    const std::string dir = tempDir();
    const std::string sweep = "sweep delp1990 --vary ankle_angle_r=-30:20:10 --muscles soleus_r ";
    CommandResult r = sinew(sweep + "--out " + dir + "/a.csv --totals " + dir + "/missing/t.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("its folder does not exist"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/a.csv"));
    r = sinew(sweep + "--out " + dir + "/b.csv --plot " + dir + "/missing/p.png --y tendon_force");
    EXPECT_EQ(r.code, 1);
    EXPECT_FALSE(exists(dir + "/b.csv"));
    r = sinew(sweep + "--out " + dir + "/c.csv --totals " + dir + "/c.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("the same file is given for two outputs"), std::string::npos) << r.output;
    // The model file itself is never an output.
    std::ofstream(dir + "/m.yaml") << slurp(std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml");
    r = sinew("sweep " + dir + "/m.yaml --muscles soleus_r --out " + dir + "/m.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("it is one of the inputs"), std::string::npos) << r.output;
    const std::string plan = std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/hamstring-lengthening.yaml";
    // --out DIR is made with its missing parents, but not under a file.
    std::ofstream(dir + "/file") << "x";
    r = sinew("surgery delp1990 " + plan + " --out " + dir + "/file/missing/postop");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("cannot create the output folder: '" + dir + "/file' is not a folder"), std::string::npos)
        << r.output;
    r = sinew("surgery delp1990 " + plan + " --vary knee_angle_r=-60:0:30 --out " + dir + "/missing/postop");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(exists(dir + "/missing/postop/model.yaml")) << r.output;
}

TEST(Cli, SurgerySummaryOfOnePoseListsItOnce) {
    const std::string dir = tempDir();
    const std::string plan = std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/hamstring-lengthening.yaml";
    const CommandResult r = sinew("surgery delp1990 " + plan + " --vary knee_angle_r=-30 --muscles group:knee_flexors --out " +
                                  dir + "/po");
    ASSERT_EQ(r.code, 0) << r.output;
    size_t lines = 0;
    for (size_t at = r.output.find("  at knee_angle_r"); at != std::string::npos; at = r.output.find("  at knee_angle_r", at + 1))
        ++lines;
    EXPECT_EQ(lines, 3u) << r.output;  // moment, active and passive moment, once each
}

TEST(Cli, PrintsAPivotTable) {
    const std::string out = tempDir() + "/k.csv";
    const CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-90:0:45 --muscles vas_int_r --print "
                        "moment_arm:knee_angle_r --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("moment_arm:knee_angle_r (mm)"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("vas_int_r"), std::string::npos);
}

TEST(Cli, ExitCodesAndMessages) {
    const std::string dir = tempDir();
    EXPECT_EQ(sinew("--version").code, 0);
    EXPECT_NE(sinew("--version").output.find("sinew 0."), std::string::npos);
    for (const char* sub : {"info", "sweep"}) {
        const CommandResult h = sinew(std::string(sub) + " --help");
        EXPECT_EQ(h.code, 0) << sub;
        EXPECT_NE(h.output.find("Example"), std::string::npos) << sub;
    }
    // Usage errors: 2.
    EXPECT_EQ(sinew("").code, 2);
    EXPECT_EQ(sinew("sweep delp1990 --bogus --out " + dir + "/x.csv").code, 2);
    EXPECT_EQ(sinew("sweep delp1990").code, 2);  // --out is required
    // Input errors: 1, with the element named, and nothing written.
    CommandResult r = sinew("sweep delp1990 --vary knee_angel_r=-10:0:5 --out " + dir + "/a.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("coordinate 'knee_angel_r'"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/a.csv"));
    r = sinew("sweep delp1990 --vary knee_angle_r=0:30:10 --out " + dir + "/b.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("unreachable pose"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/b.csv"));
    r = sinew("sweep delp1990 --muscles soleus_r,nosuch_r --out " + dir + "/c.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("muscle 'nosuch_r'"), std::string::npos) << r.output;
    r = sinew("info " + dir + "/missing.yaml");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("missing.yaml"), std::string::npos) << r.output;
    // A bad model file: the file and line in the message.
    std::ofstream(dir + "/bad.yaml") << "sinew_model: 1\nname: x\nsegments:\n  - {name: a, mass: -1}\njoints: []\n";
    r = sinew("sweep " + dir + "/bad.yaml --out " + dir + "/d.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("bad.yaml:4"), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/d.csv"));
    // An output that cannot be written: error, and no temporary file left behind.
    r = sinew("sweep delp1990 --vary knee_angle_r=-10:0:5 --out " + dir + "/nofolder/e.csv");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("cannot write"), std::string::npos) << r.output;
}

TEST(Cli, MissingMeshesAreAWarningAndTheGeometryPathFindsThem) {
    // The shipped model references meshes it does not ship: a warning, not an error.
    CommandResult r = sinew("info delp1990");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: 10 mesh file(s) not found"), std::string::npos) << r.output;
    // A sweep needs no meshes, so it does not warn about them.
    EXPECT_EQ(sinew("sweep delp1990 --muscles soleus_r --out " + tempDir() + "/s.csv").output.find("mesh"), std::string::npos);
    const std::string geometry = std::string(SINEW_REFERENCE_DIR) + "/geometry";
    if (!exists(geometry + "/femur_r.vtp")) GTEST_SKIP() << "../shared/reference/geometry is absent";
    r = sinew("info delp1990", "SINEW_GEOMETRY_PATH=" + geometry);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("warning"), std::string::npos) << r.output;
}

TEST(Cli, PluginsAreFoundOnThePluginPathAndDuplicatesRefused) {
    // A second copy of the csv plugin in an extra folder is found through both
    // SINEW_PLUGIN_PATH and --plugin-path, and refused as a duplicate name.
    const std::string dir = tempDir();
    const std::string copy = "cp " + std::string(SINEW_PLUGIN_DIR) + "/libsinew_csv.so " + dir + "/libsinew_csv_copy.so";
    ASSERT_EQ(std::system(copy.c_str()), 0);
    CommandResult r = sinew("info delp1990", "SINEW_PLUGIN_PATH=" + dir);
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("duplicate writer plugin name 'csv' (in " + dir + "/libsinew_csv_copy.so)"),
              std::string::npos)
        << r.output;
    r = sinew("--plugin-path " + dir + " info delp1990");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("duplicate writer plugin name 'csv'"), std::string::npos) << r.output;
    // A library without the entry point is refused by name.
    std::ofstream(dir + "/libnot_a_plugin.so") << "not an ELF file";
    std::remove((dir + "/libsinew_csv_copy.so").c_str());
    r = sinew("--plugin-path " + dir + " info delp1990");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("cannot load plugin " + dir + "/libnot_a_plugin.so"), std::string::npos) << r.output;
}

TEST(Cli, InfoListsTheModel) {
    const CommandResult r = sinew("info delp1990");
    ASSERT_EQ(r.code, 0) << r.output;
    for (const char* s : {"segments (7)", "muscles (43)", "knee_angle_r", "[ -120.000,     0.000] deg", "glut_med1_r",
                          "knee_extensors", "yaml", "csv", "driven frame", "markers (19)",
                          "  R.Heel                   on calcn_r    at (-0.0200, 0.0200, 0.0000) m\n"})
        EXPECT_NE(r.output.find(s), std::string::npos) << s << "\n" << r.output;
}

// ---- hostile model files: an input error (exit 1) with a bounded report, never a crash ----

// delp1990 with `count` more landmarks (about 80 bytes each) before its groups,
// on its segments in turn or all on `segment`.
std::string delp1990WithLandmarks(size_t count, const char* segment = nullptr) {
    const std::string model = slurp(std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml");
    const size_t groups = model.find("\ngroups:");
    if (groups == std::string::npos) return "";
    std::string text = model.substr(0, groups + 1);
    text.reserve(model.size() + 80 * count);
    const char* const segments[] = {"pelvis", "femur_r", "tibia_r", "talus_r", "calcn_r", "toes_r"};
    char line[160];
    for (size_t i = 0; i < count; ++i) {
        std::snprintf(line, sizeof line, "  - {name: marker_%07zu, segment: %s, location: [%.4f, %.4f, %.4f]}\n", i,
                      segment ? segment : segments[i % 6], 0.001 * (i % 97), -0.002 * (i % 89), 0.003 * (i % 13));
        text += line;
    }
    return text + model.substr(groups + 1);
}

// Runs sinew with `args`, its output to /dev/null, and returns its own peak
// resident memory (bytes) from wait4, which counts that child alone.
long peakMemoryOfSinew(const std::vector<std::string>& args, int& exitCode) {
    const std::string bin = std::string(SINEW_BIN_DIR) + "/sinew";
    std::vector<char*> argv{const_cast<char*>(bin.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        ::dup2(null, 2);
        ::execv(bin.c_str(), argv.data());
        ::_exit(127);
    }
    int status = 0;
    struct rusage usage {};
    if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return -1;
    exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return usage.ru_maxrss * 1024L;  // Linux reports kilobytes
}

TEST(Cli, NativeModelMemoryIsAtMostTenTimesTheFile) {
    // 10 MB of landmarks (the 50 MB case is tools/benchmarks/model_file_bench.cpp).
    // yaml-cpp's node tree took about 63 times the file; the compact tree of
    // plugins/yaml/yaml_document.h, about 3.
    const std::string dir = tempDir(), file = dir + "/many_landmarks.yaml";
    const std::string text = delp1990WithLandmarks(125000);
    ASSERT_FALSE(text.empty());
    std::ofstream(file) << text;
    int code = -1;
    const long peak = peakMemoryOfSinew({"info", file}, code);
    ASSERT_EQ(code, 0);
    ASSERT_GT(peak, 0);
    const double ratio = static_cast<double>(peak) / static_cast<double>(text.size());
    EXPECT_LE(ratio, 10.0) << "peak RSS " << peak / 1e6 << " MB for a " << text.size() / 1e6 << " MB file";
    std::remove(file.c_str());
}

TEST(Cli, ManyErrorsPrintTheFirstFiftyAndACount) {
    const std::string dir = tempDir(), file = dir + "/bad_landmarks.yaml";
    std::ofstream(file) << delp1990WithLandmarks(100000, "talux_r");
    const CommandResult r = sinew("info " + file);
    EXPECT_EQ(r.code, 1);
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 51) << r.output.substr(0, 2000);
    EXPECT_EQ(r.output.rfind("error: " + file + ":", 0), 0u) << r.output.substr(0, 200);
    EXPECT_NE(r.output.find("landmark 'marker_0000003': unknown segment 'talux_r'"), std::string::npos);
    EXPECT_NE(r.output.find("\n... and 99950 more problems (only the first 50 are shown)\n"), std::string::npos)
        << r.output.substr(r.output.size() > 300 ? r.output.size() - 300 : 0);
    std::remove(file.c_str());
}

TEST(Cli, ASkeletonThatNamesItselfIsAnInputErrorNotACrash) {
    const std::string dir = tempDir();
    std::ofstream(dir + "/self.yaml") << "sinew_model: 1\nskeleton: self.yaml\n";
    CommandResult r = sinew("info " + dir + "/self.yaml");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(dir + "/self.yaml:2: skeleton: 'self.yaml' is this file itself"), std::string::npos)
        << r.output;
    std::ofstream(dir + "/a.yaml") << "sinew_model: 1\nskeleton: b.yaml\n";
    std::ofstream(dir + "/b.yaml") << "sinew_model: 1\nskeleton: a.yaml\n";
    r = sinew("info " + dir + "/a.yaml");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("skeletons would name each other forever"), std::string::npos) << r.output;
}

TEST(Cli, ASurgeryPlanWithASecondDocumentIsRefused) {
    const std::string dir = tempDir();
    std::ofstream(dir + "/two.yaml") << "sinew_surgery_plan: 1\nname: two\noperations:\n"
                                        "  - {op: lengthen_tendon, muscle: soleus_r, amount: 1 cm}\n"
                                        "---\nname: forgotten\n";
    CommandResult r = sinew("surgery delp1990 " + dir + "/two.yaml --out " + dir + "/out");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("two.yaml:5: a second YAML document (after '---'); a surgery plan holds one document"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(dir + "/out"));
    std::ofstream(dir + "/nul.yaml") << "sinew_surgery_plan: 1\nname: nul\noperations:\n"
                                        "  - {op: lengthen_tendon, muscle: \"soleus\\0_r\", amount: 1 cm}\n";
    r = sinew("surgery delp1990 " + dir + "/nul.yaml --out " + dir + "/out");
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.output.find("nul.yaml:4"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("a name cannot contain a control character, got 0x00"), std::string::npos) << r.output;
}

// A plan whose text makes yaml-cpp's LoadAll find empty documents without end
// (found by the surgery_plan fuzzer: it ran until the time-out) is refused at
// once, by line.
TEST(Cli, ASurgeryPlanThatNeverEndsAsYamlIsRefusedAtOnce) {
    const std::string dir = tempDir();
    std::ofstream(dir + "/odd.yaml") << "# Medial hamstrings lengths (more hip flexion,\n,surgery_plan: 1\n"
                                        "na:e: hamstring-lve hamstr ount: 1 cm\n";
    const CommandResult r = sinew("surgery delp1990 " + dir + "/odd.yaml --out " + dir + "/out");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("odd.yaml:2: "), std::string::npos) << r.output;
    EXPECT_FALSE(exists(dir + "/out"));
}

// A segment with an inertia but no mass (Simbody's "internal bug" assertion,
// found by the osim and yaml_model fuzzers): kinematics and statics run, and
// forward dynamics is refused naming file, line and segment.
TEST(Cli, AnInertiaWithoutMassIsRefusedOnlyForDynamics) {
    const std::string dir = tempDir();
    std::string model = slurp(sinew::test::shippedModel("delp1990"));
    const std::string pelvis = "{name: pelvis, mass: 11.777,";
    const size_t at = model.find(pelvis);
    ASSERT_NE(at, std::string::npos) << "the delp1990 pelvis line changed";
    model.replace(at, pelvis.size(), "{name: pelvis, mass: 0,");
    int line = 1;
    for (size_t i = 0; i < at; ++i) line += model[i] == '\n';
    std::ofstream(dir + "/model.yaml") << model;
    CommandResult r = sinew("sweep " + dir + "/model.yaml --vary knee_angle_r=-90:0:45 --out " + dir + "/knee.csv");
    EXPECT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output.find("SimTK"), std::string::npos) << r.output;
    r = sinew("simulate " + dir + "/model.yaml --duration 0.01 --out " + dir + "/run");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("model.yaml:" + std::to_string(line) +
                            ": segment 'pelvis': inertia is not physical: a segment without mass has no inertia"),
              std::string::npos)
        << r.output;
    EXPECT_FALSE(exists(dir + "/run"));
}

}  // namespace
