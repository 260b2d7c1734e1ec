// --out DIR "created if missing": with its missing parents too (mkdir -p), only
// once the run writes, and nothing left behind by a run refused before it starts.
#include <gtest/gtest.h>

#include <fstream>

#include "support/command.h"

namespace sinew::test {
namespace {

TEST(OutFolderCli, SimulateMakesTheOutputFolderWithItsMissingParents) {
    const std::string dir = tempDir();
    CommandResult r = sinew("simulate delp1990 --duration 0.01 --excite all=0.3 --out " + dir + "/a/b/run");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(exists(dir + "/a/b/run/states.sto")) << r.output;
    EXPECT_TRUE(exists(dir + "/a/b/run/muscles.sto")) << r.output;
    // Refused before it starts (an unknown muscle): no parent is made.
    r = sinew("simulate delp1990 --duration 0.01 --excite nosuch=0.3 --out " + dir + "/c/d/run");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_FALSE(exists(dir + "/c")) << r.output;
    // A file where a parent would go: said before the run, naming it.
    std::ofstream(dir + "/file") << "x";
    r = sinew("simulate delp1990 --duration 0.01 --out " + dir + "/file/e/run");
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("cannot create the output folder: '" + dir + "/file' is not a folder"), std::string::npos)
        << r.output;
}

TEST(OutFolderCli, AnalyzeMakesTheOutputFolderWithItsMissingParents) {
    const std::string dir = tempDir();
    std::ofstream(dir + "/walk.mot") << "inDegrees=yes\nendheader\ntime\tknee_angle_r\n0\t-10\n0.1\t-20\n";
    const CommandResult r = sinew("analyze delp1990 --motion " + dir + "/walk.mot --muscles soleus_r --out " + dir + "/a/b");
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(exists(dir + "/a/b/walk_MuscleAnalysis_Length.sto")) << r.output;
}

}  // namespace
}  // namespace sinew::test
