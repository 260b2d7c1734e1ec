// The sto plugin: a sweep table becomes OpenSim MuscleAnalysis-style storage
// files, one per quantity, that parse back (with a reader written here, not
// in the product) to the table's numbers; failed writes leave nothing new.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "plugin/registry.h"
#include "support/plugins.h"
#include "table/table.h"

namespace sinew {
namespace {

namespace fs = std::filesystem;

// A legacy OpenSim storage file: header keys, column labels, rows of numbers.
struct Sto {
    std::string name;  // the first header line
    std::map<std::string, std::string> header;
    std::vector<std::string> labels;
    std::vector<std::vector<double>> rows;
};

std::vector<std::string> splitTabs(const std::string& line) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream in(line);
    while (std::getline(in, cell, '\t')) out.push_back(cell);
    return out;
}

Sto readSto(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw std::runtime_error("cannot open " + path);
    Sto s;
    std::string line;
    std::getline(in, s.name);
    while (std::getline(in, line) && line != "endheader") {
        const auto eq = line.find('=');
        if (eq == std::string::npos) throw std::runtime_error(path + ": header line without '=': " + line);
        s.header[line.substr(0, eq)] = line.substr(eq + 1);
    }
    if (line != "endheader") throw std::runtime_error(path + ": no endheader");
    if (!std::getline(in, line)) throw std::runtime_error(path + ": no column labels");
    s.labels = splitTabs(line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        for (const auto& cell : splitTabs(line)) {
            char* end = nullptr;
            row.push_back(std::strtod(cell.c_str(), &end));
            if (end == cell.c_str() || *end) throw std::runtime_error(path + ": not a number: '" + cell + "'");
        }
        if (row.size() != s.labels.size()) throw std::runtime_error(path + ": row with the wrong number of cells");
        s.rows.push_back(row);
    }
    return s;
}

std::set<std::string> filesIn(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
    return names;
}

// Printed with 10 significant digits.
void expectPrinted(double expected, double got, const std::string& what) {
    EXPECT_NEAR(got, expected, 1e-9 * std::max(1.0, std::fabs(expected))) << what;
}

class StoWriterTest : public ::testing::Test {
protected:
    void SetUp() override {
        test::loadBuildPlugins();
        std::string pattern = (fs::temp_directory_path() / "sinew_sto_XXXXXX").string();
        ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
    }
    void TearDown() override { fs::remove_all(dir_); }

    const TableWriter& writer() { return PluginRegistry::instance().writerFor("x.sto"); }

    fs::path dir_;
};

const std::vector<std::string> kMuscles = {"vas_int_r", "semimem_r"};
const std::vector<double> kKnee = {-90.0, -60.0, -30.0, 0.0};

// A sweep of the knee with the hip held at 30 deg: the columns of `sinew sweep`,
// values made up but distinct per (quantity, pose, muscle).
Table kneeSweep() {
    Table t;
    t.addNumberColumn("pose");
    t.addNumberColumn("hip_flexion_r");
    t.addNumberColumn("knee_angle_r");
    t.addTextColumn("muscle");
    for (const char* c : {"mt_length", "moment_arm:hip_flexion_r", "moment_arm:knee_angle_r", "pennation_angle",
                          "tendon_force", "moment:knee_angle_r", "fiber_velocity"})
        t.addNumberColumn(c);
    t.appendRows(kKnee.size() * kMuscles.size());
    for (size_t p = 0; p < kKnee.size(); ++p)
        for (size_t m = 0; m < kMuscles.size(); ++m) {
            const size_t r = p * kMuscles.size() + m;
            t.set(r, 0, static_cast<double>(p));
            t.set(r, 1, 30.0);
            t.set(r, 2, kKnee[p]);
            t.set(r, 3, kMuscles[m]);
            for (size_t c = 4; c < t.numColumns(); ++c)
                t.set(r, c, (m ? -1.0 : 1.0) * (0.123456789012 * (c - 3) + 0.0101 * p + 1e-4 * m));
        }
    return t;
}

TEST_F(StoWriterTest, OneFilePerQuantityWithOpenSimNames) {
    writer().write(kneeSweep(), (dir_ / "knee.sto").string());
    const std::set<std::string> expected = {
        "knee_Length.sto",       "knee_MomentArm_hip_flexion_r.sto", "knee_MomentArm_knee_angle_r.sto",
        "knee_PennationAngle.sto", "knee_TendonForce.sto",           "knee_Moment_knee_angle_r.sto",
        "knee_FiberVelocity.sto",  "knee_Coordinates.sto"};
    EXPECT_EQ(filesIn(dir_), expected);  // and no temporaries, no knee.sto
}

TEST_F(StoWriterTest, HeadersAndNumbersReadBack) {
    const Table t = kneeSweep();
    writer().write(t, (dir_ / "knee.sto").string());
    const std::map<std::string, int> files = {{"Length", 4},          {"MomentArm_hip_flexion_r", 5},
                                              {"MomentArm_knee_angle_r", 6}, {"PennationAngle", 7},
                                              {"TendonForce", 8},     {"Moment_knee_angle_r", 9},
                                              {"FiberVelocity", 10}};
    for (const auto& [quantity, col] : files) {
        SCOPED_TRACE(quantity);
        const Sto s = readSto((dir_ / ("knee_" + quantity + ".sto")).string());
        EXPECT_EQ(s.name, "knee_" + quantity);
        EXPECT_EQ(s.header.at("version"), "1");
        EXPECT_EQ(s.header.at("nRows"), "4");
        EXPECT_EQ(s.header.at("nColumns"), "3");
        EXPECT_EQ(s.header.at("inDegrees"), "yes");
        // Only the knee varies, so it is the first column (OpenSim's time).
        EXPECT_EQ(s.labels, (std::vector<std::string>{"knee_angle_r", "vas_int_r", "semimem_r"}));
        ASSERT_EQ(s.rows.size(), 4u);
        for (size_t p = 0; p < 4; ++p) {
            EXPECT_EQ(s.rows[p][0], kKnee[p]);
            for (size_t m = 0; m < 2; ++m)
                expectPrinted(t.number(p * 2 + m, col), s.rows[p][1 + m], "pose " + std::to_string(p));
        }
    }
    const Sto c = readSto((dir_ / "knee_Coordinates.sto").string());
    EXPECT_EQ(c.labels, (std::vector<std::string>{"pose", "hip_flexion_r", "knee_angle_r"}));
    EXPECT_EQ(c.header.at("nColumns"), "3");
    ASSERT_EQ(c.rows.size(), 4u);
    for (size_t p = 0; p < 4; ++p) EXPECT_EQ(c.rows[p], (std::vector<double>{double(p), 30.0, kKnee[p]}));
}

TEST_F(StoWriterTest, GridOverTwoCoordinatesIsIndexedByPose) {
    Table t;
    t.addNumberColumn("pose");
    t.addNumberColumn("hip_flexion_r");
    t.addNumberColumn("knee_angle_r");
    t.addTextColumn("muscle");
    t.addNumberColumn("mt_length");
    const double hip[] = {0, 0, 45, 45}, knee[] = {-90, 0, -90, 0};
    t.appendRows(4);
    for (size_t p = 0; p < 4; ++p) {
        t.set(p, 0, double(p));
        t.set(p, 1, hip[p]);
        t.set(p, 2, knee[p]);
        t.set(p, 3, std::string("semimem_r"));
        t.set(p, 4, 0.3 + 0.01 * p);
    }
    writer().write(t, (dir_ / "grid.STO").string());
    EXPECT_EQ(filesIn(dir_), (std::set<std::string>{"grid_Length.sto", "grid_Coordinates.sto"}));
    const Sto s = readSto((dir_ / "grid_Length.sto").string());
    EXPECT_EQ(s.labels, (std::vector<std::string>{"pose", "semimem_r"}));
    ASSERT_EQ(s.rows.size(), 4u);
    for (size_t p = 0; p < 4; ++p) {
        EXPECT_EQ(s.rows[p][0], double(p));
        expectPrinted(0.3 + 0.01 * p, s.rows[p][1], "pose " + std::to_string(p));
    }
    const Sto c = readSto((dir_ / "grid_Coordinates.sto").string());
    for (size_t p = 0; p < 4; ++p) EXPECT_EQ(c.rows[p], (std::vector<double>{double(p), hip[p], knee[p]}));
}

TEST_F(StoWriterTest, MissingFolderLeavesNothing) {
    const std::string path = (dir_ / "no_such_folder" / "knee.sto").string();
    try {
        writer().write(kneeSweep(), path);
        FAIL() << "expected a throw";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
    EXPECT_TRUE(filesIn(dir_).empty());
}

TEST_F(StoWriterTest, FailedRenameUndoesTheOthers) {
    // An old Length file to be kept, and a folder where TendonForce must go, so
    // that renaming fails after some files are already in place.
    { std::ofstream((dir_ / "knee_Length.sto").string()) << "old\n"; }
    fs::create_directory(dir_ / "knee_TendonForce.sto");
    EXPECT_THROW(writer().write(kneeSweep(), (dir_ / "knee.sto").string()), std::runtime_error);
    EXPECT_EQ(filesIn(dir_), (std::set<std::string>{"knee_Length.sto", "knee_TendonForce.sto"}));
    std::ifstream in((dir_ / "knee_Length.sto").string());
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "old");
}

TEST_F(StoWriterTest, DuplicateRowsAreRefused) {
    Table t;
    t.addNumberColumn("pose");
    t.addNumberColumn("knee_angle_r");
    t.addTextColumn("muscle");
    t.addNumberColumn("mt_length");
    t.appendRows(2);
    t.set(0, 2, std::string("semimem_r"));
    t.set(1, 2, std::string("semimem_r"));
    try {
        writer().write(t, (dir_ / "dup.sto").string());
        FAIL() << "expected a throw";
    } catch (const PluginError& e) {
        EXPECT_NE(std::string(e.what()).find("muscle 'semimem_r'"), std::string::npos) << e.what();
    }
    EXPECT_TRUE(filesIn(dir_).empty());
}

TEST_F(StoWriterTest, TableWithoutMusclesIsWrittenAsItIs) {
    Table t;
    t.addNumberColumn("time");
    t.addNumberColumn("knee_angle_r");
    t.appendRows(3);
    for (size_t r = 0; r < 3; ++r) {
        t.set(r, 0, 0.1 * r);
        t.set(r, 1, -10.0 * r);
    }
    writer().write(t, (dir_ / "motion.sto").string());
    EXPECT_EQ(filesIn(dir_), (std::set<std::string>{"motion.sto"}));
    const Sto s = readSto((dir_ / "motion.sto").string());
    EXPECT_EQ(s.name, "motion");
    EXPECT_EQ(s.header.at("nRows"), "3");
    EXPECT_EQ(s.header.at("nColumns"), "2");
    EXPECT_EQ(s.labels, (std::vector<std::string>{"time", "knee_angle_r"}));
    EXPECT_EQ(s.rows[2], (std::vector<double>{0.2, -20.0}));
}

}  // namespace
}  // namespace sinew
