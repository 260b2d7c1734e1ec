// The peaks the commands print are findPeak's over the tables they write:
// sinew sweep prints each total's largest magnitude (first pose on ties) and
// its pose; sinew surgery prints the minimum and maximum of the pre- and
// post-operative total moments and where they are. Each expected line is
// rebuilt here from the written CSV, with the command's own format.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "support/command.h"

namespace sinew::test {
namespace {

struct Csv {
    std::vector<std::string> header;
    std::vector<std::vector<double>> rows;
    size_t column(const std::string& name) const {
        for (size_t c = 0; c < header.size(); ++c)
            if (header[c] == name) return c;
        ADD_FAILURE() << "no column " << name;
        return 0;
    }
};

Csv readCsv(const std::string& path) {
    std::istringstream in(slurp(path));
    std::string line;
    Csv csv;
    auto split = [](const std::string& l) {
        std::vector<std::string> cells;
        std::stringstream ss(l);
        std::string c;
        while (std::getline(ss, c, ',')) cells.push_back(c);
        return cells;
    };
    if (std::getline(in, line)) csv.header = split(line);
    while (std::getline(in, line)) {
        std::vector<double> row;
        for (const auto& c : split(line)) row.push_back(c.empty() ? std::nan("") : std::strtod(c.c_str(), nullptr));
        csv.rows.push_back(row);
    }
    return csv;
}

// The first row of the extreme: the rule written out independently of the engine.
size_t extremeRow(const Csv& csv, size_t col, int kind /* -1 min, 1 max, 0 |max| */) {
    size_t best = 0;
    for (size_t r = 1; r < csv.rows.size(); ++r) {
        const double v = csv.rows[r][col], b = csv.rows[best][col];
        if (kind == 0 ? std::abs(v) > std::abs(b) : kind * v > kind * b) best = r;
    }
    return best;
}

TEST(PeakCli, SweepPrintsTheLargestMagnitudeOfEachTotalAndItsPose) {
    const std::string dir = tempDir();
    const CommandResult r = sinew("sweep delp1990 --vary knee_angle_r=-120:0:5 --set hip_flexion_r=30 "
                                  "--muscles group:knee_extensors,semimem_r --threads 2 --out " + dir +
                                  "/m.csv --totals " + dir + "/t.csv");
    ASSERT_EQ(r.code, 0) << r.output;
    const Csv t = readCsv(dir + "/t.csv");
    ASSERT_EQ(t.rows.size(), 25u);
    int checked = 0;
    for (const char* name : {"moment:knee_angle_r", "active_moment:knee_angle_r", "passive_moment:knee_angle_r",
                             "moment:hip_flexion_r"}) {
        const size_t c = t.column(name), best = extremeRow(t, c, 0);
        ASSERT_NE(t.rows[best][c], 0.0) << name;
        char line[200];
        std::snprintf(line, sizeof line, "  %-36s %9.2f at knee_angle_r = %.4g deg\n", name, t.rows[best][c],
                      t.rows[best][t.column("knee_angle_r")]);
        EXPECT_NE(r.output.find(line), std::string::npos) << line << "\nin\n" << r.output;
        ++checked;
    }
    EXPECT_EQ(checked, 4);
    // A total that is zero at every pose (no selected muscle spans the ankle) has no peak line.
    EXPECT_EQ(r.output.find("moment:ankle_angle_r "), std::string::npos) << r.output;
}

TEST(PeakCli, SurgeryPrintsTheMinimumAndMaximumBeforeAndAfter) {
    const std::string dir = tempDir() + "/postop";
    const std::string plan = std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/achilles-lengthening-tp-transfer.yaml";
    const CommandResult r = sinew("surgery delp1990 " + plan + " --vary ankle_angle_r=-30:20:1 "
                                  "--muscles group:plantarflexors,group:dorsiflexors,tib_post_r --threads 2 --out " + dir);
    ASSERT_EQ(r.code, 0) << r.output;
    const Csv t = readCsv(dir + "/comparison.csv");
    ASSERT_EQ(t.rows.size(), 51u);
    const size_t x = t.column("ankle_angle_r");
    for (const char* kind : {"moment", "active_moment", "passive_moment"}) {
        const size_t a = t.column(std::string("pre_") + kind + ":ankle_angle_r");
        const size_t b = t.column(std::string("post_") + kind + ":ankle_angle_r");
        for (int sign : {-1, 1}) {
            const size_t pa = extremeRow(t, a, sign), pb = extremeRow(t, b, sign);
            const double va = t.rows[pa][a], vb = t.rows[pb][b], xa = t.rows[pa][x], xb = t.rows[pb][x];
            char line[240];
            std::snprintf(line, sizeof line, "  peak %s: %9.2f at %.2f deg -> %9.2f at %.2f deg (%+.2f N m, %+.2f deg)\n",
                          sign < 0 ? "negative" : "positive", va, xa, vb, xb, vb - va, xb - xa);
            const bool printed = sign * va > 0 || sign * vb > 0;
            EXPECT_EQ(r.output.find(line) != std::string::npos, printed) << kind << ": " << line << "\nin\n" << r.output;
        }
    }
}

}  // namespace
}  // namespace sinew::test
