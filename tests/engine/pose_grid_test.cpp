// Pose grids from command-line specs: units, order, and refusal of bad input.
#include <gtest/gtest.h>

#include <cmath>

#include "analysis/pose_grid.h"
#include "pose_grid_args.h"
#include "model/model.h"
#include "spec/model_error.h"
#include "test_models.h"

namespace sinew::test {
namespace {

std::string errorOf(const Model& m, std::vector<std::string> vary, std::vector<std::string> set = {}) {
    try {
        makePoseGrid(m, vary, set);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

TEST(PoseGrid, DegreesInAndCartesianOrderFirstAxisSlowest) {
    Model m(coupledKneeModel());
    const PoseGrid g = makePoseGrid(m, {"knee_angle=-90:0:30", "hip_flexion=0,45"}, {"ankle_angle=10"});
    ASSERT_EQ(g.size(), 8u);
    std::vector<double> q;
    g.pose(0, q);
    EXPECT_DOUBLE_EQ(q[m.coordinateIndex("knee_angle")], -M_PI / 2);
    EXPECT_DOUBLE_EQ(q[m.coordinateIndex("ankle_angle")], 10 * M_PI / 180);
    g.pose(1, q);
    EXPECT_DOUBLE_EQ(q[m.coordinateIndex("hip_flexion")], M_PI / 4);
    EXPECT_DOUBLE_EQ(q[m.coordinateIndex("knee_angle")], -M_PI / 2);
    g.pose(7, q);
    EXPECT_NEAR(q[m.coordinateIndex("knee_angle")], 0.0, 1e-15);
}

TEST(PoseGrid, RangeIncludesItsEnd) {
    EXPECT_EQ(rangeValues(-120, 0, 5).size(), 25u);
    EXPECT_EQ(rangeValues(0, 1, 0.1).size(), 11u);
    EXPECT_EQ(rangeValues(0, -1, -0.25).size(), 5u);
    EXPECT_THROW(rangeValues(0, 1, 0), std::invalid_argument);
    EXPECT_THROW(rangeValues(0, 1, -0.1), std::invalid_argument);
}

TEST(PoseGrid, RefusesBadInputWithReasons) {
    Model m(coupledKneeModel());
    EXPECT_NE(errorOf(m, {"knee_angel=0:10:1"}).find("coordinate 'knee_angel': no such independent coordinate"),
              std::string::npos);
    EXPECT_NE(errorOf(m, {"pat_tx=0:1:1"}).find("dependent (coupled)"), std::string::npos);
    EXPECT_NE(errorOf(m, {"knee_angle=-130:0:10"}).find("unreachable pose: -130 deg is outside the range"),
              std::string::npos);
    EXPECT_NE(errorOf(m, {"knee_angle"}).find("expected COORD=FROM:TO:STEP"), std::string::npos);
    EXPECT_NE(errorOf(m, {"knee_angle=0:x:1"}).find("'x' is not a finite number"), std::string::npos);
    EXPECT_NE(errorOf(m, {"knee_angle=-10:0:-1"}).find("STEP must be non-zero"), std::string::npos);
    EXPECT_NE(errorOf(m, {}, {"hip_flexion=nan"}).find("not a finite number"), std::string::npos);
    EXPECT_NE(errorOf(m, {"knee_angle=-10:0:5", "knee_angle=-10:0:5"}).find("varied twice"), std::string::npos);
}

TEST(PoseGrid, MuscleSelection) {
    ModelSpec s = coupledKneeModel();
    s.groups.push_back({"knee", {"quad", "ham"}, {}});
    Model m(s);
    EXPECT_EQ(m.selectMuscles("all").size(), 4u);
    EXPECT_EQ(m.selectMuscles("calf,group:knee,quad"), (std::vector<int>{0, 1, 3}));
    EXPECT_THROW(m.selectMuscles("quadd"), ModelError);
    EXPECT_THROW(m.selectMuscles("group:hip"), ModelError);
}

}  // namespace
}  // namespace sinew::test
