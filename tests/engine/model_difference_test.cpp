// compareModels (engine/surgery/model_difference.h): each kind of change a
// surgery or an edit makes is found once, named by element and parameter, with
// its SI values and unit; an unchanged model gives nothing.
#include <gtest/gtest.h>

#include <cmath>

#include "support/plugins.h"
#include "surgery/model_difference.h"
#include "surgery/surgery.h"
#include "test_models.h"

namespace sinew::test {
namespace {

MuscleSpec& muscleNamed(ModelSpec& spec, const std::string& name) {
    for (auto& m : spec.muscles)
        if (m.name == name) return m;
    throw std::runtime_error("no muscle " + name);
}

JointSpec& jointNamed(ModelSpec& spec, const std::string& name) {
    for (auto& j : spec.joints)
        if (j.name == name) return j;
    throw std::runtime_error("no joint " + name);
}

TEST(CompareModels, NothingChangedGivesNothing) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    b.muscles[0].where.line = 42;  // where an element was read is not part of the model
    EXPECT_TRUE(compareModels(a, b).empty());
}

TEST(CompareModels, AMuscleParameterChangeIsNamedWithItsSIValuesAndUnit) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    MuscleSpec& ham = muscleNamed(b, "ham");
    const double before = ham.parameters.at("tendon_slack_length");
    ham.parameters["tendon_slack_length"] = before + 0.01;
    const auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 1u);
    const ModelChange& c = changes[0];
    EXPECT_EQ(c.kind, ModelChange::Kind::Changed);
    EXPECT_EQ(c.elementKind, "muscle");
    EXPECT_EQ(c.element, "ham");
    EXPECT_EQ(c.parameter, "tendon_slack_length");
    EXPECT_EQ(c.before, before);
    EXPECT_EQ(c.after, before + 0.01);
    EXPECT_EQ(c.unit, "m");
    EXPECT_NE(c.str().find("muscle 'ham': tendon_slack_length"), std::string::npos) << c.str();
}

TEST(CompareModels, AnAngleParameterIsInRadians) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    muscleNamed(b, "calf").parameters["pennation_angle"] = 0.3;
    const auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 1u);
    EXPECT_EQ(changes[0].parameter, "pennation_angle");
    EXPECT_EQ(changes[0].after, 0.3);
    EXPECT_EQ(changes[0].unit, "rad");
}

TEST(CompareModels, AMovedPathPointGivesEachChangedComponent) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    PathPointSpec& p = muscleNamed(b, "ham").path[0];
    const double x = p.location[0], z = p.location[2];
    p.location[0] += 0.005;
    p.location[2] -= 0.002;
    const auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 2u);
    EXPECT_EQ(changes[0].element, "ham");
    EXPECT_EQ(changes[0].parameter, "path 'h1' location[0]");
    EXPECT_EQ(changes[0].before, x);
    EXPECT_EQ(changes[0].after, x + 0.005);
    EXPECT_EQ(changes[0].unit, "m");
    EXPECT_EQ(changes[1].parameter, "path 'h1' location[2]");
    EXPECT_EQ(changes[1].after, z - 0.002);
}

TEST(CompareModels, APointMovedToAnotherSegmentAndAMovingPointsFunction) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    muscleNamed(b, "ham").path[0].segment = "femur";
    FunctionSpec& x = muscleNamed(b, "mover").path[1].moving[0];
    ASSERT_EQ(x.kind, FunctionKind::Spline);
    x.y[2] += 0.001;
    const auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 2u);
    EXPECT_EQ(changes[0].parameter, "path 'h1' segment");
    EXPECT_EQ(changes[0].beforeText, "pelvis");
    EXPECT_EQ(changes[0].afterText, "femur");
    EXPECT_TRUE(std::isnan(changes[0].before));
    EXPECT_EQ(changes[1].element, "mover");
    EXPECT_EQ(changes[1].parameter, "path 'm2' moving x y[2]");
    EXPECT_EQ(changes[1].unit, "m");
}

TEST(CompareModels, AJointKnotChangeNamesTheAxisTheKnotAndTheUnits) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    FunctionSpec& f = jointNamed(b, "knee").transform[3].function;
    ASSERT_EQ(f.kind, FunctionKind::Spline);
    const double y2 = f.y[2], x1 = f.x[1];
    f.y[2] += 0.001;
    f.x[1] -= 0.01;
    const auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 2u);
    EXPECT_EQ(changes[0].elementKind, "joint");
    EXPECT_EQ(changes[0].element, "knee");
    EXPECT_EQ(changes[0].parameter, "translation1 function x[1]");
    EXPECT_EQ(changes[0].before, x1);
    EXPECT_EQ(changes[0].unit, "rad");  // the knee angle
    EXPECT_EQ(changes[1].parameter, "translation1 function y[2]");
    EXPECT_EQ(changes[1].before, y2);
    EXPECT_EQ(changes[1].after, y2 + 0.001);
    EXPECT_EQ(changes[1].unit, "m");
}

TEST(CompareModels, AKnotAddedChangesTheCountAndAnotherTypeIsOneChange) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    FunctionSpec& f = jointNamed(b, "knee").transform[3].function;
    f.x.push_back(f.x.back() + 0.1);
    f.y.push_back(f.y.back());
    ModelSpec c = a;
    jointNamed(c, "knee").transform[3].function = FunctionSpec::constant(0.0);
    const auto added = compareModels(a, b);
    ASSERT_EQ(added.size(), 2u);
    EXPECT_EQ(added[0].parameter, "translation1 function x count");
    EXPECT_EQ(added[0].after, added[0].before + 1);
    const auto retyped = compareModels(a, c);
    ASSERT_EQ(retyped.size(), 1u);
    EXPECT_EQ(retyped[0].parameter, "translation1 function type");
    EXPECT_EQ(retyped[0].beforeText, "spline");
    EXPECT_EQ(retyped[0].afterText, "constant");
}

TEST(CompareModels, AMuscleAddedAndOneRemovedInTheAfterModelsOrder) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    MuscleSpec extra = muscleNamed(b, "ham");
    extra.name = "ham2";
    b.muscles.erase(b.muscles.begin());  // the first muscle goes
    const std::string removed = a.muscles[0].name;
    b.muscles.push_back(extra);
    const auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 2u);
    EXPECT_EQ(changes[0].kind, ModelChange::Kind::Added);
    EXPECT_EQ(changes[0].elementKind, "muscle");
    EXPECT_EQ(changes[0].element, "ham2");
    EXPECT_EQ(changes[0].parameter, "");
    EXPECT_EQ(changes[1].kind, ModelChange::Kind::Removed);
    EXPECT_EQ(changes[1].element, removed);
    EXPECT_EQ(changes[1].str(), "muscle '" + removed + "': removed");
}

TEST(CompareModels, APathPointAddedListsThePointsAndAJointFrameMoved) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    MuscleSpec& ham = muscleNamed(b, "ham");
    PathPointSpec via = ham.path[0];
    via.name = "h_via";
    ham.path.insert(ham.path.begin() + 1, via);
    jointNamed(b, "knee").frameInChild.orientation[2] = 0.1;
    const auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 2u);
    EXPECT_EQ(changes[0].elementKind, "joint");  // joints come before muscles
    EXPECT_EQ(changes[0].parameter, "frame_in_child orientation[2]");
    EXPECT_EQ(changes[0].unit, "rad");
    EXPECT_EQ(changes[1].parameter, "path");
    EXPECT_NE(changes[1].afterText.find("h_via"), std::string::npos) << changes[1].afterText;
    EXPECT_EQ(changes[1].beforeText.find("h_via"), std::string::npos) << changes[1].beforeText;
}

TEST(CompareModels, MarkersMovedAddedRemovedAndFixedAreChanges) {
    ModelSpec a = coupledKneeModel();
    a.markers.push_back({"R.Knee.Lat", "femur", {0, -0.4, 0.05}, false, {}});
    a.markers.push_back({"R.Heel", "foot", {-0.02, 0.02, 0}, false, {}});
    ModelSpec b = a;
    EXPECT_TRUE(compareModels(a, b).empty());
    b.markers[0].location[2] = 0.052;  // marker placement moved it
    b.markers[0].fixed = true;
    b.markers[1].segment = "tibia";
    b.markers.push_back({"R.Toe", "foot", {0.2, 0, 0}, false, {}});
    auto changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 4u);
    for (const auto& c : changes) EXPECT_EQ(c.elementKind, "marker");
    EXPECT_EQ(changes[0].element, "R.Knee.Lat");
    EXPECT_EQ(changes[0].parameter, "location[2]");
    EXPECT_EQ(changes[0].before, 0.05);
    EXPECT_EQ(changes[0].after, 0.052);
    EXPECT_EQ(changes[0].unit, "m");
    EXPECT_EQ(changes[1].parameter, "fixed");
    EXPECT_EQ(changes[1].afterText, "true");
    EXPECT_EQ(changes[2].parameter, "segment");
    EXPECT_EQ(changes[2].beforeText, "foot");
    EXPECT_EQ(changes[2].afterText, "tibia");
    EXPECT_EQ(changes[3].kind, ModelChange::Kind::Added);
    EXPECT_EQ(changes[3].element, "R.Toe");
    // Markers come after landmarks, before groups; a removed one last of its kind.
    b = a;
    b.markers.erase(b.markers.begin());
    b.groups.push_back({"g", {"ham"}, {}});
    changes = compareModels(a, b);
    ASSERT_EQ(changes.size(), 2u);
    EXPECT_EQ(changes[0].kind, ModelChange::Kind::Removed);
    EXPECT_EQ(changes[0].element, "R.Knee.Lat");
    EXPECT_EQ(changes[1].elementKind, "group");
}

TEST(CompareModels, ACurveSetOnAMuscleIsAChange) {
    const ModelSpec a = coupledKneeModel();
    ModelSpec b = a;
    muscleNamed(b, "quad").curves["active_force_length"].function = FunctionSpec::constant(1.0);
    const auto changes = compareModels(a, b);
    ASSERT_FALSE(changes.empty());
    EXPECT_EQ(changes[0].element, "quad");
    EXPECT_EQ(changes[0].parameter.rfind("curves active_force_length", 0), 0u) << changes[0].parameter;
}

// The shipped plan of Delp et al. (1990), Figure 9: what it changes and nothing else.
TEST(CompareModels, TheAchillesLengtheningAndTransferChangeFourMuscles) {
    const ModelSpec& pre = delp1990Spec();
    const ModelSpec post = applySurgeryPlan(
        pre, readSurgeryPlan(std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/achilles-lengthening-tp-transfer.yaml"));
    std::vector<std::string> muscles;
    size_t tendons = 0;
    for (const ModelChange& c : compareModels(pre, post)) {
        EXPECT_EQ(c.elementKind, "muscle") << c.str();
        if (muscles.empty() || muscles.back() != c.element) muscles.push_back(c.element);
        if (c.parameter == "tendon_slack_length") {
            ++tendons;
            EXPECT_EQ(c.after, c.before + 0.01) << c.str();
            EXPECT_EQ(c.unit, "m");
        }
    }
    // In the model's order (soleus, tibialis posterior and the gastrocnemii are not adjacent there).
    std::vector<std::string> expected;
    for (const auto& m : pre.muscles)
        for (const char* name : {"soleus_r", "med_gas_r", "lat_gas_r", "tib_post_r"})
            if (m.name == name) expected.push_back(name);
    EXPECT_EQ(muscles, expected);
    EXPECT_EQ(tendons, 3u);
}

}  // namespace
}  // namespace sinew::test
