// Surgery plans (engine/surgery): reading, each operation applied to the
// shipped Delp 1990 model, the shipped example plans
// (models/delp1990/surgeries/), and bad plans written inline.
//
// The clinical checks are the ones the procedures are done for (Delp et al.
// 1990): after the anterior tibialis posterior transfer the muscle dorsiflexes
// instead of plantarflexing, and inverts the foot much less (its new insertion
// is near the midline of the foot, slightly lateral); after the distal rectus
// femoris transfer it no longer extends the knee.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <unistd.h>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "spec/validate.h"
#include "support/moment_arm_check.h"
#include "support/plugins.h"
#include "surgery/surgery.h"

namespace sinew::test {
namespace {

const double kDeg = M_PI / 180.0;

const ModelSpec& delp1990() { return delp1990Spec(); }

std::string surgeriesDir() { return std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/"; }

// A fresh folder per test process for the plans and models written here,
// removed when the process ends.
struct TempDir {
    std::string path;
    TempDir() {
        char pattern[] = "/tmp/sinew_surgery_test_XXXXXX";
        const char* made = ::mkdtemp(pattern);
        if (!made) throw std::runtime_error("mkdtemp failed");
        path = made;
    }
    ~TempDir() {
        std::error_code ignored;
        std::filesystem::remove_all(path, ignored);
    }
};

const std::string& tempDir() {
    static const TempDir dir;
    return dir.path;
}

std::string writeFile(const std::string& name, const std::string& text) {
    const std::string path = tempDir() + "/" + name;
    std::ofstream(path) << text;
    return path;
}

std::string readText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

// A plan whose operations are `operations` (YAML list items, starting at line 4).
std::string plan(const std::string& operations) {
    return "sinew_surgery_plan: 1\nname: test\noperations:\n" + operations;
}

ModelSpec applyText(const std::string& text, const ModelSpec& model = delp1990()) {
    return applySurgeryPlan(model, readSurgeryPlan(writeFile("plan.yaml", text)));
}

const MuscleSpec& muscle(const ModelSpec& spec, const std::string& name) {
    const MuscleSpec* m = spec.findMuscle(name);
    if (!m) throw std::runtime_error("no muscle " + name);
    return *m;
}

double lTs(const ModelSpec& spec, const std::string& name) {
    return muscle(spec, name).parameters.at("tendon_slack_length");
}

std::vector<std::string> pointNames(const ModelSpec& spec, const std::string& name) {
    std::vector<std::string> names;
    for (const auto& p : muscle(spec, name).path) names.push_back(p.name);
    return names;
}

// The moment arms of one muscle about every coordinate at a pose given by name
// (degrees; coordinates not named stay at their defaults).
struct Arms {
    double length = 0;
    std::vector<double> r;
    const Model* model = nullptr;
    double operator[](const std::string& coordinate) const { return r.at(model->coordinateIndex(coordinate)); }
};

Arms momentArms(const Model& model, const std::string& muscleName,
                const std::vector<std::pair<std::string, double>>& poseDegrees = {}) {
    GeometryWorkspace ws(model);
    std::vector<double> pose = model.defaultPose();
    for (const auto& [c, deg] : poseDegrees) pose[model.coordinateIndex(c)] = deg * kDeg;
    ws.setPose(pose);
    Arms a;
    a.model = &model;
    a.r.resize(model.coordinates().size());
    a.length = ws.lengthAndMomentArms(model.findMuscle(muscleName), a.r.data());
    return a;
}

// Runs a bad plan: it must throw a ModelError with a diagnostic that says
// `message` (a substring), at `line` of plan.yaml, naming `element`, printed as
// "plan.yaml:LINE: ELEMENT: MESSAGE"; and nothing may be returned.
void expectPlanError(const std::string& text, int line, const std::string& element, const std::string& message,
                     const ModelSpec& model = delp1990()) {
    std::optional<ModelSpec> result;
    try {
        result = applyText(text, model);
        ADD_FAILURE() << "no error for plan:\n" << text;
    } catch (const ModelError& e) {
        const Diagnostic* found = nullptr;
        for (const auto& d : e.diagnostics())
            if (d.message.find(message) != std::string::npos) found = &d;
        ASSERT_NE(found, nullptr) << "expected '" << message << "', got:\n" << e.what();
        EXPECT_EQ(found->where.line, line) << e.what();
        EXPECT_EQ(found->element, element) << e.what();
        const std::string prefix = "/plan.yaml:" + std::to_string(line) + ": " + element + ": ";
        EXPECT_NE(found->str().find(prefix), std::string::npos) << found->str();
    }
    EXPECT_FALSE(result.has_value());
}

// ---------------------------------------------------------------------------
// Reading

TEST(SurgeryPlanReader, ReadsOperationsWithUnitsInSI) {
    const SurgeryPlan p = readSurgeryPlan(writeFile("read.yaml", plan(R"(  - op: lengthen_tendon
    muscles: [soleus_r, group:plantarflexors]
    amount: 1 cm
  - {op: shorten_tendon, muscle: soleus_r, amount: 10 %}
  - {op: set, muscle: soleus_r, parameter: pennation_angle, value: 8 deg}
  - {op: set, muscle: soleus_r, parameter: max_isometric_force, value: 1.5 kN}
  - {op: scale, muscle: soleus_r, parameter: optimal_fiber_length, factor: 90 %}
  - {op: osteotomy, joint: hip_r, frame: child, axis: [0, 1, 0], angle: -20 deg, translation: [0, 5 mm, 0]}
)")));
    EXPECT_EQ(p.name, "test");
    ASSERT_EQ(p.operations.size(), 6u);
    const SurgeryOperation& a = p.operations[0];
    EXPECT_EQ(a.kind, "lengthen_tendon");
    EXPECT_EQ(a.index, 1);
    EXPECT_EQ(a.where.line, 4);
    EXPECT_EQ(a.muscles, (std::vector<std::string>{"soleus_r", "group:plantarflexors"}));
    EXPECT_EQ(a.amount, 0.01);  // exactly the double 0.01
    EXPECT_FALSE(a.percent);
    EXPECT_EQ(a.at("amount").line, 6);
    EXPECT_EQ(a.description, "lengthen the tendon of soleus_r, group:plantarflexors by 1 cm");
    EXPECT_EQ(p.operations[1].amount, 0.1);
    EXPECT_TRUE(p.operations[1].percent);
    EXPECT_EQ(p.operations[2].amount, 8 * kDeg);  // the model reader's conversion
    EXPECT_EQ(p.operations[3].amount, 1500.0);
    EXPECT_EQ(p.operations[4].amount, 0.9);
    EXPECT_EQ(p.operations[5].angle, -20 * kDeg);
    EXPECT_EQ(p.operations[5].translation[1], 0.005);
    EXPECT_EQ(p.operations[5].frame, "child");
}

TEST(SurgeryPlanReader, EveryProblemOfTheFileAtOnce) {
    try {
        readSurgeryPlan(writeFile("many.yaml", plan(R"(  - {op: lengthen_tendon, muscle: soleus_r, amount: 1 cmm}
  - {op: set, muscle: soleus_r, parameter: pennation_angle, value: 8}
  - {op: scale, muscle: soleus_r, parameter: max_isometric_force, factor: -2}
)")));
        FAIL() << "no error";
    } catch (const ModelError& e) {
        ASSERT_EQ(e.diagnostics().size(), 3u) << e.what();
        EXPECT_EQ(e.diagnostics()[0].where.line, 4);
        EXPECT_EQ(e.diagnostics()[1].str(),
                  tempDir() + "/many.yaml:5: operation 2 (set): value: an angle needs its unit: write '8 deg' or "
                              "'8 rad'");
        EXPECT_EQ(e.diagnostics()[2].str(),
                  tempDir() + "/many.yaml:6: operation 3 (scale): scale factor must be > 0, got '-2'");
    }
}

TEST(SurgeryPlanReader, VersionAndTopLevel) {
    EXPECT_THROW(readSurgeryPlan(writeFile("v.yaml", "sinew_surgery_plan: 2\nname: x\noperations: []\n")), ModelError);
    try {
        readSurgeryPlan(writeFile("top.yaml", "sinew_surgery_plan: 1\nnam: x\noperations: []\n"));
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("top.yaml:2: unknown key 'nam'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("missing required key 'name'"), std::string::npos) << e.what();
    }
    try {
        readSurgeryPlan(tempDir() + "/does-not-exist.yaml");
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot open surgery plan file"), std::string::npos);
    }
}

// ---------------------------------------------------------------------------
// Tendon lengths and parameters

TEST(Surgery, LengthenOneCentimetreAddsExactly0_01m) {
    const ModelSpec post = applyText(plan("  - {op: lengthen_tendon, muscles: [soleus_r, med_gas_r], amount: 1 cm}\n"));
    for (const char* m : {"soleus_r", "med_gas_r"}) EXPECT_EQ(lTs(post, m), lTs(delp1990(), m) + 0.01) << m;
    EXPECT_EQ(lTs(post, "lat_gas_r"), lTs(delp1990(), "lat_gas_r"));
    // The changed parameter is located in the plan, for later messages.
    EXPECT_EQ(muscle(post, "soleus_r").parameterWhere.at("tendon_slack_length").line, 4);

    for (const char* amount : {"5 mm", "0.005", "0.5 cm", "0.005 m"}) {
        const ModelSpec p =
            applyText(plan(std::string("  - {op: lengthen_tendon, muscle: soleus_r, amount: ") + amount + "}\n"));
        EXPECT_EQ(lTs(p, "soleus_r"), lTs(delp1990(), "soleus_r") + 0.005) << amount;
    }
    const ModelSpec shorter = applyText(plan("  - {op: shorten_tendon, muscle: soleus_r, amount: 5 mm}\n"));
    EXPECT_EQ(lTs(shorter, "soleus_r"), lTs(delp1990(), "soleus_r") - 0.005);
}

TEST(Surgery, PercentOfTheTendonSlackLength) {
    const double before = lTs(delp1990(), "semimem_r");
    const ModelSpec longer = applyText(plan("  - {op: lengthen_tendon, muscle: semimem_r, amount: 10 %}\n"));
    EXPECT_NEAR(lTs(longer, "semimem_r"), 1.1 * before, 1e-15);
    const ModelSpec shorter = applyText(plan("  - {op: shorten_tendon, muscle: semimem_r, amount: 25%}\n"));
    EXPECT_NEAR(lTs(shorter, "semimem_r"), 0.75 * before, 1e-15);
}

TEST(Surgery, GroupsAreResolvedAndEachMuscleChangedOnce) {
    const ModelSpec post =
        applyText(plan("  - {op: lengthen_tendon, muscles: [group:plantarflexors, soleus_r], amount: 1 cm}\n"));
    for (const char* m : {"soleus_r", "med_gas_r", "lat_gas_r"})
        EXPECT_EQ(lTs(post, m), lTs(delp1990(), m) + 0.01) << m;
    EXPECT_EQ(lTs(post, "tib_ant_r"), lTs(delp1990(), "tib_ant_r"));
}

TEST(Surgery, TheOriginalSpecIsNeverChanged) {
    const ModelSpec original = delp1990();
    const std::string before = writeFile("before.yaml", "");
    writeModelFile(original, before);
    for (const char* file : {"achilles-lengthening-tp-transfer.yaml", "rectus-femoris-transfer.yaml",
                             "hamstring-lengthening.yaml"})
        applySurgeryPlan(original, readSurgeryPlan(surgeriesDir() + file));
    applyText(plan("  - {op: osteotomy, joint: hip_r, frame: child, axis: [0, 1, 0], angle: 20 deg}\n"
                   "  - {op: scale, muscle: soleus_r, parameter: active_force_length, factor: 0.5}\n"),
              original);
    const std::string after = writeFile("after.yaml", "");
    writeModelFile(original, after);
    EXPECT_EQ(readText(before), readText(after));
}

TEST(Surgery, SetAndScaleParameters) {
    const ModelSpec post = applyText(plan(R"(  - {op: set, muscles: [soleus_r, tib_ant_r], parameter: max_isometric_force, value: 1.5 kN}
  - {op: set, muscle: soleus_r, parameter: pennation_angle, value: 8 deg}
  - {op: set, muscle: soleus_r, parameter: optimal_fiber_length, value: 4 cm}
  - {op: scale, muscle: med_gas_r, parameter: max_isometric_force, factor: 0.5}
  - {op: scale, muscle: lat_gas_r, parameter: tendon_slack_length, factor: 110 %}
)"));
    EXPECT_EQ(muscle(post, "soleus_r").parameters.at("max_isometric_force"), 1500.0);
    EXPECT_EQ(muscle(post, "tib_ant_r").parameters.at("max_isometric_force"), 1500.0);
    EXPECT_EQ(muscle(post, "soleus_r").parameters.at("pennation_angle"), 8 * kDeg);
    EXPECT_EQ(muscle(post, "soleus_r").parameters.at("optimal_fiber_length"), 0.04);
    EXPECT_EQ(muscle(post, "med_gas_r").parameters.at("max_isometric_force"),
              0.5 * muscle(delp1990(), "med_gas_r").parameters.at("max_isometric_force"));
    EXPECT_EQ(lTs(post, "lat_gas_r"), 1.1 * lTs(delp1990(), "lat_gas_r"));
}

TEST(Surgery, SetAndScaleCurves) {
    const ModelSpec post = applyText(plan(R"(  - op: set
    muscle: soleus_r
    parameter: passive_force_length
    function: {type: spline, x: [1, 1.5, 2], y: [0, 0.5, 2]}
  - {op: set, muscle: tib_ant_r, parameter: active_force_length, function: delp1990_active_force_length}
  - {op: scale, muscle: med_gas_r, parameter: active_force_length, factor: 0.8}
)"));
    const MuscleCurveSpec& passive = muscle(post, "soleus_r").curves.at("passive_force_length");
    EXPECT_TRUE(passive.ref.empty());
    EXPECT_EQ(passive.function.kind, FunctionKind::Spline);
    EXPECT_EQ(passive.function.y, (std::vector<double>{0, 0.5, 2}));
    EXPECT_EQ(passive.function.where.line, 7);
    EXPECT_EQ(muscle(post, "tib_ant_r").curves.at("active_force_length").ref, "delp1990_active_force_length");
    const MuscleCurveSpec& scaled = muscle(post, "med_gas_r").curves.at("active_force_length");
    EXPECT_TRUE(scaled.ref.empty());
    ASSERT_EQ(scaled.function.kind, FunctionKind::Multiplier);
    EXPECT_EQ(scaled.function.scale, 0.8);

    // Active force at the same length scales with the curve.
    const Model pre(delp1990(), ModelOptions{true, false}), after(post, ModelOptions{true, false});
    const int k = pre.findMuscle("med_gas_r");
    GeometryWorkspace ws(pre);
    ws.setPose(pre.defaultPose());
    const double L = ws.length(k);
    const MuscleEquilibrium a = pre.muscleModel(k).equilibrium(L, 1.0);
    const MuscleEquilibrium b = after.muscleModel(k).equilibrium(L, 1.0);
    EXPECT_LT(b.tendonForce, a.tendonForce);
}

TEST(Surgery, CurveNamesAreCheckedByTheMuscleModel) {
    // zajac knows three curves; the plugin's message is reported, located in the plan.
    try {
        applyText(plan("  - {op: set, muscle: soleus_r, parameter: active_force_lenght, function: {type: constant, value: 1}}\n"));
        FAIL();
    } catch (const ModelError& e) {
        EXPECT_EQ(e.diagnostics().at(0).where.line, 4) << e.what();
        EXPECT_NE(std::string(e.what()).find("active_force_lenght"), std::string::npos) << e.what();
    }
    expectPlanError(plan("  - {op: scale, muscle: soleus_r, parameter: max_isometric_forse, factor: 2}\n"), 4,
                    "operation 1 (scale)", "muscle 'soleus_r' has no parameter or curve 'max_isometric_forse'");
    expectPlanError(plan("  - {op: set, muscle: soleus_r, parameter: max_isometric_forse, value: 2}\n"), 4,
                    "operation 1 (set)", "unknown muscle parameter 'max_isometric_forse'");
}

// ---------------------------------------------------------------------------
// Path points

TEST(Surgery, MoveAddAndRemovePoints) {
    const ModelSpec post = applyText(plan(R"(  - {op: move_point, muscle: tib_ant_r, point: tib_ant_r-P3, landmark: dorsum_midfoot_r}
  - {op: add_point, muscle: tib_ant_r, point: tib_ant_r-new, after: tib_ant_r-P1, segment: tibia_r, location: [2 cm, -30 cm, 0]}
  - {op: remove_point, muscle: ext_dig_r, points: [ext_dig_r-P4, ext_dig_r-P5]}
  - {op: move_point, muscle: rect_fem_r, point: rect_fem_r-P2, segment: femur_r, location: [0.035, -0.4, 0]}
)"));
    const MuscleSpec& ta = muscle(post, "tib_ant_r");
    EXPECT_EQ(pointNames(post, "tib_ant_r"),
              (std::vector<std::string>{"tib_ant_r-P1", "tib_ant_r-new", "tib_ant_r-P2", "tib_ant_r-P3"}));
    EXPECT_EQ(ta.path[3].segment, "calcn_r");
    EXPECT_EQ(ta.path[3].location, (Vec3d{0.0922, 0.0388, -0.0001}));
    EXPECT_EQ(ta.path[1].location, (Vec3d{0.02, -0.3, 0}));
    EXPECT_EQ(ta.path[1].where.line, 5);
    EXPECT_EQ(pointNames(post, "ext_dig_r"),
              (std::vector<std::string>{"ext_dig_r-P1", "ext_dig_r-P2", "ext_dig_r-P3", "ext_dig_r-P6"}));
    // A moved conditional point keeps its condition.
    const PathPointSpec& wrap = muscle(post, "rect_fem_r").path[1];
    EXPECT_EQ(wrap.kind, PathPointKind::Conditional);
    EXPECT_EQ(wrap.coordinate, "knee_angle_r");
    EXPECT_EQ(wrap.location, (Vec3d{0.035, -0.4, 0}));

    expectPlanError(plan("  - {op: remove_point, muscle: semimem_r, point: semimem_r-P1}\n"), 4,
                    "operation 1 (remove_point)", "would leave 'semimem_r' with 1; a path needs at least 2");
    expectPlanError(plan("  - {op: add_point, muscle: semimem_r, point: semimem_r-P2, after: semimem_r-P1, "
                         "landmark: ischial_tuberosity_r}\n"),
                    4, "operation 1 (add_point)", "already has a path point named 'semimem_r-P2'");
    expectPlanError(plan("  - {op: move_point, muscle: semimem_r, point: semimem_r-P9, landmark: ischial_tuberosity_r}\n"),
                    4, "operation 1 (move_point)",
                    "muscle 'semimem_r' has no path point 'semimem_r-P9' (its points: semimem_r-P1, semimem_r-P2)");
}

// ---------------------------------------------------------------------------
// The shipped plans

TEST(Surgery, TibialisPosteriorTransferTurnsItIntoADorsiflexor) {
    const ModelSpec post = applySurgeryPlan(delp1990(), readSurgeryPlan(surgeriesDir() + "achilles-lengthening-tp-transfer.yaml"));
    EXPECT_EQ(pointNames(post, "tib_post_r"), (std::vector<std::string>{"tib_post_r-P1", "tib_post_r-interosseous",
                                                                        "tib_post_r-retinaculum", "tib_post_r-P4"}));
    const PathPointSpec& insertion = muscle(post, "tib_post_r").path.back();
    EXPECT_EQ(insertion.segment, "calcn_r");
    EXPECT_EQ(insertion.location, (Vec3d{0.1033, 0.0321, 0.0072}));
    for (const char* m : {"soleus_r", "med_gas_r", "lat_gas_r"}) EXPECT_EQ(lTs(post, m), lTs(delp1990(), m) + 0.01);

    const Model pre(delp1990()), after(post);
    for (double ankle : {-20.0, 0.0, 20.0}) {
        const Arms a = momentArms(pre, "tib_post_r", {{"ankle_angle_r", ankle}});
        const Arms b = momentArms(after, "tib_post_r", {{"ankle_angle_r", ankle}});
        // Plantarflexor before (r < 0, dorsiflexion positive), dorsiflexor after,
        // with an arm like tibialis anterior's (42 mm at neutral).
        EXPECT_LT(a["ankle_angle_r"], -0.005) << ankle;
        EXPECT_GT(b["ankle_angle_r"], 0.025) << ankle;
        // The transfer is done to stop the varus pull. Before, an invertor (r > 0)
        // of about 20 mm; after, an evertor: the dorsum of the third metatarsal
        // base lies lateral of Delp's oblique subtalar axis, which passes through
        // the medial midfoot. It becomes a mild one, of about ext_dig's size
        // (-11.6 mm at neutral), whose route over the ankle it now shares, and
        // well short of the peronei (-27 to -29 mm).
        EXPECT_GT(a["subtalar_angle_r"], 0.015) << ankle;
        EXPECT_LT(b["subtalar_angle_r"], -0.005) << ankle;
        EXPECT_GT(b["subtalar_angle_r"], -0.02) << ankle;
        std::printf("ankle %+5.1f deg: tib_post_r ankle arm %+6.1f -> %+6.1f mm, subtalar %+6.1f -> %+6.1f mm\n", ankle,
                    1000 * a["ankle_angle_r"], 1000 * b["ankle_angle_r"], 1000 * a["subtalar_angle_r"],
                    1000 * b["subtalar_angle_r"]);
    }
}

TEST(Surgery, RectusFemorisTransferStopsItExtendingTheKnee) {
    const ModelSpec post = applySurgeryPlan(delp1990(), readSurgeryPlan(surgeriesDir() + "rectus-femoris-transfer.yaml"));
    EXPECT_EQ(pointNames(post, "rect_fem_r"),
              (std::vector<std::string>{"rect_fem_r-P1", "rect_fem_r-sar-P2", "rect_fem_r-sar-P3", "rect_fem_r-sar-P4",
                                        "rect_fem_r-P3"}));
    const Model pre(delp1990()), after(post);
    for (double knee : {-10.0, -45.0, -90.0}) {
        const Arms a = momentArms(pre, "rect_fem_r", {{"knee_angle_r", knee}});
        const Arms b = momentArms(after, "rect_fem_r", {{"knee_angle_r", knee}});
        const Arms sar = momentArms(pre, "sar_r", {{"knee_angle_r", knee}});
        EXPECT_GT(a["knee_angle_r"], 0.02) << knee;  // a knee extensor before (extension positive)
        EXPECT_LT(b["knee_angle_r"], 0.0) << knee;  // a (weak) flexor after: it acts about the knee like sartorius
        // Across the knee the two paths are the same points.
        EXPECT_NEAR(b["knee_angle_r"], sar["knee_angle_r"], 1e-12) << knee;
        EXPECT_GT(b["hip_flexion_r"], 0.02) << knee;  // and still flexes the hip
        std::printf("knee %+5.1f deg: rect_fem_r knee arm %+6.1f -> %+6.1f mm (sar_r %+6.1f), hip %+6.1f -> %+6.1f mm\n",
                    knee, 1000 * a["knee_angle_r"], 1000 * b["knee_angle_r"], 1000 * sar["knee_angle_r"],
                    1000 * a["hip_flexion_r"], 1000 * b["hip_flexion_r"]);
    }
}

TEST(Surgery, MomentArmsOfTheOperatedModelsMatchFiniteDifferences) {
    // The new paths are ordinary paths: exact (Jacobian) moment arms still equal -dL/dq.
    for (const char* file : {"achilles-lengthening-tp-transfer.yaml", "rectus-femoris-transfer.yaml"}) {
        const Model model(applySurgeryPlan(delp1990(), readSurgeryPlan(surgeriesDir() + file)));
        const MomentArmCheck r = checkMomentArms(model, 20, 1990);
        EXPECT_LE(r.maxError, 1e-7) << file << ": " << r.worst;
        EXPECT_GT(r.posesChecked, 10) << file;
    }
}

TEST(Surgery, ShippedPlansApplySaveAndReload) {
    const std::vector<std::vector<std::pair<std::string, double>>> poses = {
        {},
        {{"hip_flexion_r", 30}, {"knee_angle_r", -60}, {"ankle_angle_r", -15}, {"subtalar_angle_r", 10}},
        {{"hip_flexion_r", -10}, {"hip_adduction_r", 10}, {"knee_angle_r", -100}, {"ankle_angle_r", 20}},
    };
    for (const char* file : {"achilles-lengthening-tp-transfer.yaml", "rectus-femoris-transfer.yaml",
                             "hamstring-lengthening.yaml"}) {
        SCOPED_TRACE(file);
        const SurgeryPlan p = readSurgeryPlan(surgeriesDir() + file);
        EXPECT_FALSE(p.name.empty());
        EXPECT_FALSE(p.description.empty());
        for (const auto& op : p.operations) EXPECT_FALSE(op.description.empty());
        const ModelSpec post = applySurgeryPlan(delp1990(), p);
        EXPECT_NO_THROW(validateModelSpec(post));
        const std::string saved = tempDir() + "/post-" + p.name + ".yaml";
        writeModelFile(post, saved);
        const ModelSpec reread = readModelFile(saved);
        const Model a(post, ModelOptions{true, false}), b(reread, ModelOptions{true, false});
        ASSERT_EQ(a.numMuscles(), b.numMuscles());
        for (const auto& pose : poses)
            for (int k = 0; k < a.numMuscles(); ++k) {
                const Arms ra = momentArms(a, a.muscleName(k), pose), rb = momentArms(b, b.muscleName(k), pose);
                EXPECT_EQ(ra.length, rb.length) << a.muscleName(k);
                EXPECT_EQ(ra.r, rb.r) << a.muscleName(k);
            }
        // Saving the reloaded model again gives the same bytes.
        const std::string again = tempDir() + "/post-" + p.name + "-again.yaml";
        writeModelFile(reread, again);
        EXPECT_EQ(readText(saved), readText(again));
    }
}

// ---------------------------------------------------------------------------
// Osteotomy

struct SegmentPose {
    std::array<double, 9> R;
    std::array<double, 3> p;
};

SegmentPose segmentPose(const Model& model, const std::string& segment) {
    GeometryWorkspace ws(model);
    ws.setPose(model.defaultPose());
    SegmentPose s;
    ws.segmentPose(segment, s.R, s.p);
    return s;
}

// R_GS * v
Vec3d rotate(const std::array<double, 9>& R, const Vec3d& v) {
    return {R[0] * v[0] + R[1] * v[1] + R[2] * v[2], R[3] * v[0] + R[4] * v[1] + R[5] * v[2],
            R[6] * v[0] + R[7] * v[1] + R[8] * v[2]};
}

TEST(Surgery, FemoralDerotationTurnsTheFemurAboutItsAxisAtTheHip) {
    // frame: child turns the femur (and all below it) relative to the hip joint
    // frame: at the default pose its new orientation is R_G_femur * Ry(angle),
    // about the femoral head centre (the femur's origin).
    const ModelSpec post = applyText(plan(
        "  - {op: osteotomy, joint: hip_r, frame: child, axis: [0, 1, 0], angle: -20 deg}\n"));
    const Model pre(delp1990()), after(post);
    const SegmentPose a = segmentPose(pre, "femur_r"), b = segmentPose(after, "femur_r");
    const double c = std::cos(-20 * kDeg), s = std::sin(-20 * kDeg);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.p[k], b.p[k], 1e-15);
    // Columns of R_GB' are R_GB times the columns of Ry.
    const Vec3d colX = rotate(a.R, {c, 0, -s}), colY = rotate(a.R, {0, 1, 0}), colZ = rotate(a.R, {s, 0, c});
    for (int i = 0; i < 3; ++i) {
        EXPECT_NEAR(b.R[3 * i + 0], colX[i], 1e-14);
        EXPECT_NEAR(b.R[3 * i + 1], colY[i], 1e-14);
        EXPECT_NEAR(b.R[3 * i + 2], colZ[i], 1e-14);
    }
    // Negative about +y is external rotation for the right leg: the knee's
    // anterior direction (femur x) turns laterally (+z).
    EXPECT_GT(b.R[6], a.R[6] + 0.3);
    // Segments, paths and landmarks follow: the tibia turned with the femur.
    // The tibia's origin lies 5.25 mm off the femur's y axis at full extension,
    // so it moves by 2 * 5.25 mm * sin(10 deg) = 1.8 mm.
    const SegmentPose ta = segmentPose(pre, "tibia_r"), tb = segmentPose(after, "tibia_r");
    EXPECT_NEAR(std::hypot(tb.p[0] - ta.p[0], tb.p[1] - ta.p[1], tb.p[2] - ta.p[2]),
                2 * 0.00525 * std::sin(10 * kDeg), 1e-6);
    EXPECT_GT(tb.R[6], ta.R[6] + 0.3);
    // An external rotation of the femur shortens the hip's internal rotators.
    const Arms before = momentArms(pre, "glut_min1_r"), derotated = momentArms(after, "glut_min1_r");
    EXPECT_NE(before.length, derotated.length);
    // It is a change of the joint frame only: the hip coordinates are unchanged.
    EXPECT_EQ(post.joints[1].coordinates.size(), delp1990().joints[1].coordinates.size());
}

TEST(Surgery, ParentFrameOsteotomyTurnsTheDistalSideAboutTheJointCentre) {
    // frame: parent, on the ankle: the foot turns about the ankle centre by the
    // given rotation, expressed in tibia axes, then moves by the translation.
    const ModelSpec post = applyText(plan(
        "  - {op: osteotomy, joint: ankle_r, frame: parent, rotation: [0 deg, 15 deg, 0], translation: [0, 0, 1 cm]}\n"));
    const Model pre(delp1990()), after(post);
    const SegmentPose tibia = segmentPose(pre, "tibia_r");
    const SegmentPose a = segmentPose(pre, "talus_r"), b = segmentPose(after, "talus_r");
    // The talus origin is the ankle centre: it moves by the translation only.
    const Vec3d shift = rotate(tibia.R, {0, 0, 0.01});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(b.p[k] - a.p[k], shift[k], 1e-15);
    // The calcaneal tuberosity turns about the ankle centre: R_G = R_GT Ry R_GT^T.
    auto inGround = [](const SegmentPose& s, const Vec3d& v) {
        const Vec3d r = rotate(s.R, v);
        return Vec3d{r[0] + s.p[0], r[1] + s.p[1], r[2] + s.p[2]};
    };
    const Vec3d heel{0.0044, 0.031, -0.0053};
    const SegmentPose ca = segmentPose(pre, "calcn_r"), cb = segmentPose(after, "calcn_r");
    const Vec3d p0 = inGround(ca, heel), p1 = inGround(cb, heel);
    // Express p0 - centre in tibia axes, turn by Ry(15 deg), back to ground, add centre and shift.
    const Vec3d d{p0[0] - a.p[0], p0[1] - a.p[1], p0[2] - a.p[2]};
    const Vec3d dT{tibia.R[0] * d[0] + tibia.R[3] * d[1] + tibia.R[6] * d[2],
                   tibia.R[1] * d[0] + tibia.R[4] * d[1] + tibia.R[7] * d[2],
                   tibia.R[2] * d[0] + tibia.R[5] * d[1] + tibia.R[8] * d[2]};
    const double c = std::cos(15 * kDeg), s = std::sin(15 * kDeg);
    const Vec3d turned = rotate(tibia.R, {c * dT[0] + s * dT[2], dT[1], -s * dT[0] + c * dT[2]});
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(p1[k], a.p[k] + shift[k] + turned[k], 1e-14);
}

TEST(Surgery, MarkersFollowTheirSegmentThroughAnOsteotomyAsLandmarksDo) {
    // A marker, like a landmark, lives in its segment's frame: an osteotomy that
    // changes a joint frame leaves its location alone and carries it with the bone.
    // After a femoral derotation by -20 degrees about the femur's y, the lateral
    // epicondyle marker is where the pre-operative one is turned by Ry(-20 deg)
    // in femur axes about the femoral head; the pelvis markers do not move.
    const ModelSpec post = applyText(plan(
        "  - {op: osteotomy, joint: hip_r, frame: child, axis: [0, 1, 0], angle: -20 deg}\n"));
    ASSERT_EQ(post.markers.size(), delp1990().markers.size());
    for (size_t i = 0; i < post.markers.size(); ++i) {
        EXPECT_EQ(post.markers[i].segment, delp1990().markers[i].segment);
        EXPECT_EQ(post.markers[i].location, delp1990().markers[i].location);
    }
    const Model pre(delp1990()), after(post);
    auto inGround = [](const SegmentPose& s, const Vec3d& v) {
        const Vec3d r = rotate(s.R, v);
        return Vec3d{r[0] + s.p[0], r[1] + s.p[1], r[2] + s.p[2]};
    };
    const Vec3d knee = post.findMarker("R.Knee.Lat")->location;
    const SegmentPose fa = segmentPose(pre, "femur_r"), fb = segmentPose(after, "femur_r");
    const double c = std::cos(-20 * kDeg), s = std::sin(-20 * kDeg);
    const Vec3d expected = inGround(fa, {c * knee[0] + s * knee[2], knee[1], -s * knee[0] + c * knee[2]});
    const Vec3d got = inGround(fb, knee), before = inGround(fa, knee);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], expected[k], 1e-14);
    // 5 cm off the femur's axis, turned by 20 degrees: moved 2 * 5 cm * sin(10 deg).
    EXPECT_NEAR(std::hypot(got[0] - before[0], got[1] - before[1], got[2] - before[2]),
                2 * std::hypot(knee[0], knee[2]) * std::sin(10 * kDeg), 1e-12);
    const Vec3d asis = post.findMarker("R.ASIS")->location;
    const Vec3d pa = inGround(segmentPose(pre, "pelvis"), asis), pb = inGround(segmentPose(after, "pelvis"), asis);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(pa[k], pb[k]);
}

TEST(Surgery, OsteotomyErrors) {
    expectPlanError(plan("  - {op: osteotomy, joint: hip, frame: child, axis: [0, 1, 0], angle: 20 deg}\n"), 4,
                    "operation 1 (osteotomy)", "unknown joint 'hip' (joints: ground_pelvis, hip_r,");
    expectPlanError(plan("  - {op: osteotomy, joint: hip_r, frame: child, axis: [0, 1, 0], angle: 20}\n"), 4,
                    "operation 1 (osteotomy)", "angle: an angle needs its unit: write '20 deg' or '20 rad'");
    expectPlanError(plan("  - {op: osteotomy, joint: hip_r, frame: distal, axis: [0, 0, 0], angle: 2 deg}\n"), 4,
                    "operation 1 (osteotomy)", "frame must be child (frame_in_child) or parent (frame_in_parent)");
}

// ---------------------------------------------------------------------------
// Bad plans: message, line, and nothing returned

TEST(SurgeryErrors, UnknownMuscle) {
    expectPlanError(plan(R"(  - op: lengthen_tendon
    muscles: [soleus_r,
              solues_r]
    amount: 1 cm
)"),
                    6, "operation 1 (lengthen_tendon)", "unknown muscle 'solues_r'");
    expectPlanError(plan("  - {op: lengthen_tendon, muscles: [group:plantar_flexors], amount: 1 cm}\n"), 4,
                    "operation 1 (lengthen_tendon)", "unknown muscle group 'plantar_flexors' (groups: hip_flexors,");
}

TEST(SurgeryErrors, UnknownLandmark) {
    expectPlanError(plan(R"(  - {op: lengthen_tendon, muscle: soleus_r, amount: 1 cm}
  - op: transfer
    muscle: tib_post_r
    end: insertion
    landmark: third_metatarsal_r
)"),
                    8, "operation 2 (transfer)", "unknown landmark 'third_metatarsal_r' (landmarks: calcaneal_tuberosity_r,");
    expectPlanError(plan(R"(  - op: transfer
    muscle: tib_post_r
    end: insertion
    landmark: third_metatarsal_base_dorsum_r
    via:
      - {name: a, landmark: interosseous_window_r}
      - {name: b, landmark: retinaculum_r}
)"),
                    10, "operation 1 (transfer)", "unknown landmark 'retinaculum_r'");
    expectPlanError(plan("  - {op: transfer, muscle: tib_post_r, end: insertion, segment: calcaneus_r, location: [0.1, 0, 0]}\n"),
                    4, "operation 1 (transfer)", "unknown segment 'calcaneus_r'");
    expectPlanError(plan("  - {op: transfer, muscle: tib_post_r, end: insertion, landmark: dorsum_midfoot_r, "
                         "remove: [tib_post_r-P4]}\n"),
                    4, "operation 1 (transfer)", "'tib_post_r-P4' is the insertion of 'tib_post_r', which the transfer moves");
}

TEST(SurgeryErrors, NegativeTendonSlackLengthAfterShortening) {
    expectPlanError(plan(R"(  - {op: lengthen_tendon, muscle: soleus_r, amount: 1 cm}
  - {op: lengthen_tendon, muscle: soleus_r, amount: 1 cm}
  - op: shorten_tendon
    muscles: [soleus_r]
    amount: 30 cm
)"),
                    8, "operation 3 (shorten_tendon)",
                    "tendon_slack_length of 'soleus_r' would be -0.012 m after shortening by 0.3 m (it is 0.288 m); "
                    "it must stay > 0");
    expectPlanError(plan("  - {op: shorten_tendon, muscle: soleus_r, amount: 100 %}\n"), 4,
                    "operation 1 (shorten_tendon)", "would be 0 m after shortening");
}

TEST(SurgeryErrors, MalformedAmount) {
    expectPlanError(plan("  - {op: lengthen_tendon, muscle: soleus_r, amount: 1 cmm}\n"), 4,
                    "operation 1 (lengthen_tendon)",
                    "amount: malformed amount '1 cmm': unknown unit 'cmm' (expected m, cm, mm or %)");
    expectPlanError(plan("  - op: lengthen_tendon\n    muscle: soleus_r\n    amount: ten mm\n"), 6,
                    "operation 1 (lengthen_tendon)",
                    "amount: malformed amount 'ten mm': expected a length or a percentage, a number and a unit such as");
    expectPlanError(plan("  - {op: lengthen_tendon, muscle: soleus_r, amount: 10 deg}\n"), 4,
                    "operation 1 (lengthen_tendon)", "unit 'deg' does not fit a length or a percentage");
    expectPlanError(plan("  - {op: lengthen_tendon, muscle: soleus_r, amount: -1 cm}\n"), 4,
                    "operation 1 (lengthen_tendon)", "amount must be > 0, got '-1 cm' (to shorten, use shorten_tendon)");
    expectPlanError(plan("  - {op: scale, muscle: soleus_r, parameter: max_isometric_force, factor: 0}\n"), 4,
                    "operation 1 (scale)", "scale factor must be > 0, got '0'");
}

TEST(SurgeryErrors, UnknownOpOrKey) {
    expectPlanError(plan(R"(  - {op: lengthen_tendon, muscle: soleus_r, amount: 1 cm}
  - {op: lengthen_tendn, muscle: soleus_r, amount: 1 cm}
)"),
                    5, "operation 2", "unknown op 'lengthen_tendn' (expected one of: lengthen_tendon, shorten_tendon,");
    expectPlanError(plan("  - op: lengthen_tendon\n    muscle: soleus_r\n    amout: 1 cm\n"), 6,
                    "operation 1 (lengthen_tendon)", "unknown key 'amout' (expected one of: op, description, muscles, muscle, amount)");
}

}  // namespace
}  // namespace sinew::test
