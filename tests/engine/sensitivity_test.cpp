// The sensitivity analysis (engine/analysis/sensitivity.h) against closed-form
// cases, and on the Delp 1990 model.
//
// The analytic case is a muscle over a pulley of constant radius r. A tendon
// wrapped on a pulley changes length by exactly r per radian: L(q) = c - r q,
// so its moment arm -dL/dq is exactly r at every angle. A straight segment from
// a fixed point to a point on a rotating circle does not do that (its moment
// arm is r times the sine of the angle between segment and radius), so the
// pulley is built as what it is kinematically: the path's end is a moving path
// point on ground, x(q) = r q (a Linear function, exact), on the line through a
// fixed origin at x = c. Then:
//   - the active fiber force a fl(lM/l0) F0 peaks where lM = l* l0, l* the
//     argmax of fl, whatever the tendon;
//   - at that fiber length the tendon carries the same force, hence the same
//     strain e*, before and after a change of lTs: lMT* = lTs (1 + e*) + l* l0
//     (pennation 0);
//   - so lengthening the tendon by D moves theta0 = (c - lMT*)/r by exactly
//     -D (1 + e*)/r, and by -D/r with a rigid tendon (e* = 0); changing l0 by d
//     (rigid tendon) moves it by -l* d / r.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <memory>

#include "analysis/sensitivity.h"
#include "model/model.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "support/plugins.h"

namespace sinew {
namespace {

constexpr double kDeg = M_PI / 180.0;
constexpr double kRadius = 0.02;          // m
constexpr double kOrigin = 0.304;         // c: theta0 near +9 deg with a rigid tendon
constexpr double kLts = 0.2, kL0 = 0.1;   // m
constexpr double kTolerance = 0.01;       // deg, the promised precision of theta0

// One wheel on a pin about z, theta in [-90, 90] deg, and the pulley muscle.
ModelSpec pulleyModel(bool rigidTendon) {
    ModelSpec s;
    s.name = "pulley";
    SegmentSpec wheel;
    wheel.name = "wheel";
    wheel.mass = 1.0;
    wheel.inertia = {0.01, 0.01, 0.01, 0, 0, 0};
    s.segments.push_back(wheel);

    JointSpec pin;
    pin.name = "pulley";
    pin.parent = "ground";
    pin.child = "wheel";
    CoordinateSpec theta;
    theta.name = "theta";
    theta.rangeMin = -90 * kDeg;
    theta.rangeMax = 90 * kDeg;
    pin.coordinates = {theta};
    const Vec3d axes[6] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < 6; ++k) {
        pin.transform[k].axis = axes[k];
        pin.transform[k].function = FunctionSpec::constant(0);
    }
    pin.transform[0].coordinate = "theta";
    pin.transform[0].function = FunctionSpec::identity();
    s.joints.push_back(pin);

    MuscleSpec m;
    m.name = "wrap";
    m.rigidTendon = rigidTendon;
    m.parameters = {{"max_isometric_force", 1000}, {"optimal_fiber_length", kL0}, {"tendon_slack_length", kLts}};
    PathPointSpec origin;
    origin.name = "origin";
    origin.segment = "ground";
    origin.location = {kOrigin, 0, 0};
    PathPointSpec rim;  // where the tendon leaves the pulley, pulled along x by r per radian
    rim.name = "rim";
    rim.kind = PathPointKind::Moving;
    rim.segment = "ground";
    rim.coordinate = "theta";
    rim.moving = {FunctionSpec::linear(kRadius, 0.0), FunctionSpec::constant(0), FunctionSpec::constant(0)};
    m.path = {origin, rim};
    s.muscles.push_back(m);
    return s;
}

class SensitivityTest : public ::testing::Test {
protected:
    void SetUp() override { test::loadBuildPlugins(); }
};

SensitivityOptions pulleyOptions(const std::string& parameter, double change) {
    SensitivityOptions o;
    o.parameter = parameter;
    o.change = change;
    o.muscles = {0};
    o.threads = 1;
    return o;
}

double cell(const Table& t, size_t row, const std::string& column) {
    const int c = t.findColumn(column);
    EXPECT_GE(c, 0) << column;
    return c < 0 ? NAN : t.number(row, c);
}

TEST_F(SensitivityTest, PulleyMomentArmIsExactlyConstant) {
    const Model model(pulleyModel(true));
    GeometryWorkspace ws(model);
    double arm = 0;
    for (double q = -85; q <= 85; q += 17) {
        ws.setPose({q * kDeg});
        EXPECT_NEAR(ws.lengthAndMomentArms(0, &arm), kOrigin - kRadius * q * kDeg, 1e-15);
        EXPECT_NEAR(arm, kRadius, 1e-15) << q;
    }
}

TEST_F(SensitivityTest, PulleyRigidTendonShiftIsDeltaOverRadius) {
    const Model model(pulleyModel(true), ModelOptions{true, false});
    const double change = 0.02;  // lTs + 4 mm
    const Sensitivity s = calcSensitivity(model, pulleyOptions("tendon_slack_length", change));
    const Table& t = s.table;
    ASSERT_EQ(t.numRows(), 1u);
    EXPECT_EQ(t.text(0, 0), "wrap");
    EXPECT_EQ(t.text(0, 1), "theta");
    const double predicted = -(change * kLts) / kRadius / kDeg;  // -11.459 deg
    const double found = cell(t, 0, "delta_theta0");
    std::printf("rigid tendon: predicted shift %.6f deg, found %.6f deg (theta0 %.4f -> %.4f)\n", predicted, found,
                cell(t, 0, "theta0"), cell(t, 0, "theta0_after"));
    EXPECT_NEAR(found, predicted, kTolerance);
    EXPECT_NEAR(cell(t, 0, "theta0_after") - cell(t, 0, "theta0"), found, 1e-12);
    // theta0 itself: lM = l* l0 with l* the argmax of the active force-length curve.
    GeometryWorkspace ws(model);
    ws.setPose({cell(t, 0, "theta0") * kDeg});
    const MuscleEquilibrium e = model.muscleModel(0).equilibrium(ws.length(0), 1.0);
    EXPECT_NEAR(cell(t, 0, "theta0") * kDeg, (kOrigin - kLts - e.normalizedFiberLength * kL0) / kRadius, 1e-12);
    EXPECT_NEAR(e.normalizedFiberLength, 1.0074, 1e-3);  // plugins/zajac/README.md: fl peaks near 1.0074
    // The explaining ratios at theta0, with the parameters before the change.
    EXPECT_NEAR(cell(t, 0, "tendon_slack_to_moment_arm"), kLts / kRadius, 1e-12);
    EXPECT_NEAR(cell(t, 0, "fiber_to_moment_arm"), kL0 / kRadius, 1e-12);
    EXPECT_NEAR(cell(t, 0, "tendon_to_fiber"), kLts / kL0, 1e-12);
    EXPECT_EQ(cell(t, 0, "at_range_end"), 0.0);
    EXPECT_TRUE(s.warnings.empty());
}

TEST_F(SensitivityTest, PulleyCompliantTendonShiftIsDeltaTimesOnePlusStrainOverRadius) {
    const Model model(pulleyModel(false), ModelOptions{true, false});
    const double change = 0.02;
    const Table t = calcSensitivity(model, pulleyOptions("tendon_slack_length", change)).table;
    GeometryWorkspace ws(model);
    ws.setPose({cell(t, 0, "theta0") * kDeg});
    const MuscleEquilibrium e = model.muscleModel(0).equilibrium(ws.length(0), 1.0);
    const double strain = e.tendonLength / kLts - 1.0;
    EXPECT_GT(strain, 0.02);  // a compliant tendon at about F0: a few percent
    EXPECT_LT(strain, 0.05);
    const double predicted = -(change * kLts) * (1.0 + strain) / kRadius / kDeg;
    std::printf("compliant tendon (strain %.4f at the peak): predicted shift %.6f deg, found %.6f deg\n", strain,
                predicted, cell(t, 0, "delta_theta0"));
    EXPECT_NEAR(cell(t, 0, "delta_theta0"), predicted, kTolerance);
    // The rigid-tendon prediction is off by e* D / r, far more than the tolerance.
    EXPECT_GT(std::abs(cell(t, 0, "delta_theta0") + change * kLts / kRadius / kDeg), 10 * kTolerance);
}

TEST_F(SensitivityTest, PulleyOptimalFiberLengthShiftIsPeakLengthTimesChangeOverRadius) {
    const Model model(pulleyModel(true), ModelOptions{true, false});
    const double change = -0.05;  // l0 - 5 mm
    const Table t = calcSensitivity(model, pulleyOptions("optimal_fiber_length", change)).table;
    GeometryWorkspace ws(model);
    ws.setPose({cell(t, 0, "theta0") * kDeg});
    const double lStar = model.muscleModel(0).equilibrium(ws.length(0), 1.0).normalizedFiberLength;
    const double predicted = -lStar * (change * kL0) / kRadius / kDeg;  // shorter fibers peak at a larger angle
    EXPECT_GT(predicted, 0.0);
    EXPECT_NEAR(cell(t, 0, "delta_theta0"), predicted, kTolerance);
}

TEST_F(SensitivityTest, ForceChangeIsNegativeForADecreaseEitherWay) {
    // theta0 is the maximum, so any change of lTs lowers the force there.
    const Model model(pulleyModel(true), ModelOptions{true, false});
    for (double change : {0.02, -0.02}) {
        const Table t = calcSensitivity(model, pulleyOptions("tendon_slack_length", change)).table;
        const double percent = cell(t, 0, "force_change_percent");
        EXPECT_LT(percent, 0.0) << change;
        // Rigid tendon: the fiber at theta0 is D shorter (longer), the force is fl((l* l0 -+ D)/l0) F0.
        GeometryWorkspace ws(model);
        ws.setPose({cell(t, 0, "theta0") * kDeg});
        const MuscleEquilibrium before = model.muscleModel(0).equilibrium(ws.length(0), 1.0);
        ModelSpec changed = scaleMuscleParameter(model.spec(), {"wrap"}, "tendon_slack_length", change);
        const Model after(std::move(changed), ModelOptions{true, false});
        const double f = after.muscleModel(0).equilibrium(ws.length(0), 1.0).activeFiberForce;
        EXPECT_NEAR(percent, 100.0 * (f - before.activeFiberForce) / before.activeFiberForce, 1e-9);
        EXPECT_EQ(cell(t, 0, "delta_theta0") < 0, change > 0);  // a longer tendon needs a longer path
    }
}

TEST_F(SensitivityTest, PeakAtTheEndOfTheRangeIsFlagged) {
    const Model model(pulleyModel(true), ModelOptions{true, false});
    SensitivityOptions o = pulleyOptions("tendon_slack_length", 0.02);
    o.customRange = true;
    o.rangeFrom = 30 * kDeg;  // past theta0 (9 deg): the force only falls from here
    o.rangeTo = 60 * kDeg;
    Sensitivity s = calcSensitivity(model, o);
    EXPECT_NEAR(cell(s.table, 0, "theta0"), 30.0, 1e-9);
    EXPECT_EQ(cell(s.table, 0, "at_range_end"), 1.0);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("1 of 1 muscles peak at the end of the searched range"), std::string::npos)
        << s.warnings[0];
    EXPECT_NE(s.warnings[0].find("wrap (theta)"), std::string::npos) << s.warnings[0];

    // Past the coordinate's range on purpose: a warning, and the rim point stops at 90 deg.
    o.rangeFrom = -120 * kDeg;
    o.rangeTo = 100 * kDeg;
    s = calcSensitivity(model, o);
    EXPECT_NEAR(cell(s.table, 0, "delta_theta0"), -(0.02 * kLts) / kRadius / kDeg, kTolerance);
    EXPECT_EQ(cell(s.table, 0, "at_range_end"), 0.0);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("reaches past the range of theta [-90, 90] deg"), std::string::npos) << s.warnings[0];
}

TEST_F(SensitivityTest, NoActiveForceGivesNaNAndAWarning) {
    ModelSpec spec = pulleyModel(true);
    spec.muscles[0].parameters["tendon_slack_length"] = 0.5;  // lMT < lTs everywhere: slack
    const Model model(std::move(spec), ModelOptions{true, false});
    const Sensitivity s = calcSensitivity(model, pulleyOptions("tendon_slack_length", 0.05));
    EXPECT_TRUE(std::isnan(cell(s.table, 0, "theta0")));
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_NE(s.warnings[0].find("develops no active force"), std::string::npos) << s.warnings[0];
}

TEST_F(SensitivityTest, ParsesChanges) {
    EXPECT_DOUBLE_EQ(parseRelativeChange("5%"), 0.05);
    EXPECT_DOUBLE_EQ(parseRelativeChange("-5%"), -0.05);
    EXPECT_DOUBLE_EQ(parseRelativeChange("+2.5 %"), 0.025);
    EXPECT_DOUBLE_EQ(parseRelativeChange("0.05"), 0.05);
    EXPECT_DOUBLE_EQ(parseRelativeChange("-0.1"), -0.1);
    for (const char* bad : {"5", "", "%", "abc", "5%%", "five%", "nan%", "inf%", "-100%", "-150%", "0x10%", "1e400%"}) {
        try {
            parseRelativeChange(bad);
            ADD_FAILURE() << "accepted '" << bad << "'";
        } catch (const ModelError& e) {
            EXPECT_NE(std::string(e.what()).find(std::string("--change '") + bad + "'"), std::string::npos) << e.what();
        }
    }
}

TEST_F(SensitivityTest, BadInputThrowsModelError) {
    const Model model(pulleyModel(true), ModelOptions{true, false});
    auto message = [&](SensitivityOptions o) {
        try {
            calcSensitivity(model, o);
        } catch (const ModelError& e) {
            return std::string(e.what());
        }
        return std::string("no throw");
    };
    EXPECT_NE(message(pulleyOptions("pennation_angle", 0.05)).find("unknown sensitivity parameter 'pennation_angle'"),
              std::string::npos);
    SensitivityOptions o = pulleyOptions("tendon_slack_length", 0.05);
    o.coordinate = "knee";
    EXPECT_NE(message(o).find("knee"), std::string::npos) << message(o);
    o = pulleyOptions("tendon_slack_length", 0.05);
    o.customRange = true;
    o.rangeFrom = 10 * kDeg;
    o.rangeTo = -10 * kDeg;
    EXPECT_NE(message(o).find("FROM must be less than TO"), std::string::npos) << message(o);
    EXPECT_NE(message(pulleyOptions("tendon_slack_length", -1.0)).find("> -100%"), std::string::npos);
    EXPECT_THROW(calcSensitivity(Model(pulleyModel(true)), pulleyOptions("tendon_slack_length", 0.05)),
                 std::invalid_argument);  // no muscle forces
}

class Delp1990SensitivityTest : public SensitivityTest {
protected:
    void SetUp() override {
        SensitivityTest::SetUp();
        model_ = std::make_unique<Model>(readModelFile(test::shippedModel("delp1990")), ModelOptions{true, false});
    }
    std::unique_ptr<Model> model_;
};

TEST_F(Delp1990SensitivityTest, DefaultCoordinateIsTheLargestMomentArm) {
    SensitivityOptions o;
    o.muscles = model_->selectMuscles("soleus_r,vas_int_r,tib_ant_r,semimem_r,rect_fem_r,iliacus_r");
    const Table t = calcSensitivity(*model_, o).table;
    ASSERT_EQ(t.numRows(), 6u);
    EXPECT_EQ(t.text(0, 0), "semimem_r");  // model order
    const std::map<std::string, std::string> expected = {{"soleus_r", "ankle_angle_r"},  {"vas_int_r", "knee_angle_r"},
                                                         {"tib_ant_r", "ankle_angle_r"}, {"iliacus_r", "hip_flexion_r"}};
    for (size_t r = 0; r < t.numRows(); ++r) {
        auto it = expected.find(t.text(r, 0));
        if (it != expected.end()) {
            EXPECT_EQ(t.text(r, 1), it->second) << it->first;
        }
    }
    // And it is the largest |moment arm| at the default pose, among every coordinate.
    GeometryWorkspace ws(*model_);
    ws.setPose(model_->defaultPose());
    std::vector<double> arms(model_->coordinates().size());
    for (size_t r = 0; r < t.numRows(); ++r) {
        const int m = model_->findMuscle(t.text(r, 0));
        ws.lengthAndMomentArms(m, arms.data());
        const int chosen = model_->coordinateIndex(t.text(r, 1));
        for (double a : arms) EXPECT_LE(std::abs(a), std::abs(arms[chosen])) << t.text(r, 0);
    }
}

TEST_F(Delp1990SensitivityTest, SoleusPeakMovesTowardDorsiflexionWhenItsTendonIsLengthened) {
    SensitivityOptions o;
    o.muscles = {model_->findMuscle("soleus_r")};
    o.change = 0.01;  // 5 % would move the peak past 30 deg, the end of the ankle's range
    const Table t = calcSensitivity(*model_, o).table;
    EXPECT_EQ(cell(t, 0, "at_range_end"), 0.0);
    // The soleus plantarflexes (negative moment arm about ankle_angle_r): a longer
    // tendon needs a longer path, reached by dorsiflexing (a larger angle).
    EXPECT_GT(cell(t, 0, "delta_theta0"), 0.0);
    EXPECT_LT(cell(t, 0, "force_change_percent"), 0.0);
    // As on the pulley, but with a moment arm that varies and pennation: at the
    // peak the fiber length, the pennation and the tendon strain e* are the same
    // before and after, so the path is longer there by exactly D (1 + e*).
    GeometryWorkspace ws(*model_);
    std::vector<double> q = model_->defaultPose(), arms(q.size());
    const int ankle = model_->coordinateIndex("ankle_angle_r");
    const int m = o.muscles[0];
    q[ankle] = cell(t, 0, "theta0") * kDeg;
    ws.setPose(q);
    const double lMT = ws.lengthAndMomentArms(m, arms.data());
    const double lTs = model_->spec().findMuscle("soleus_r")->parameter("tendon_slack_length", 0);
    const MuscleEquilibrium e = model_->muscleModel(m).equilibrium(lMT, 1.0);
    q[ankle] = cell(t, 0, "theta0_after") * kDeg;
    ws.setPose(q);
    EXPECT_NEAR(ws.length(m) - lMT, 0.01 * lTs * (e.tendonLength / lTs), 1e-6);
    EXPECT_NEAR(cell(t, 0, "tendon_slack_to_moment_arm"), lTs / std::abs(arms[ankle]), 1e-9);
    EXPECT_LT(arms[ankle], 0.0);
}

TEST_F(Delp1990SensitivityTest, ResultsDoNotDependOnThreadsAndSetMovesTheBasePose) {
    SensitivityOptions o;
    o.muscles = model_->selectMuscles("group:knee_flexors");
    o.coordinate = "knee_angle_r";
    o.threads = 1;
    const Table one = calcSensitivity(*model_, o).table;
    o.threads = 3;
    const Table three = calcSensitivity(*model_, o).table;
    ASSERT_EQ(one.numRows(), three.numRows());
    for (size_t r = 0; r < one.numRows(); ++r)
        for (size_t c = 2; c < one.numColumns(); ++c)
            if (!std::isnan(one.number(r, c))) {
                EXPECT_EQ(one.number(r, c), three.number(r, c));
            }
    // Hip flexion lengthens the semimembranosus, so its fibers reach optimal length
    // with the knee more flexed (a more negative knee_angle_r).
    o.basePose = model_->defaultPose();
    o.basePose[model_->coordinateIndex("hip_flexion_r")] = 60 * kDeg;
    const Table flexed = calcSensitivity(*model_, o).table;
    const int semimem = 0;
    ASSERT_EQ(flexed.text(semimem, 0), "semimem_r");
    EXPECT_LT(cell(flexed, semimem, "theta0"), cell(one, semimem, "theta0") - 1.0);
}

TEST_F(Delp1990SensitivityTest, UnspannedCoordinateThrows) {
    SensitivityOptions o;
    o.muscles = {model_->findMuscle("soleus_r")};
    o.coordinate = "hip_flexion_r";
    try {
        calcSensitivity(*model_, o);
        FAIL() << "no throw";
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("muscle 'soleus_r': does not span coordinate 'hip_flexion_r'"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace sinew
