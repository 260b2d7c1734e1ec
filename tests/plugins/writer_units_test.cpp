// The writers show a table's SI numbers in display units: a column stored in
// radians is written in degrees, as q * (180/pi), so that a sweep table in SI
// gives byte for byte the files its degree-holding predecessor gave (the csv,
// sto and plot plugins); every other column is written as it is stored.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include "plugin/registry.h"
#include "support/plugins.h"
#include "table/table.h"

namespace sinew {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

bool gnuplotInstalled() {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "");
    std::string d;
    while (std::getline(dirs, d, ':'))
        if (!d.empty() && ::access((d + "/gnuplot").c_str(), X_OK) == 0) return true;
    return false;
}

// A knee sweep of two muscles in the sweep's long layout; `si` stores the
// coordinates in radians (unit "rad"), else in degrees as the sweeps once did
// (q * (180/pi), no unit). Degrees that are not exact in radians on purpose.
Table kneeSweep(bool si) {
    const double knee[] = {-120.0, -118.125, -61.875, -1.875, 0.0};
    const double hip = 37.3;
    Table t;
    t.addNumberColumn("pose");
    t.addNumberColumn("hip_flexion_r", si ? "rad" : "");
    t.addNumberColumn("knee_angle_r", si ? "rad" : "");
    t.addTextColumn("muscle");
    t.addNumberColumn("mt_length", "m");
    t.addNumberColumn("moment:knee_angle_r", "N m");
    t.addNumberColumn("pennation_angle", "deg");
    t.appendRows(10);
    for (size_t p = 0; p < 5; ++p)
        for (size_t m = 0; m < 2; ++m) {
            const size_t r = 2 * p + m;
            const double q[2] = {hip * (M_PI / 180.0), knee[p] * (M_PI / 180.0)};
            t.set(r, 0, double(p));
            for (size_t c = 0; c < 2; ++c) t.set(r, 1 + c, si ? q[c] : q[c] * (180.0 / M_PI));
            t.set(r, 3, std::string(m ? "semimem_r" : "vas_int_r"));
            t.set(r, 4, 0.3 + 0.001 * r);
            t.set(r, 5, (m ? -1.0 : 1.0) * (10.0 + p));
            t.set(r, 6, 5.0 + 0.5 * r);
        }
    return t;
}

class WriterUnitsTest : public ::testing::Test {
protected:
    void SetUp() override {
        test::loadBuildPlugins();
        std::string pattern = (fs::temp_directory_path() / "sinew_units_XXXXXX").string();
        ASSERT_NE(::mkdtemp(pattern.data()), nullptr);
        dir_ = pattern;
        fs::create_directory(dir_ / "si");
        fs::create_directory(dir_ / "deg");
    }
    void TearDown() override { fs::remove_all(dir_); }
    fs::path dir_;
};

TEST_F(WriterUnitsTest, CsvShowsRadiansInDegreesBitForBit) {
    const auto& csv = PluginRegistry::instance().writerFor("x.csv");
    csv.write(kneeSweep(true), (dir_ / "si" / "knee.csv").string());
    csv.write(kneeSweep(false), (dir_ / "deg" / "knee.csv").string());
    const std::string si = slurp(dir_ / "si" / "knee.csv");
    EXPECT_EQ(si, slurp(dir_ / "deg" / "knee.csv"));
    EXPECT_NE(si.find("\n0,37.3,-120,vas_int_r,"), std::string::npos) << si;  // degrees, not radians
}

TEST_F(WriterUnitsTest, StoShowsRadiansInDegreesBitForBit) {
    const auto& sto = PluginRegistry::instance().writerFor("x.sto");
    sto.write(kneeSweep(true), (dir_ / "si" / "knee.sto").string());
    sto.write(kneeSweep(false), (dir_ / "deg" / "knee.sto").string());
    std::set<std::string> names;
    for (const auto& e : fs::directory_iterator(dir_ / "deg")) names.insert(e.path().filename().string());
    EXPECT_EQ(names, (std::set<std::string>{"knee_Coordinates.sto", "knee_Length.sto", "knee_Moment_knee_angle_r.sto",
                                            "knee_PennationAngle.sto"}));
    for (const auto& name : names) EXPECT_EQ(slurp(dir_ / "si" / name), slurp(dir_ / "deg" / name)) << name;
    // The knee is the first column (OpenSim's time), in degrees.
    EXPECT_NE(slurp(dir_ / "si" / "knee_Length.sto").find("\n-120\t0.3\t0.301\n"), std::string::npos);
}

TEST_F(WriterUnitsTest, PlotShowsRadiansInDegrees) {
    if (!gnuplotInstalled()) GTEST_SKIP() << "gnuplot is not installed (Debian: apt-get install gnuplot-nox)";
    PlotRequest r;
    r.xColumn = "knee_angle_r";
    r.yColumn = "moment:knee_angle_r";
    r.seriesColumn = "muscle";
    r.xLabel = "knee_angle_r (deg)";
    r.total = true;
    const auto& plot = PluginRegistry::instance().plotterFor("x.svg");
    plot.plot(kneeSweep(true), r, (dir_ / "si" / "knee.svg").string());
    plot.plot(kneeSweep(false), r, (dir_ / "deg" / "knee.svg").string());
    const std::string si = slurp(dir_ / "si" / "knee.svg");
    ASSERT_FALSE(si.empty());
    EXPECT_EQ(si, slurp(dir_ / "deg" / "knee.svg"));
}

}  // namespace
}  // namespace sinew
