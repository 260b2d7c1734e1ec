// `sinew sensitivity` as a user runs it: the documented columns, the summary,
// the bar-chart plot, exit codes and messages for bad input, and no file
// written on error.
#include <gtest/gtest.h>

#include "support/command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using sinew::test::CommandResult;
using sinew::test::exists;
using sinew::test::sinew;
using sinew::test::slurp;
using sinew::test::tempDir;

std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> cells;
    std::istringstream in(line);
    std::string c;
    while (std::getline(in, c, ',')) cells.push_back(c);
    return cells;
}

const char* const kHeader =
    "muscle,coordinate,theta0,theta0_after,delta_theta0,force_change_percent,tendon_slack_to_moment_arm,"
    "fiber_to_moment_arm,tendon_to_fiber,at_range_end";

TEST(SensitivityCli, WritesTheDocumentedColumns) {
    const std::string out = tempDir() + "/s.csv";
    const CommandResult r =
        sinew("sensitivity delp1990 --parameter tendon_slack_length --change 5% --muscles soleus_r,vas_int_r --out " + out);
    ASSERT_EQ(r.code, 0) << r.output;
    std::istringstream csv(slurp(out));
    std::string line;
    std::getline(csv, line);
    EXPECT_EQ(line, kHeader);
    std::vector<std::vector<std::string>> rows;
    while (std::getline(csv, line)) rows.push_back(split(line));
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0][0], "vas_int_r");  // model order
    EXPECT_EQ(rows[0][1], "knee_angle_r");
    EXPECT_EQ(rows[1][0], "soleus_r");
    EXPECT_EQ(rows[1][1], "ankle_angle_r");
    for (const auto& row : rows) {
        ASSERT_EQ(row.size(), 10u);
        EXPECT_LT(std::stod(row[5]), 0.0) << row[0];  // a decrease at the old peak
        const double theta0 = std::stod(row[2]), after = std::stod(row[3]), delta = std::stod(row[4]);
        EXPECT_NEAR(after - theta0, delta, 1e-6);
        EXPECT_TRUE(row[9] == "0" || row[9] == "1") << row[9];
    }
    EXPECT_NE(r.output.find("wrote 2 rows (one per muscle) to " + out), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("largest shifts"), std::string::npos) << r.output;
}

TEST(SensitivityCli, NegativeChangeCoordinateSetAndWideRange) {
    const std::string dir = tempDir();
    const CommandResult r = sinew("sensitivity delp1990 --parameter optimal_fiber_length --change -5% "
                                  "--muscles semimem_r --coordinate knee_angle_r --set hip_flexion_r=30 "
                                  "--range -150:30 --out " + dir + "/s.csv");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("warning: --range -150:30 deg reaches past the range of knee_angle_r"), std::string::npos)
        << r.output;
    std::istringstream csv(slurp(dir + "/s.csv"));
    std::string line;
    std::getline(csv, line);
    std::getline(csv, line);
    EXPECT_EQ(line.rfind("semimem_r,knee_angle_r,", 0), 0u) << line;
}

TEST(SensitivityCli, PlotsBarCharts) {
    if (std::system("command -v gnuplot > /dev/null 2>&1") != 0)
        GTEST_SKIP() << "gnuplot is not installed";
    const std::string dir = tempDir();
    const CommandResult r = sinew("sensitivity delp1990 --parameter tendon_slack_length --change 5% "
                                  "--muscles group:plantarflexors --out " + dir + "/s.csv --plot " + dir + "/s.svg");
    ASSERT_EQ(r.code, 0) << r.output;
    const std::string svg = slurp(dir + "/s.svg");
    EXPECT_NE(svg.find("soleus_r"), std::string::npos);
    EXPECT_NE(svg.find("shift of the angle of peak active force (deg)"), std::string::npos);
}

TEST(SensitivityCli, BadInputExitsOneAndWritesNothing) {
    const std::string dir = tempDir();
    const std::string out = dir + "/s.csv";
    struct Case {
        std::string args, message;
    };
    const std::vector<Case> cases = {
        {"--parameter pennation_angle --change 5%", "unknown sensitivity parameter 'pennation_angle'"},
        {"--parameter tendon_slack_length --change 5", "--change '5': a plain number is a fraction"},
        {"--parameter tendon_slack_length --change five%", "--change 'five%': not a number"},
        {"--parameter tendon_slack_length --change -100%", "leaves no muscle"},
        {"--parameter tendon_slack_length --change 5% --muscles no_such_r", "no_such_r"},
        {"--parameter tendon_slack_length --change 5% --coordinate no_such_angle", "no_such_angle"},
        {"--parameter tendon_slack_length --change 5% --muscles soleus_r --coordinate hip_flexion_r",
         "does not span coordinate 'hip_flexion_r'"},
        {"--parameter tendon_slack_length --change 5% --range 30:10", "--range '30:10'"},
        {"--parameter tendon_slack_length --change 5% --set knee_angle_r=50", "knee_angle_r"},
    };
    for (const auto& c : cases) {
        const CommandResult r = sinew("sensitivity delp1990 " + c.args + " --out " + out);
        EXPECT_EQ(r.code, 1) << c.args << "\n" << r.output;
        EXPECT_NE(r.output.find("error: "), std::string::npos) << r.output;
        EXPECT_NE(r.output.find(c.message), std::string::npos) << c.args << "\n" << r.output;
        EXPECT_FALSE(exists(out)) << c.args;
    }
}

TEST(SensitivityCli, UsageErrorsExitTwo) {
    const std::string out = tempDir() + "/s.csv";
    EXPECT_EQ(sinew("sensitivity delp1990 --change 5% --out " + out).code, 2);  // no --parameter
    EXPECT_EQ(sinew("sensitivity delp1990 --parameter tendon_slack_length --out " + out).code, 2);  // no --change
    EXPECT_EQ(sinew("sensitivity delp1990 --parameter tendon_slack_length --change 5%").code, 2);  // no --out
    EXPECT_FALSE(exists(out));
    const CommandResult help = sinew("sensitivity --help");
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.output.find("sinew sensitivity delp1990 --parameter tendon_slack_length --change 5%"),
              std::string::npos)
        << help.output;
}

}  // namespace
