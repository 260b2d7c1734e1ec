// A model with more independent coordinates and more followers than a 64-bit
// mask holds (example-robot-data's tiago_dual has more than 64): which
// coordinates move each body is a dynamic set (engine/model/index_set.h), so
// muscles past the 64th coordinate or follower get exact moment arms.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "model/index_set.h"
#include "model/model.h"
#include "support/moment_arm_check.h"

namespace sinew::test {
namespace {

constexpr int kLinks = 70;
constexpr double kDeg = M_PI / 180.0;

SegmentSpec link(const std::string& name) {
    SegmentSpec s;
    s.name = name;
    s.mass = 0.2;
    s.massCenter = {0, -0.025, 0};
    s.inertia = {1e-4, 2e-5, 1e-4, 0, 0, 0};
    return s;
}

// A pin of `coordinate` about `axis` 5 cm below the parent's origin: the
// coordinate is the joint's own (independent) or one coupled to another's.
JointSpec pin(const std::string& name, const std::string& parent, const std::string& child,
              const std::string& coordinate, Vec3d axis) {
    JointSpec j;
    j.name = name;
    j.parent = parent;
    j.child = child;
    j.frameInParent.translation = {0, parent == "ground" ? 0.0 : -0.05, 0};
    CoordinateSpec c;
    c.name = coordinate;
    c.rangeMin = -30 * kDeg;
    c.rangeMax = 30 * kDeg;
    j.coordinates = {c};
    const Vec3d others[2] = {{axis[1], axis[2], axis[0]}, {axis[2], axis[0], axis[1]}};
    j.transform[0] = {axis, coordinate, FunctionSpec::identity(), {}};
    j.transform[1] = {others[0], "", FunctionSpec::constant(0), {}};
    j.transform[2] = {others[1], "", FunctionSpec::constant(0), {}};
    j.transform[3] = {{1, 0, 0}, "", FunctionSpec::constant(0), {}};
    j.transform[4] = {{0, 1, 0}, "", FunctionSpec::constant(0), {}};
    j.transform[5] = {{0, 0, 1}, "", FunctionSpec::constant(0), {}};
    return j;
}

MuscleSpec muscle(const std::string& name, std::vector<std::pair<std::string, Vec3d>> points) {
    MuscleSpec m;
    m.name = name;
    m.parameters = {{"max_isometric_force", 100}, {"optimal_fiber_length", 0.1}, {"tendon_slack_length", 0.2}};
    for (size_t i = 0; i < points.size(); ++i) {
        PathPointSpec p;
        p.name = "p" + std::to_string(i);
        p.segment = points[i].first;
        p.location = points[i].second;
        m.path.push_back(p);
    }
    return m;
}

// Two chains of kLinks pins with alternating z and x axes: link_i on q_i
// (independent), and beside it follower_i on f_i = 0.5 q_i + 0.1 (a coupled
// joint with mass: a follower mobilizer).
ModelSpec longChains() {
    ModelSpec s;
    s.name = "long_chains";
    for (int i = 0; i < kLinks; ++i) {
        const std::string n = std::to_string(i);
        const Vec3d axis = i % 2 ? Vec3d{1, 0, 0} : Vec3d{0, 0, 1};
        s.segments.push_back(link("link_" + n));
        s.segments.push_back(link("follower_" + n));
        s.joints.push_back(pin("joint_" + n, i ? "link_" + std::to_string(i - 1) : "ground", "link_" + n, "q_" + n, axis));
        s.joints.push_back(pin("follower_joint_" + n, i ? "follower_" + std::to_string(i - 1) : "ground",
                               "follower_" + n, "f_" + n, axis));
        s.joints.back().frameInParent.translation[0] += i ? 0.0 : 0.3;
        CouplingSpec c;
        c.name = "f_" + n + "_follows_q_" + n;
        c.dependent = "f_" + n;
        c.independent = "q_" + n;
        c.function = FunctionSpec::linear(0.5, 0.1);
        s.couplings.push_back(c);
    }
    s.muscles = {
        muscle("distal", {{"link_60", {0.01, -0.02, 0.0}}, {"link_64", {0.0, -0.01, 0.01}}, {"link_69", {-0.01, -0.03, 0.0}}}),
        muscle("whole", {{"ground", {0.05, 0.02, 0.0}}, {"link_35", {0.01, 0.0, 0.0}}, {"link_69", {0.0, -0.04, 0.01}}}),
        muscle("follower_tail", {{"follower_62", {0.01, -0.01, 0.0}}, {"follower_69", {0.0, -0.03, 0.01}}}),
        muscle("across", {{"link_69", {0.0, -0.05, 0.0}}, {"follower_69", {0.0, -0.05, 0.0}}}),
    };
    return s;
}

std::vector<int> range(int first, int last) {
    std::vector<int> out;
    for (int c = first; c <= last; ++c) out.push_back(c);
    return out;
}

TEST(LongChain, MoreThan64CoordinatesAndFollowersGetExactMomentArms) {
    const Model model(longChains());
    ASSERT_EQ(model.coordinates().size(), size_t(kLinks));
    EXPECT_EQ(model.mobilizerKind("follower_joint_69"), "SpatialFunction (follows q_69)");

    // What each muscle spans: only the joints between its points, also past
    // the 64th coordinate and through the 64th-and-later followers.
    EXPECT_EQ(model.spannedCoordinates(model.findMuscle("distal")), range(61, 69));
    EXPECT_EQ(model.spannedCoordinates(model.findMuscle("whole")), range(0, 69));
    EXPECT_EQ(model.spannedCoordinates(model.findMuscle("follower_tail")), range(63, 69));
    EXPECT_EQ(model.spannedCoordinates(model.findMuscle("across")), range(0, 69));

    const MomentArmCheck r = checkMomentArms(model, 10, 64);
    std::printf("long chains: max |r_jacobian - r_fd| = %.3g m over %ld comparisons (%d poses)\n", r.maxError,
                r.comparisons, r.posesChecked);
    EXPECT_LE(r.maxError, 1e-7) << r.worst;
    EXPECT_EQ(r.posesChecked, 10);
    EXPECT_EQ(r.comparisons, 10L * 4 * kLinks);
    EXPECT_GT(r.nonZeroSpanned, 10L * (9 + 7));  // at least distal's and follower_tail's, all past 60
}

TEST(IndexSet, HoldsIndicesPastOneWordAndWalksThemInOrder) {
    IndexSet s(3);
    EXPECT_TRUE(s.empty());
    for (int i : {130, 0, 63, 64, 200}) s.insert(i);
    EXPECT_FALSE(s.empty());
    std::vector<int> walked;
    for (int i : s) walked.push_back(i);
    EXPECT_EQ(walked, (std::vector<int>{0, 63, 64, 130, 200}));
    for (int i : {1, 62, 65, 129, 131, 199, 201, 5000}) EXPECT_FALSE(s.contains(i)) << i;
    for (int i : walked) EXPECT_TRUE(s.contains(i)) << i;
    const IndexSet none(100);
    EXPECT_TRUE(none.begin() == none.end());
}

}  // namespace
}  // namespace sinew::test
