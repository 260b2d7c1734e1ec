// The plot plugin: gnuplot draws .svg and .png files with one curve per muscle,
// a total, labels and a legend; bad requests and gnuplot failures throw with a
// message naming the file and leave nothing behind. Skipped without gnuplot.
//
// The pictures are kept in plot_writer_test_output/ under the test's working
// folder (build/tests/plugins), for people to look at.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "plugin/registry.h"
#include "support/plugins.h"
#include "table/table.h"

namespace sinew {
namespace {

namespace fs = std::filesystem;

bool gnuplotInstalled() {
    const char* path = std::getenv("PATH");
    std::istringstream dirs(path ? path : "");
    std::string d;
    while (std::getline(dirs, d, ':'))
        if (!d.empty() && ::access((d + "/gnuplot").c_str(), X_OK) == 0) return true;
    return false;
}

std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Knee moments of `names.size()` made-up muscles over a knee sweep, in the long
// format of `sinew sweep` (pose, knee_angle_r, muscle, moment:knee_angle_r).
Table kneeMoments(const std::vector<std::string>& names) {
    Table t;
    t.addNumberColumn("pose");
    t.addNumberColumn("knee_angle_r");
    t.addTextColumn("muscle");
    t.addNumberColumn("moment:knee_angle_r");
    const int n = 25;
    t.appendRows(n * names.size());
    for (int p = 0; p < n; ++p)
        for (size_t m = 0; m < names.size(); ++m) {
            const size_t r = p * names.size() + m;
            const double knee = -120.0 + 5.0 * p;
            const double sign = m % 3 == 0 ? -1.0 : 1.0;  // flexors and extensors
            t.set(r, 0, double(p));
            t.set(r, 1, knee);
            t.set(r, 2, names[m]);
            t.set(r, 3, sign * (10.0 + 4.0 * m) * std::sin((knee + 130.0 - 6.0 * m) * M_PI / 180.0));
        }
    return t;
}

PlotRequest momentRequest() {
    PlotRequest r;
    r.title = "Knee moments at full activation (hip_flexion_r = 30 deg)";
    r.xColumn = "knee_angle_r";
    r.yColumn = "moment:knee_angle_r";
    r.seriesColumn = "muscle";
    r.xLabel = "knee_angle_r (deg)";
    r.yLabel = "moment about knee_angle_r (N m)";
    r.total = true;
    r.totalLabel = "sum_of_muscles";
    return r;
}

class PlotWriterTest : public ::testing::Test {
protected:
    void SetUp() override {
        if (!gnuplotInstalled()) GTEST_SKIP() << "gnuplot is not installed (Debian: apt-get install gnuplot-nox)";
        test::loadBuildPlugins();
        out_ = fs::current_path() / "plot_writer_test_output" /
               ::testing::UnitTest::GetInstance()->current_test_info()->name();
        fs::remove_all(out_);
        fs::create_directories(out_);
    }
    void TearDown() override { ::unsetenv("SINEW_GNUPLOT"); }

    void plot(const Table& t, const PlotRequest& r, const fs::path& p) {
        PluginRegistry::instance().plotterFor(p.string()).plot(t, r, p.string());
    }
    std::vector<std::string> files() {
        std::vector<std::string> names;
        for (const auto& e : fs::directory_iterator(out_)) names.push_back(e.path().filename().string());
        return names;
    }
    // Expects plot() to throw a message holding the path and `words`, and leave no file.
    void expectFailure(const Table& t, const PlotRequest& r, const std::string& name, const std::string& words) {
        const fs::path p = out_ / name;
        try {
            plot(t, r, p);
            ADD_FAILURE() << "expected a throw";
        } catch (const std::runtime_error& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(p.string()), std::string::npos) << m;
            EXPECT_NE(m.find(words), std::string::npos) << m;
        }
        EXPECT_TRUE(files().empty());
    }

    fs::path out_;
};

const std::vector<std::string> kTwo = {"vas_int_r", "semimem_r"};

TEST_F(PlotWriterTest, SvgHasLegendAndLabelsWithUnderscores) {
    plot(kneeMoments(kTwo), momentRequest(), out_ / "knee.svg");
    EXPECT_EQ(files(), std::vector<std::string>{"knee.svg"});  // no temporary left
    const std::string svg = slurp(out_ / "knee.svg");
    ASSERT_FALSE(svg.empty());
    const size_t open = svg.find("<svg");
    ASSERT_NE(open, std::string::npos);
    const std::string element = svg.substr(open, svg.find('>', open) - open);
    EXPECT_NE(element.find("width=\"900\" height=\"600\""), std::string::npos) << element;
    // Whole names, so underscores were not taken as subscripts (which splits the text).
    for (const char* s : {"vas_int_r", "semimem_r", "sum_of_muscles", "knee_angle_r (deg)",
                          "moment about knee_angle_r (N m)", "Knee moments at full activation (hip_flexion_r = 30 deg)"})
        EXPECT_NE(svg.find(s), std::string::npos) << s;
}

TEST_F(PlotWriterTest, PngOf15MusclesIs900By600) {
    std::vector<std::string> names;
    for (const char* m : {"semimem_r", "semiten_r", "bifemlh_r", "bifemsh_r", "sar_r", "tfl_r", "grac_r", "rect_fem_r",
                          "vas_med_r", "vas_int_r", "vas_lat_r", "med_gas_r", "lat_gas_r", "pat_lig_r", "plantaris_r"})
        names.push_back(m);
    plot(kneeMoments(names), momentRequest(), out_ / "knee15.png");
    EXPECT_EQ(files(), std::vector<std::string>{"knee15.png"});
    const std::string png = slurp(out_ / "knee15.png");
    ASSERT_GT(png.size(), 24u);
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    auto be32 = [&](size_t at) {
        return (unsigned(uint8_t(png[at])) << 24) | (unsigned(uint8_t(png[at + 1])) << 16) |
               (unsigned(uint8_t(png[at + 2])) << 8) | unsigned(uint8_t(png[at + 3]));
    };
    EXPECT_EQ(be32(16), 900u);  // IHDR width
    EXPECT_EQ(be32(20), 600u);  // IHDR height
}

TEST_F(PlotWriterTest, PngOfTwoMuscles) {
    plot(kneeMoments(kTwo), momentRequest(), out_ / "knee.png");
    EXPECT_GT(fs::file_size(out_ / "knee.png"), 1000u);
}

TEST_F(PlotWriterTest, SingleCurveWithoutSeries) {
    PlotRequest r = momentRequest();
    r.seriesColumn = "";
    r.total = false;
    plot(kneeMoments({"rect_fem_r"}), r, out_ / "one.svg");
    EXPECT_NE(slurp(out_ / "one.svg").find("moment:knee_angle_r"), std::string::npos);  // the curve's name
}

TEST_F(PlotWriterTest, UnknownColumnThrows) {
    PlotRequest r = momentRequest();
    r.yColumn = "moment:ankle_angle_r";
    expectFailure(kneeMoments(kTwo), r, "bad.svg", "no column 'moment:ankle_angle_r'");
    r = momentRequest();
    r.seriesColumn = "muscles";
    expectFailure(kneeMoments(kTwo), r, "bad.png", "no series column 'muscles'");
}

TEST_F(PlotWriterTest, TextColumnAsYThrows) {
    PlotRequest r = momentRequest();
    r.yColumn = "muscle";
    expectFailure(kneeMoments(kTwo), r, "bad.svg", "'muscle' holds text");
}

TEST_F(PlotWriterTest, MissingGnuplotThrows) {
    ::setenv("SINEW_GNUPLOT", "/no/such/gnuplot", 1);
    expectFailure(kneeMoments(kTwo), momentRequest(), "knee.svg", "cannot run /no/such/gnuplot");
}

TEST_F(PlotWriterTest, GnuplotFailureThrows) {
    ::setenv("SINEW_GNUPLOT", "false", 1);
    expectFailure(kneeMoments(kTwo), momentRequest(), "knee.png", "exited with status 1");
}

TEST_F(PlotWriterTest, MissingFolderThrowsWithGnuplotsMessage) {
    const fs::path p = out_ / "no_such_folder" / "knee.svg";
    try {
        plot(kneeMoments(kTwo), momentRequest(), p);
        FAIL() << "expected a throw";
    } catch (const PluginError& e) {
        EXPECT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
    EXPECT_TRUE(files().empty());
}

// One row per muscle, as `sinew sensitivity` writes it: 43 made-up results of
// both signs, a NaN, and some peaks flagged as sitting at the range's end.
Table sensitivityRows(size_t n) {
    Table t;
    t.addTextColumn("muscle");
    t.addNumberColumn("delta_theta0");
    t.addNumberColumn("force_change_percent");
    t.addNumberColumn("at_range_end");
    t.appendRows(n);
    for (size_t r = 0; r < n; ++r) {
        t.set(r, 0, "muscle_number_" + std::to_string(r) + "_r");
        t.set(r, 1, r == 7 ? NAN : (r % 4 == 0 ? -1.0 : 1.0) * (0.5 + 0.4 * double(r)));
        t.set(r, 2, -0.3 * double(r % 9) - 0.05);
        t.set(r, 3, r % 10 == 3 ? 1.0 : 0.0);
    }
    return t;
}

PlotRequest barRequest() {
    PlotRequest r;
    r.title = "delp1990: tendon_slack_length +5%";
    r.bars = true;
    r.categoryColumn = "muscle";
    r.barPanels = {{"delta_theta0", "shift of the angle of peak force (deg)"},
                   {"force_change_percent", "change of force at the old angle (%)"}};
    r.flagColumn = "at_range_end";
    r.flagLabel = "peak at the end of the range";
    return r;
}

TEST_F(PlotWriterTest, BarChartsLabelEveryMuscle) {
    const Table t = sensitivityRows(43);
    plot(t, barRequest(), out_ / "bars.svg");
    EXPECT_EQ(files(), std::vector<std::string>{"bars.svg"});
    const std::string svg = slurp(out_ / "bars.svg");
    for (size_t r = 0; r < t.numRows(); ++r) {
        // Every label, the NaN row's too, and twice: below each panel.
        const std::string name = t.text(r, 0) + "<";
        const size_t first = svg.find(name);
        ASSERT_NE(first, std::string::npos) << name;
        EXPECT_NE(svg.find(name, first + 1), std::string::npos) << name;
    }
    for (const char* s : {"shift of the angle of peak force (deg)", "change of force at the old angle (%)",
                          "peak at the end of the range", "delp1990: tendon_slack_length +5%"})
        EXPECT_NE(svg.find(s), std::string::npos) << s;
    // Wider than a line plot: 22 px per bar.
    const size_t open = svg.find("<svg");
    const std::string element = svg.substr(open, svg.find('>', open) - open);
    EXPECT_NE(element.find("width=\"1146\""), std::string::npos) << element;

    plot(t, barRequest(), out_ / "bars.png");  // for people to look at
    EXPECT_GT(fs::file_size(out_ / "bars.png"), 1000u);
}

TEST_F(PlotWriterTest, SingleBarPanelWithoutFlags) {
    PlotRequest r = barRequest();
    r.barPanels.clear();
    r.yColumn = "delta_theta0";
    r.yLabel = "delta theta0 (deg)";
    r.flagColumn.clear();
    plot(sensitivityRows(5), r, out_ / "one.svg");
    const std::string svg = slurp(out_ / "one.svg");
    EXPECT_NE(svg.find("delta theta0 (deg)"), std::string::npos);
    EXPECT_EQ(svg.find("peak at the end of the range"), std::string::npos);  // no legend without flags
}

TEST_F(PlotWriterTest, BadBarRequestsThrow) {
    PlotRequest r = barRequest();
    r.categoryColumn = "delta_theta0";
    expectFailure(sensitivityRows(5), r, "bad.svg", "'delta_theta0' holds numbers, not text");
    r = barRequest();
    r.barPanels[1].column = "moment";
    expectFailure(sensitivityRows(5), r, "bad.png", "no column 'moment'");
    r = barRequest();
    r.flagColumn = "muscle";
    expectFailure(sensitivityRows(5), r, "bad.svg", "'muscle' holds text, not numbers");
    expectFailure(sensitivityRows(0), barRequest(), "bad.svg", "no rows");
}

}  // namespace
}  // namespace sinew
