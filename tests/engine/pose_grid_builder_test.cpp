// PoseGridBuilder, the typed grid of the engine (SI): values, order and the
// checks every caller gets (server, benchmarks, the command line's grammar).
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <stdexcept>

#include "analysis/pose_grid.h"
#include "model/model.h"
#include "pose_grid_args.h"
#include "spec/model_error.h"
#include "test_models.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string modelErrorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

TEST(PoseGridBuilder, SetValuesAndAxesInSI) {
    Model m(coupledKneeModel());
    const int knee = m.coordinateIndex("knee_angle"), hip = m.coordinateIndex("hip_flexion"),
              ankle = m.coordinateIndex("ankle_angle");
    const PoseGrid g = PoseGridBuilder(m)
                           .set(ankle, 0.2)
                           .varyRange(knee, -1.5, 0.0, 0.5)
                           .vary(hip, {0.0, 0.25})
                           .build();
    ASSERT_EQ(g.size(), 8u);
    ASSERT_EQ(g.axes.size(), 2u);
    EXPECT_EQ(g.axes[0].values, (std::vector<double>{-1.5, -1.0, -0.5, 0.0}));
    std::vector<double> q;
    g.pose(0, q);
    EXPECT_EQ(q[ankle], 0.2);
    EXPECT_EQ(q[knee], -1.5);
    EXPECT_EQ(q[hip], 0.0);
    g.pose(1, q);  // the last axis changes fastest
    EXPECT_EQ(q[knee], -1.5);
    EXPECT_EQ(q[hip], 0.25);
    g.pose(7, q);
    EXPECT_EQ(q[knee], 0.0);
    EXPECT_EQ(q[hip], 0.25);
    EXPECT_EQ(q[m.coordinateIndex("hip_rotation")], m.defaultPose()[m.coordinateIndex("hip_rotation")]);
}

TEST(PoseGridBuilder, EvenlySpacedIncludesBothEnds) {
    Model m(coupledKneeModel());
    const auto& c = m.coordinates()[m.coordinateIndex("knee_angle")];
    const PoseGrid g = PoseGridBuilder(m).varyEvenly(m.coordinateIndex("knee_angle"), c.rangeMin, c.rangeMax, 5).build();
    ASSERT_EQ(g.axes[0].values.size(), 5u);
    EXPECT_EQ(g.axes[0].values.front(), c.rangeMin);
    // from + (to - from) i / (count - 1): the last value is `to` within rounding.
    EXPECT_EQ(g.axes[0].values.back(), c.rangeMin + (c.rangeMax - c.rangeMin) * 4 / 4);
    EXPECT_NEAR(g.axes[0].values.back(), c.rangeMax, 1e-15);
    EXPECT_EQ(g.axes[0].values[2], c.rangeMin + (c.rangeMax - c.rangeMin) * 2 / 4);
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).varyEvenly(0, 0.0, 1.0, 1); }).find("count of at least 2, got 1"),
              std::string::npos);
}

// The command line's grammar in degrees ends in the builder: its grid is the
// typed grid of each degree value converted on its own, bit for bit.
TEST(PoseGridBuilder, TheCommandLineGridIsTheTypedGridOfItsDegrees) {
    Model m(coupledKneeModel());
    const PoseGrid text = makePoseGrid(m, {"knee_angle=-120:0:1.875", "hip_flexion=0,45"}, {"ankle_angle=10"});
    std::vector<double> knee;
    for (double d : rangeValues(-120, 0, 1.875)) knee.push_back(d * kDeg);
    const PoseGrid typed = PoseGridBuilder(m)
                               .set(m.coordinateIndex("ankle_angle"), 10 * kDeg)
                               .vary(m.coordinateIndex("knee_angle"), knee)
                               .vary(m.coordinateIndex("hip_flexion"), {0.0, 45 * kDeg})
                               .build();
    EXPECT_EQ(text.base, typed.base);
    ASSERT_EQ(text.axes.size(), typed.axes.size());
    for (size_t a = 0; a < text.axes.size(); ++a) {
        EXPECT_EQ(text.axes[a].coordinate, typed.axes[a].coordinate);
        EXPECT_EQ(text.axes[a].values, typed.axes[a].values);
    }
}

TEST(PoseGridBuilder, RefusesBadArgumentsNamingTheCoordinate) {
    ModelSpec s = coupledKneeModel();
    for (auto& j : s.joints)
        for (auto& c : j.coordinates)
            if (c.name == "hip_rotation") c.locked = true;
    Model m(s);
    const int knee = m.coordinateIndex("knee_angle"), rot = m.coordinateIndex("hip_rotation");
    const int n = static_cast<int>(m.coordinates().size());
    try {
        PoseGridBuilder(m).set(n, 0.0);
        FAIL() << "expected a throw";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("coordinate index " + std::to_string(n) + " is not in [0, " +
                                             std::to_string(n) + ")"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_THROW(PoseGridBuilder(m).vary(-1, {0.0}), std::invalid_argument);
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).vary(rot, {0.0, 0.1}); })
                  .find("coordinate 'hip_rotation': is locked and cannot be varied"),
              std::string::npos);
    EXPECT_EQ(modelErrorOf([&] { PoseGridBuilder(m).set(rot, 0.1).build(); }), "")
        << "a locked coordinate may be held elsewhere";
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).vary(knee, {-1.0}).vary(knee, {-0.5}); })
                  .find("coordinate 'knee_angle': is varied twice"),
              std::string::npos);
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).vary(knee, {}); }).find("at least one value"), std::string::npos);
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).vary(knee, {-1.0, NAN}); }).find("coordinate 'knee_angle': value is not finite"),
              std::string::npos);
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).set(knee, INFINITY); }).find("value is not finite"), std::string::npos);
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).varyRange(knee, -1.0, 0.0, -0.1); })
                  .find("coordinate 'knee_angle': STEP must be non-zero"),
              std::string::npos);
}

TEST(PoseGridBuilder, BuildChecksSizeAndNamesTheFirstUnreachableValue) {
    Model m(coupledKneeModel());
    const int knee = m.coordinateIndex("knee_angle");  // range [-120, 10] deg
    // In order: 15 deg (the first beyond the range) is named, not 20.
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).vary(knee, {0.0, 15 * kDeg, 20 * kDeg}).build(); })
                  .find("coordinate 'knee_angle': unreachable pose: 15 deg is outside the range [-120, 10] deg"),
              std::string::npos);
    EXPECT_NE(modelErrorOf([&] { PoseGridBuilder(m).set(knee, -2.5).build(); }).find("unreachable pose"),
              std::string::npos);
    // 3 axes of 1001 values: 1.003e9 poses, refused before any pose is made.
    PoseGridBuilder big(m);
    for (const char* c : {"knee_angle", "hip_flexion", "ankle_angle"})
        big.varyEvenly(m.coordinateIndex(c), 0.0, 0.1, 1001);
    EXPECT_NE(modelErrorOf([&] { big.build(); }).find("the grid has 1.003e+09 poses; the limit is 100000000"),
              std::string::npos);
}

}  // namespace
}  // namespace sinew::test
