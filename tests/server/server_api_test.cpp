// Every endpoint of docs/web-api.md against the engine called directly: the
// server must answer what the engine computes, in display units.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "analysis/muscle_sweep.h"
#include "mesh.h"
#include "model/model.h"
#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "server_fixture.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

constexpr double kDeg = M_PI / 180.0;

ModelOptions withForces() {
    ModelOptions o;
    o.muscleForces = true;
    return o;
}

const Model& referenceModel() {
    static const Model model(delp1990Spec(), withForces());
    return model;
}

std::vector<double> seriesOf(const Json& sweep, const std::string& muscle) {
    for (const auto& s : sweep.at("series"))
        if (s.at("name") == muscle) return s.at("values").get<std::vector<double>>();
    ADD_FAILURE() << "no series " << muscle << " in " << sweep.dump().substr(0, 300);
    return {};
}

// sweepMuscles over `points` values of x in its whole range, the other coordinates at default.
std::vector<double> directSweep(const Model& model, const std::string& x, const std::string& muscle,
                                const std::string& column, int points = 100, double activation = 1.0) {
    const int c = model.coordinateIndex(x);
    PoseGrid grid;
    grid.base = model.defaultPose();
    PoseGrid::Axis axis;
    axis.coordinate = c;
    const auto& coord = model.coordinates()[c];
    for (int i = 0; i < points; ++i)
        axis.values.push_back(coord.rangeMin + (coord.rangeMax - coord.rangeMin) * i / (points - 1));
    grid.axes.push_back(axis);
    MuscleSweepOptions options;
    options.activation = activation;
    options.threads = 1;
    const MuscleSweep sweep = sweepMuscles(model, grid, {model.findMuscle(muscle)}, options);
    std::vector<double> out;
    const int col = sweep.muscles.findColumn(column);
    for (size_t r = 0; r < sweep.muscles.numRows(); ++r) out.push_back(sweep.muscles.number(r, col));
    return out;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    EXPECT_EQ(a.size(), b.size());
    double d = 0;
    for (size_t i = 0; i < a.size() && i < b.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
    return d;
}

TEST(ServerSessions, EachClientGetsItsOwnIdAndUnknownIdsAre404) {
    TestServer& s = testServer();
    const std::string a = s.newSession(), b = s.newSession();
    EXPECT_NE(a, b);
    EXPECT_EQ(a.size(), 32u);
    EXPECT_EQ(s.get("/api/model").status, 404);
    const Reply r = s.get("/api/model", "0123456789abcdef0123456789abcdef");
    EXPECT_EQ(r.status, 404);
    EXPECT_NE(r.body.value("error", "").find("unknown session"), std::string::npos);
    EXPECT_EQ(s.get("/api/model?session=" + a).status, 200);
}

TEST(ServerSessions, TheLeastRecentlyUsedGoesBeyond32) {
    TestServer& s = testServer();
    const std::string oldest = s.newSession(), kept = s.newSession();
    for (int i = 0; i < 31; ++i) {
        s.newSession();
        if (i == 15) {
            ASSERT_EQ(s.get("/api/model", kept).status, 200);  // used: no longer among the oldest
        }
    }
    EXPECT_EQ(s.get("/api/model", oldest).status, 404);
    EXPECT_EQ(s.get("/api/model", kept).status, 200);
}

TEST(ServerModel, DescribesSegmentsJointsCoordinatesMusclesInDisplayUnits) {
    TestServer& s = testServer();
    const Reply r = s.get("/api/model", s.newSession());
    ASSERT_EQ(r.status, 200) << r.text;
    const Json& m = r.body;
    const ModelSpec& spec = delp1990Spec();
    EXPECT_EQ(m["muscles"].size(), spec.muscles.size());
    EXPECT_EQ(m["segments"].size(), spec.segments.size());
    const Model& model = referenceModel();
    ASSERT_EQ(m["coordinates"].size(), model.coordinates().size());
    for (size_t i = 0; i < model.coordinates().size(); ++i) {
        const auto& c = model.coordinates()[i];
        EXPECT_EQ(m["coordinates"][i]["name"], c.name);
        EXPECT_NEAR(m["coordinates"][i]["min"].get<double>(), toDisplayUnits(c.motion, c.rangeMin), 1e-9);
        EXPECT_NEAR(m["coordinates"][i]["max"].get<double>(), toDisplayUnits(c.motion, c.rangeMax), 1e-9);
    }
    // The knee's tibial translations are splines of the knee angle, in degrees.
    bool kneeSpline = false;
    for (const auto& j : m["joints"])
        if (j["name"] == "knee_r")
            for (const auto& f : j["functions"])
                if (f["editable"] == true && f["type"] == "translation") {
                    kneeSpline = true;
                    EXPECT_EQ(f["coordinate"], "knee_angle_r");
                    EXPECT_LE(f["x"].front().get<double>(), -100.0);  // degrees, not radians
                }
    EXPECT_TRUE(kneeSpline);
    const MuscleSpec* soleus = spec.findMuscle("soleus_r");
    for (const auto& mu : m["muscles"])
        if (mu["name"] == "soleus_r") {
            EXPECT_DOUBLE_EQ(mu["parameters"]["tendon_slack_length"].get<double>(),
                             soleus->parameters.at("tendon_slack_length"));
            EXPECT_NEAR(mu["parameters"]["pennation_angle"].get<double>(),
                        soleus->parameters.at("pennation_angle") / kDeg, 1e-9);
            EXPECT_EQ(mu["path"].size(), soleus->path.size());
        }
    for (const auto& seg : m["segments"])
        if (seg["name"] == "femur_r") {
            EXPECT_EQ(seg["meshes"][0]["available"].get<bool>(), s.hasMeshes());
        }
    EXPECT_FALSE(m["surgeries"].empty());
}

TEST(ServerPose, PathsFollowTheKneeAndEqualTheGeometryWorkspace) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Model& model = referenceModel();
    GeometryWorkspace ws(model);
    const int rf = model.findMuscle("rect_fem_r");
    std::vector<std::vector<double>> seen;
    for (double knee : {-10.0, -90.0}) {
        const Reply r = s.post("/api/pose", {{"pose", {{"knee_angle_r", knee}, {"hip_flexion_r", 20}}}}, id);
        ASSERT_EQ(r.status, 200) << r.text;
        std::vector<double> q = model.defaultPose();
        q[model.coordinateIndex("knee_angle_r")] = knee * kDeg;
        q[model.coordinateIndex("hip_flexion_r")] = 20 * kDeg;
        ws.setPose(q);
        const auto expected = ws.activePointsInGround(rf);
        const Json& got = r.body["muscles"]["rect_fem_r"];
        ASSERT_EQ(got["points"].size(), expected.size());
        for (size_t i = 0; i < expected.size(); ++i)
            for (int k = 0; k < 3; ++k) EXPECT_NEAR(got["points"][i][k].get<double>(), expected[i][k], 1e-12);
        const auto& insertion = expected.back();
        seen.push_back({insertion[0], insertion[1], insertion[2]});
        EXPECT_NEAR(got["length"].get<double>(), ws.length(rf), 1e-12);
        const double force = model.muscleModel(rf).equilibrium(ws.length(rf), 1.0).tendonForce;
        EXPECT_NEAR(got["tendon_force"].get<double>(), force, 1e-9 * std::max(1.0, force));
        std::array<double, 9> R;
        std::array<double, 3> p;
        ws.segmentPose("tibia_r", R, p);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(r.body["segments"]["tibia_r"]["p"][k].get<double>(), p[k], 1e-12);
        EXPECT_EQ(r.body["muscles"].size(), static_cast<size_t>(model.numMuscles()));
        EXPECT_EQ(got["point_names"].back(), delp1990Spec().muscles[rf].path.back().name);
    }
    EXPECT_GT(maxDifference(seen[0], seen[1]), 0.01);  // the insertion moved by centimetres
}

TEST(ServerPose, AnswersUncompressedWhateverTheBrowserAccepts) {
    // Brotli at httplib's quality would cost 100 ms per pose answer.
    TestServer& s = testServer();
    httplib::Client c("127.0.0.1", s.port());
    auto r = c.Post("/api/pose", {{"X-Sinew-Session", s.newSession()}, {"Accept-Encoding", "gzip, deflate, br"}}, "{}",
                    "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 200);
    EXPECT_EQ(r->get_header_value("Content-Encoding"), "");
    EXPECT_TRUE(Json::parse(r->body).contains("muscles"));
}

TEST(ServerSweep, EqualsSweepMusclesAndSumsTheTotal) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Reply r = s.post("/api/sweep", {{"x", "ankle_angle_r"}, {"points", 100}, {"quantity", "tendon_force"},
                                          {"muscles", "soleus_r,med_gas_r"}, {"total", true}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    const Model& model = referenceModel();
    const auto soleus = directSweep(model, "ankle_angle_r", "soleus_r", "tendon_force");
    const auto gas = directSweep(model, "ankle_angle_r", "med_gas_r", "tendon_force");
    EXPECT_LT(maxDifference(seriesOf(r.body, "soleus_r"), soleus), 1e-9);
    EXPECT_LT(maxDifference(seriesOf(r.body, "med_gas_r"), gas), 1e-9);
    const auto total = r.body["total"]["values"].get<std::vector<double>>();
    for (size_t i = 0; i < total.size(); ++i) EXPECT_NEAR(total[i], soleus[i] + gas[i], 1e-9);
    EXPECT_EQ(r.body["x"]["unit"], "deg");
    EXPECT_NEAR(r.body["x"]["values"].front().get<double>(),
                model.coordinates()[model.coordinateIndex("ankle_angle_r")].rangeMin / kDeg, 1e-9);

    const Reply arm = s.post("/api/sweep", {{"x", "knee_angle_r"}, {"quantity", "moment_arm"}, {"muscles", "rect_fem_r"}}, id);
    ASSERT_EQ(arm.status, 200) << arm.text;
    EXPECT_LT(maxDifference(seriesOf(arm.body, "rect_fem_r"),
                            directSweep(model, "knee_angle_r", "rect_fem_r", "moment_arm:knee_angle_r")), 1e-12);
}

// Every quantity of the plot maker, with another joint away from its default and the moment taken
// about a second coordinate, equals the engine's sweep column at the same poses.
TEST(ServerSweep, EveryQuantityAtAnotherJointsAngleEqualsTheEngine) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Model& model = referenceModel();
    const int knee = model.coordinateIndex("knee_angle_r"), hip = model.coordinateIndex("hip_flexion_r");
    PoseGrid grid;
    grid.base = model.defaultPose();
    grid.base[hip] = 40.0 * kDeg;
    PoseGrid::Axis axis;
    axis.coordinate = knee;
    const auto& coord = model.coordinates()[knee];
    for (int i = 0; i < 50; ++i) axis.values.push_back(coord.rangeMin + (coord.rangeMax - coord.rangeMin) * i / 49);
    grid.axes.push_back(axis);
    MuscleSweepOptions options;
    options.threads = 1;
    options.activation = 0.6;
    const MuscleSweep direct = sweepMuscles(model, grid, {model.findMuscle("rect_fem_r")}, options);
    const struct { const char* quantity; std::string column; } cases[] = {
        {"tendon_force", "tendon_force"}, {"active_fiber_force", "active_fiber_force"},
        {"passive_fiber_force", "passive_fiber_force"}, {"moment", "moment:hip_flexion_r"},
        {"moment_arm", "moment_arm:hip_flexion_r"}, {"length", "mt_length"},
        {"fiber_length", "fiber_length"}, {"normalized_fiber_length", "normalized_fiber_length"},
        {"tendon_length", "tendon_length"}, {"pennation_angle", "pennation_angle"}};
    std::vector<double> hipAt40;
    for (const auto& c : cases) {
        const Reply r = s.post("/api/sweep", {{"x", "knee_angle_r"}, {"points", 50}, {"quantity", c.quantity},
                                              {"about", "hip_flexion_r"}, {"muscles", "rect_fem_r"},
                                              {"pose", {{"hip_flexion_r", 40}}}, {"activation", 0.6}}, id);
        ASSERT_EQ(r.status, 200) << c.quantity << ": " << r.text;
        std::vector<double> expected;
        const int col = direct.muscles.findColumn(c.column);
        ASSERT_GE(col, 0) << c.column;
        for (size_t row = 0; row < direct.muscles.numRows(); ++row) expected.push_back(direct.muscles.number(row, col));
        double scale = 1e-12;
        for (double v : expected) scale = std::max(scale, std::abs(v));
        EXPECT_LT(maxDifference(seriesOf(r.body, "rect_fem_r"), expected), 1e-10 * scale) << c.quantity;
        if (std::string(c.quantity) == "moment") hipAt40 = seriesOf(r.body, "rect_fem_r");
    }
    // The other joint's angle matters: rectus femoris crosses the hip.
    const Reply at0 = s.post("/api/sweep", {{"x", "knee_angle_r"}, {"points", 50}, {"quantity", "moment"},
                                            {"about", "hip_flexion_r"}, {"muscles", "rect_fem_r"}, {"activation", 0.6}}, id);
    ASSERT_EQ(at0.status, 200) << at0.text;
    EXPECT_GT(maxDifference(seriesOf(at0.body, "rect_fem_r"), hipAt40), 1.0);  // N·m
}

TEST(ServerMuscleEdit, TendonSlackLengthShiftsTheSoleusForceCurveAndRestoreUndoesIt) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Json sweep = {{"x", "ankle_angle_r"}, {"quantity", "tendon_force"}, {"muscles", "soleus_r"}};
    const auto before = seriesOf(s.post("/api/sweep", sweep, id).body, "soleus_r");
    const double lTs = delp1990Spec().findMuscle("soleus_r")->parameters.at("tendon_slack_length");
    const Reply p = s.patch("/api/muscles/soleus_r", {{"parameters", {{"tendon_slack_length", lTs + 0.01}}}}, id);
    ASSERT_EQ(p.status, 200) << p.text;
    EXPECT_DOUBLE_EQ(p.body["parameters"]["tendon_slack_length"].get<double>(), lTs + 0.01);
    const auto after = seriesOf(s.post("/api/sweep", sweep, id).body, "soleus_r");
    EXPECT_GT(maxDifference(before, after), 100.0);  // a 1 cm longer tendon: hundreds of newtons less

    ModelSpec edited = delp1990Spec();
    for (auto& m : edited.muscles)
        if (m.name == "soleus_r") m.parameters["tendon_slack_length"] = lTs + 0.01;
    const Model model(edited, withForces());
    EXPECT_LT(maxDifference(after, directSweep(model, "ankle_angle_r", "soleus_r", "tendon_force")), 1e-9);

    // Another session is untouched.
    EXPECT_LT(maxDifference(before, seriesOf(s.post("/api/sweep", sweep, s.newSession()).body, "soleus_r")), 1e-12);
    // "original" is the model as loaded.
    Json original = sweep;
    original["model"] = "original";
    EXPECT_LT(maxDifference(before, seriesOf(s.post("/api/sweep", original, id).body, "soleus_r")), 1e-12);

    ASSERT_EQ(s.post("/api/muscles/soleus_r/restore", Json::object(), id).status, 200);
    EXPECT_LT(maxDifference(before, seriesOf(s.post("/api/sweep", sweep, id).body, "soleus_r")), 1e-12);
}

TEST(ServerMuscleEdit, ActivationScalesTheActiveForceAtAPose) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    ASSERT_EQ(s.patch("/api/muscles/vas_int_r", {{"activation", 0.25}}, id).status, 200);
    const Reply r = s.post("/api/pose", {{"pose", {{"knee_angle_r", -60}}}}, id);
    const Model& model = referenceModel();
    const int k = model.findMuscle("vas_int_r");
    const double L = r.body["muscles"]["vas_int_r"]["length"].get<double>();
    EXPECT_NEAR(r.body["muscles"]["vas_int_r"]["tendon_force"].get<double>(),
                model.muscleModel(k).equilibrium(L, 0.25).tendonForce, 1e-9);
    EXPECT_GT(std::abs(model.muscleModel(k).equilibrium(L, 1.0).tendonForce -
                       r.body["muscles"]["vas_int_r"]["tendon_force"].get<double>()), 10.0);
    EXPECT_EQ(s.get("/api/model", id).body["muscles"][model.findMuscle("vas_int_r")]["activation"], 0.25);
}

// Pennation comes in degrees, as GET gives it, and reaches the engine in radians: the force at a pose
// equals a model built with the same angle, and differs from the original's.
TEST(ServerMuscleEdit, PennationIsSentInDegrees) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Reply p = s.patch("/api/muscles/soleus_r", {{"parameters", {{"pennation_angle", 20.0}}}}, id);
    ASSERT_EQ(p.status, 200) << p.text;
    EXPECT_NEAR(p.body["parameters"]["pennation_angle"].get<double>(), 20.0, 1e-12);
    const double force =
        s.post("/api/pose", {{"pose", {{"ankle_angle_r", 10}}}}, id).body["muscles"]["soleus_r"]["tendon_force"].get<double>();
    ModelSpec edited = delp1990Spec();
    const int k = referenceModel().findMuscle("soleus_r");
    edited.muscles[k].parameters["pennation_angle"] = 20.0 * kDeg;
    const Model built(edited, withForces());
    GeometryWorkspace ws(built);
    std::vector<double> pose = built.defaultPose();
    pose[built.coordinateIndex("ankle_angle_r")] = 10.0 * kDeg;
    ws.setPose(pose);
    EXPECT_NEAR(force, built.muscleModel(k).equilibrium(ws.length(k), 1.0).tendonForce, 1e-9);
    GeometryWorkspace ws0(referenceModel());
    ws0.setPose(pose);
    EXPECT_GT(std::abs(force - referenceModel().muscleModel(k).equilibrium(ws0.length(k), 1.0).tendonForce), 1.0);
}

TEST(ServerMuscleEdit, MovingAPathPointChangesTheLengthAsTheEngineDoes) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Json model = s.get("/api/model", id).body;
    const int k = referenceModel().findMuscle("semimem_r");
    Json path = model["muscles"][k]["path"];
    path[0]["location"][1] = path[0]["location"][1].get<double>() + 0.02;
    const Reply p = s.patch("/api/muscles/semimem_r", {{"path", path}}, id);
    ASSERT_EQ(p.status, 200) << p.text;
    const double length = s.post("/api/pose", Json::object(), id).body["muscles"]["semimem_r"]["length"].get<double>();

    ModelSpec edited = delp1990Spec();
    edited.muscles[k].path[0].location[1] += 0.02;
    const Model built(edited, withForces());
    GeometryWorkspace ws(built);
    ws.setPose(built.defaultPose());
    EXPECT_NEAR(length, ws.length(k), 1e-12);
    GeometryWorkspace ws0(referenceModel());
    ws0.setPose(referenceModel().defaultPose());
    EXPECT_GT(std::abs(length - ws0.length(k)), 1e-3);
}

// The muscle editor's add and delete: a point inserted without a name gets one of its own (not a
// later point's), the length is the engine's for the new path, and deleting it gives the original back.
TEST(ServerMuscleEdit, InsertingAndDeletingPointsChangesThePathAsTheEngineDoes) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const int k = referenceModel().findMuscle("rect_fem_r");
    const Json original = s.get("/api/model", id).body["muscles"][k]["path"];
    ASSERT_GE(original.size(), 3u);
    Json path = original;
    const Json inserted = {{"segment", "femur_r"}, {"location", {0.05, -0.25, 0.0}}};
    path.insert(path.begin() + 1, inserted);
    const Reply added = s.patch("/api/muscles/rect_fem_r", {{"path", path}}, id);
    ASSERT_EQ(added.status, 200) << added.text;
    ASSERT_EQ(added.body["path"].size(), original.size() + 1);
    std::set<std::string> names;
    for (const auto& p : added.body["path"]) names.insert(p["name"].get<std::string>());
    EXPECT_EQ(names.size(), original.size() + 1) << "every point keeps a distinct name";
    for (size_t i = 0; i < original.size(); ++i)
        EXPECT_EQ(added.body["path"][i < 1 ? i : i + 1]["name"], original[i]["name"]);
    const double length = s.post("/api/pose", Json::object(), id).body["muscles"]["rect_fem_r"]["length"].get<double>();

    ModelSpec edited = delp1990Spec();
    PathPointSpec point;
    point.name = "new";
    point.segment = "femur_r";
    point.location = {0.05, -0.25, 0.0};
    edited.muscles[k].path.insert(edited.muscles[k].path.begin() + 1, point);
    const Model built(edited, withForces());
    GeometryWorkspace ws(built);
    ws.setPose(built.defaultPose());
    EXPECT_NEAR(length, ws.length(k), 1e-12);

    Json removed = added.body["path"];
    removed.erase(removed.begin() + 1);
    const Reply back = s.patch("/api/muscles/rect_fem_r", {{"path", removed}}, id);
    ASSERT_EQ(back.status, 200) << back.text;
    EXPECT_EQ(back.body["path"], original);
    GeometryWorkspace ws0(referenceModel());
    ws0.setPose(referenceModel().defaultPose());
    EXPECT_NEAR(s.post("/api/pose", Json::object(), id).body["muscles"]["rect_fem_r"]["length"].get<double>(),
                ws0.length(k), 1e-15);
}

TEST(ServerMuscleEdit, ThePathAsServedComesBackUnchanged) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Json before = s.post("/api/pose", Json::object(), id).body["muscles"];
    const Json model = s.get("/api/model", id).body;
    for (const auto& m : model["muscles"]) {
        const Reply r = s.patch("/api/muscles/" + m["name"].get<std::string>(), {{"path", m["path"]}}, id);
        ASSERT_EQ(r.status, 200) << m["name"] << ": " << r.text;
        EXPECT_EQ(r.body["path"], m["path"]);
    }
    const Json after = s.post("/api/pose", Json::object(), id).body["muscles"];
    for (auto it = before.begin(); it != before.end(); ++it)
        EXPECT_NEAR(after[it.key()]["length"].get<double>(), it.value()["length"].get<double>(), 1e-15) << it.key();
}

TEST(ServerMuscleEdit, ARefusedValueIsNamedWithoutTheFilesLine) {
    TestServer& s = testServer();
    const Reply r = s.patch("/api/muscles/soleus_r", {{"parameters", {{"optimal_fiber_length", -0.01}}}}, s.newSession());
    ASSERT_EQ(r.status, 400);
    const std::string message = r.body["error"];
    EXPECT_NE(message.find("muscle 'soleus_r': optimal_fiber_length must be > 0"), std::string::npos) << message;
    EXPECT_EQ(message.find("model.yaml:"), std::string::npos) << message;  // the value came from the client
}

TEST(ServerJointEdit, MovingAKneeKnotChangesTheMomentArmAndBadKnotsChangeNothing) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Json sweep = {{"x", "knee_angle_r"}, {"quantity", "moment_arm"}, {"muscles", "rect_fem_r"}};
    const auto before = seriesOf(s.post("/api/sweep", sweep, id).body, "rect_fem_r");
    const Json model = s.get("/api/model", id).body;
    Json function;
    for (const auto& j : model["joints"])
        if (j["name"] == "knee_r")
            for (const auto& f : j["functions"])
                if (f["editable"] == true && f["type"] == "translation" && function.is_null()) function = f;
    ASSERT_FALSE(function.is_null());
    const std::string url = "/api/joints/knee_r/functions/" + std::to_string(function["index"].get<int>());
    Json y = function["y"];
    y[y.size() / 2] = y[y.size() / 2].get<double>() + 0.01;

    Json bad = {{"x", function["x"]}, {"y", y}};
    std::swap(bad["x"][0], bad["x"][1]);
    EXPECT_EQ(s.put(url, bad, id).status, 400);
    EXPECT_LT(maxDifference(before, seriesOf(s.post("/api/sweep", sweep, id).body, "rect_fem_r")), 1e-15);

    const Reply r = s.put(url, {{"x", function["x"]}, {"y", y}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    const auto after = seriesOf(s.post("/api/sweep", sweep, id).body, "rect_fem_r");
    EXPECT_GT(maxDifference(before, after), 1e-4);
    ASSERT_EQ(s.post("/api/joints/knee_r/restore", Json::object(), id).status, 200);
    EXPECT_LT(maxDifference(before, seriesOf(s.post("/api/sweep", sweep, id).body, "rect_fem_r")), 1e-15);
}

std::string readText(const std::string& path) {
    std::ifstream in(path);
    std::stringstream t;
    t << in.rdbuf();
    return t.str();
}

TEST(ServerSurgery, ThePostoperativeCurveDiffersAndDownloads) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Json sweep = {{"x", "ankle_angle_r"}, {"quantity", "moment"}, {"muscles", "soleus_r"}, {"model", "postop"}};
    EXPECT_EQ(s.post("/api/sweep", sweep, id).status, 400);  // no plan applied yet
    const Reply r = s.post("/api/surgery", {{"plan", "achilles-lengthening-tp-transfer.yaml"}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    EXPECT_FALSE(r.body["operations"].empty());
    EXPECT_NE(std::find(r.body["muscles"].begin(), r.body["muscles"].end(), "soleus_r"), r.body["muscles"].end());
    Json pre = sweep;
    pre["model"] = "current";
    EXPECT_GT(maxDifference(seriesOf(s.post("/api/sweep", pre, id).body, "soleus_r"),
                            seriesOf(s.post("/api/sweep", sweep, id).body, "soleus_r")), 1.0);
    const Reply file = s.get("/api/surgery/model.yaml?session=" + id);
    ASSERT_EQ(file.status, 200);
    // The download is the post-operative model: the Achilles tendon 1 cm longer.
    const std::string copy = s.saveDir() + "/postop-download.yaml";
    std::ofstream(copy) << file.text;
    const ModelSpec post = readModelFile(copy);
    EXPECT_NEAR(post.findMuscle("soleus_r")->parameters.at("tendon_slack_length"),
                delp1990Spec().findMuscle("soleus_r")->parameters.at("tendon_slack_length") + 0.01, 1e-12);
    // And as an OpenSim 4.x file (docs/osim.md, "Writing .osim"), read back by the .osim importer.
    const Reply osim = s.get("/api/surgery/model.osim?session=" + id);
    ASSERT_EQ(osim.status, 200) << osim.text;
    EXPECT_NE(osim.text.find("<OpenSimDocument Version=\"40000\">"), std::string::npos);
    const std::string osimCopy = s.saveDir() + "/postop-download.osim";
    std::ofstream(osimCopy) << osim.text;
    ImportOptions quiet;
    quiet.warning = [](const std::string&) {};
    const ModelSpec postOsim = readModelFile(osimCopy, quiet);
    EXPECT_EQ(postOsim.findMuscle("soleus_r")->parameters.at("tendon_slack_length"),
              post.findMuscle("soleus_r")->parameters.at("tendon_slack_length"));

    // The same plan sent as text gives the same operations.
    const std::string text = readText(std::string(SINEW_MODELS_DIR) + "/delp1990/surgeries/achilles-lengthening-tp-transfer.yaml");
    const Reply t = s.post("/api/surgery", {{"text", text}}, id);
    ASSERT_EQ(t.status, 200) << t.text;
    EXPECT_EQ(t.body["operations"], r.body["operations"]);
    const Reply bad = s.post("/api/surgery", {{"text", "sinew_surgery_plan: 1\nname: x\noperations:\n  - {op: lengthen_tendon, muscles: [nobody_r], amount: 1 cm}\n"}}, id);
    EXPECT_EQ(bad.status, 400);
    EXPECT_NE(bad.body.value("error", "").find("nobody_r"), std::string::npos) << bad.text;
}

TEST(ServerSave, WritesAFileThatReloadsToTheSameLengths) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    ASSERT_EQ(s.patch("/api/muscles/soleus_r", {{"parameters", {{"tendon_slack_length", 0.3}}}}, id).status, 200);
    Json path = s.get("/api/model", id).body["muscles"][referenceModel().findMuscle("glut_max1_r")]["path"];
    path[1]["location"][0] = path[1]["location"][0].get<double>() - 0.015;
    ASSERT_EQ(s.patch("/api/muscles/glut_max1_r", {{"path", path}}, id).status, 200);
    const Reply saved = s.post("/api/save", {{"name", "edited-1"}}, id);
    ASSERT_EQ(saved.status, 200) << saved.text;
    const std::string file = saved.body["path"];
    EXPECT_EQ(file, s.saveDir() + "/edited-1.yaml");
    EXPECT_EQ(s.post("/api/save", {{"name", "edited-1"}}, id).status, 409);  // never overwrites

    const ModelSpec reread = readModelFile(file);
    EXPECT_DOUBLE_EQ(reread.findMuscle("soleus_r")->parameters.at("tendon_slack_length"), 0.3);
    const Model model(reread, withForces());
    const Json pose = {{"pose", {{"hip_flexion_r", 40}, {"knee_angle_r", -30}}}};
    const Json served = s.post("/api/pose", pose, id).body["muscles"];
    GeometryWorkspace ws(model);
    std::vector<double> q = model.defaultPose();
    q[model.coordinateIndex("hip_flexion_r")] = 40 * kDeg;
    q[model.coordinateIndex("knee_angle_r")] = -30 * kDeg;
    ws.setPose(q);
    for (int k = 0; k < model.numMuscles(); ++k)
        EXPECT_NEAR(served[model.muscleName(k)]["length"].get<double>(), ws.length(k), 1e-12) << model.muscleName(k);

    const Reply download = s.get("/api/model.yaml?session=" + id);
    ASSERT_EQ(download.status, 200);
    EXPECT_NE(download.text.find("glut_max1_r"), std::string::npos);
}

TEST(ServerSnap, MovesAPointOntoTheBoneSurface) {
    TestServer& s = testServer();
    if (!s.hasMeshes()) GTEST_SKIP() << "reference meshes absent (" << SINEW_REFERENCE_DIR << "/geometry)";
    const std::string id = s.newSession();
    const int k = referenceModel().findMuscle("rect_fem_r");
    const PathPointSpec& before = delp1990Spec().muscles[k].path[0];  // on the pelvis
    const Reply r = s.post("/api/muscles/rect_fem_r/snap", {{"point", 0}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    const auto loc = r.body["location"].get<std::array<double, 3>>();
    const double moved = std::hypot(loc[0] - before.location[0], loc[1] - before.location[1], loc[2] - before.location[2]);
    EXPECT_NEAR(moved, r.body["distance"].get<double>(), 1e-12);
    EXPECT_GT(moved, 0.0);
    EXPECT_LT(moved, 0.05);
    // The new location lies on one of the pelvis meshes; none is nearer to the old one.
    std::string dir;
    referenceDir("geometry", dir);
    double onSurface = 1e9, nearest = 1e9;
    for (const auto& file : delp1990Spec().findSegment("pelvis")->meshes) {
        const server::Mesh mesh = server::readVtpMesh(dir + "/" + file);
        onSurface = std::min(onSurface, server::nearestPointOnMesh(mesh, loc).distance);
        nearest = std::min(nearest, server::nearestPointOnMesh(mesh, before.location).distance);
    }
    EXPECT_LT(onSurface, 1e-12);
    EXPECT_NEAR(nearest, moved, 1e-12);
    EXPECT_EQ(s.get("/api/model", id).body["muscles"][k]["path"][0]["location"], r.body["location"]);
}

TEST(ServerMesh, ServesTrianglesAndUnitNormals) {
    TestServer& s = testServer();
    EXPECT_EQ(s.get("/api/mesh?file=no_such.vtp").status, 404);
    EXPECT_EQ(s.get("/api/mesh?file=..%2Fmodel.yaml").status, 400);
    EXPECT_EQ(s.get("/api/mesh?file=model.yaml").status, 404);  // in the model's folder, but not a mesh
    const Reply binary = s.get("/api/mesh?file=binary.vtp");
    EXPECT_EQ(binary.status, 404);  // the view draws a stand-in
    EXPECT_NE(binary.body.value("error", "").find("ascii"), std::string::npos) << binary.text;
    const Reply square = s.get("/api/mesh?file=square.vtp");  // from the second --geometry folder
    ASSERT_EQ(square.status, 200) << square.text;
    EXPECT_EQ(square.body["positions"], Json::parse("[0,0,0,1,0,0,1,1,0,0,1,0]"));
    EXPECT_EQ(square.body["triangles"], Json::parse("[0,1,2,0,2,3]"));
    EXPECT_EQ(square.body["normals"][2], 1);
    if (!s.hasMeshes()) GTEST_SKIP() << "reference meshes absent";
    const Reply r = s.get("/api/mesh?file=femur_r.vtp");
    ASSERT_EQ(r.status, 200);
    const size_t n = r.body["positions"].size();
    EXPECT_EQ(n, 3u * 456);  // the reference manifest's point count
    EXPECT_EQ(r.body["normals"].size(), n);
    const auto& tri = r.body["triangles"];
    EXPECT_EQ(tri.size() % 3, 0u);
    EXPECT_GE(tri.size() / 3, 908u);  // quads split: at least one triangle per polygon
    for (const auto& i : tri) EXPECT_LT(i.get<size_t>(), n / 3);
    for (size_t i = 0; i < n; i += 3) {
        const double len = std::hypot(r.body["normals"][i].get<double>(), r.body["normals"][i + 1].get<double>(),
                                      r.body["normals"][i + 2].get<double>());
        EXPECT_NEAR(len, 1.0, 1e-3);
    }
}

TEST(ServerMotion, ReadsUploadedAndListedMotionsInDegrees) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const std::string mot = "walk\nversion=1\nnRows=3\nnColumns=4\ninDegrees=no\nendheader\n"
                            "time\tknee_angle_r\tnot_a_coordinate\tmtp_angle_r\n0\t0\t1\t0\n0.5\t-0.5\t2\t0\n1\t-1\t3\t1\n";
    const Reply r = s.post("/api/motion", {{"text", mot}, {"name", "walk.mot"}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    EXPECT_EQ(r.body["time"].size(), 3u);
    EXPECT_NEAR(r.body["coordinates"]["knee_angle_r"][2].get<double>(), -1.0 / kDeg, 1e-9);
    EXPECT_FALSE(r.body["coordinates"].contains("not_a_coordinate"));
    EXPECT_EQ(r.body["ignored"], Json::array({"not_a_coordinate"}));
    EXPECT_EQ(r.body["out_of_range"], Json::array({"mtp_angle_r"}));  // 57 degrees, beyond its 30
    const Reply bad = s.post("/api/motion", {{"text", "time\tknee\n0\tx\n"}, {"name", "bad.mot"}}, id);
    EXPECT_EQ(bad.status, 400);
    EXPECT_NE(bad.body.value("error", "").find("bad.mot"), std::string::npos) << bad.text;
    EXPECT_EQ(bad.body.value("error", "").find("/tmp"), std::string::npos) << bad.text;
    EXPECT_EQ(s.get("/api/motion?file=absent.mot", id).status, 404);
}

// A `sinew simulate` states.sto: version-3 header, radians, OpenSim's path-style labels.
TEST(ServerMotion, ReadsASimulationStatesFileWithPathStyleLabels) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const std::string sto = "states\nversion=1\nnRows=2\nnColumns=3\ninDegrees=no\nendheader\n"
                            "time\t/jointset/knee_r/knee_angle_r/value\t/jointset/knee_r/knee_angle_r/speed\n"
                            "0\t-0.5\t0\n0.01\t-0.6\t-10\n";
    const Reply r = s.post("/api/motion", {{"text", sto}, {"name", "states.sto"}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    ASSERT_TRUE(r.body["coordinates"].contains("knee_angle_r")) << r.text;
    EXPECT_NEAR(r.body["coordinates"]["knee_angle_r"][1].get<double>(), -0.6 / kDeg, 1e-9);
    EXPECT_NEAR(r.body["time"][1].get<double>(), 0.01, 1e-15);
}

TEST(ServerModel, ListsTheModelsMarkersInItsSegmentFrames) {
    TestServer& s = testServer();
    const Reply r = s.get("/api/model", s.newSession());
    ASSERT_EQ(r.status, 200) << r.text;
    const ModelSpec& spec = delp1990Spec();
    ASSERT_EQ(r.body["markers"].size(), spec.markers.size());
    ASSERT_GE(spec.markers.size(), 19u);
    for (size_t i = 0; i < spec.markers.size(); ++i) {
        const Json& k = r.body["markers"][i];
        EXPECT_EQ(k["name"], spec.markers[i].name);
        EXPECT_EQ(k["segment"], spec.markers[i].segment);
        EXPECT_EQ(k["fixed"], spec.markers[i].fixed);
        for (int c = 0; c < 3; ++c) EXPECT_EQ(k["location"][c].get<double>(), spec.markers[i].location[c]);  // m
    }
    // .trc files given with --motion are marker files, not motions.
    EXPECT_NE(std::find(r.body["marker_files"].begin(), r.body["marker_files"].end(), "standing.trc"),
              r.body["marker_files"].end())
        << r.body["marker_files"];
    for (const auto& m : r.body["motions"]) EXPECT_EQ(m.get<std::string>().find(".trc"), std::string::npos) << m;
}

TEST(ServerMarkers, ReadsAListedTrcInMetresWithMissingMarkersAsNull) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Reply r = s.get("/api/markers?file=standing.trc", id);
    ASSERT_EQ(r.status, 200) << r.text;
    EXPECT_EQ(r.body["names"], Json::array({"R.Heel", "Lab.Origin"}));
    EXPECT_EQ(r.body["time"], Json::array({0.0, 0.01, 0.02}));
    ASSERT_EQ(r.body["positions"].size(), 3u);
    // mm in the file, m here.
    EXPECT_NEAR(r.body["positions"][0][0][0].get<double>(), -0.1447, 1e-12);
    EXPECT_NEAR(r.body["positions"][0][0][1].get<double>(), -0.9141, 1e-12);
    EXPECT_NEAR(r.body["positions"][2][0][0].get<double>(), -0.1407, 1e-12);
    EXPECT_TRUE(r.body["positions"][1][0].is_null()) << r.body["positions"][1];  // not seen in frame 2
    EXPECT_EQ(r.body["positions"][1][1], Json::array({0.0, 0.0, 0.0}));
    // R.Heel is a delp1990 marker; Lab.Origin is not.
    EXPECT_EQ(r.body["in_model"], Json::array({"R.Heel"}));
    EXPECT_EQ(r.body["not_in_model"], Json::array({"Lab.Origin"}));
    EXPECT_EQ(r.body["file_units"], "mm");
    EXPECT_EQ(r.body["units"]["positions"], "m");
    EXPECT_EQ(r.body["data_rate"].get<double>(), 100.0);
    EXPECT_EQ(s.get("/api/markers?file=absent.trc", id).status, 404);
    EXPECT_EQ(s.get("/api/markers?file=../standing.trc", id).status, 400);
    EXPECT_EQ(s.get("/api/markers", id).status, 400);
}

TEST(ServerMarkers, ReadsTheGait2354WalkingTrial) {
    std::string pipelines;
    if (!referenceDir("opensim-pipelines", pipelines)) GTEST_SKIP() << "no ../shared/reference/opensim-pipelines";
    TestServer& s = testServer();
    const Reply r = s.get("/api/markers?file=subject01_walk1.trc", s.newSession());
    ASSERT_EQ(r.status, 200) << r.text.substr(0, 300);
    // 41 markers, 60 Hz; the file's first frame has R.ASIS at (617.24762, 1055.27502, 170.78198) mm.
    EXPECT_EQ(r.body["names"].size(), 41u);
    EXPECT_EQ(r.body["data_rate"].get<double>(), 60.0);
    EXPECT_GT(r.body["time"].size(), 100u);
    EXPECT_EQ(r.body["names"][0], "R.ASIS");
    EXPECT_NEAR(r.body["positions"][0][0][0].get<double>(), 0.61724762, 1e-12);
    EXPECT_NEAR(r.body["positions"][0][0][1].get<double>(), 1.05527502, 1e-12);
    // Every delp1990 marker is in the trial but the knee and ankle ones: those anatomical markers are
    // the static trial's (for scaling), taken off for walking, as gait labs do.
    std::set<std::string> expected;
    for (const auto& k : delp1990Spec().markers)
        if (k.name.rfind("R.Knee.", 0) != 0 && k.name.rfind("R.Ankle.", 0) != 0) expected.insert(k.name);
    EXPECT_EQ(r.body["in_model"].get<std::set<std::string>>(), expected);
    EXPECT_EQ(expected.size(), 15u);
}

TEST(ServerMarkers, ReadsAnUploadedTrcAndNamesItInErrors) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const std::string trc = "PathFileType\t4\t(X/Y/Z)\tx.trc\n"
                            "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames\n"
                            "50\t50\t2\t1\tm\t50\t1\t2\n"
                            "Frame#\tTime\tR.Toe.Tip\t\t\n\t\tX1\tY1\tZ1\n\n"
                            "1\t0\t0.1\t-0.9\t0.09\n2\t0.02\tNaN\tNaN\tNaN\n";
    const Reply r = s.post("/api/markers", {{"text", trc}, {"name", "toe.trc"}}, id);
    ASSERT_EQ(r.status, 200) << r.text;
    EXPECT_EQ(r.body["file"], "toe.trc");
    EXPECT_EQ(r.body["positions"][0][0], Json::array({0.1, -0.9, 0.09}));  // metres stay metres
    EXPECT_TRUE(r.body["positions"][1][0].is_null());                      // NaN: missing
    EXPECT_EQ(r.body["never_seen"], Json::array());
    // A time that goes back: the reader's error, naming the client's file name, not the temporary path.
    std::string backwards = trc;
    backwards.replace(backwards.find("2\t0.02\t"), 7, "2\t-1.0\t");
    const Reply bad = s.post("/api/markers", {{"text", backwards}, {"name", "back.trc"}}, id);
    EXPECT_EQ(bad.status, 400);
    EXPECT_NE(bad.body.value("error", "").find("back.trc:"), std::string::npos) << bad.text;
    EXPECT_EQ(bad.body.value("error", "").find("/tmp"), std::string::npos) << bad.text;
    EXPECT_EQ(s.post("/api/markers", {{"text", trc}, {"name", "toe.mot"}}, id).status, 400);
    EXPECT_EQ(s.post("/api/markers", {{"text", trc}, {"name", "toe.trc"}, {"extra", 1}}, id).status, 400);
    EXPECT_EQ(s.post("/api/markers", {{"text", 5}, {"name", "toe.trc"}}, id).status, 400);
}

TEST(ServerStatic, ServesTheWebRootAndNothingElse) {
    TestServer& s = testServer();
    const Reply index = s.get("/");
    ASSERT_EQ(index.status, 200);
    EXPECT_NE(index.text.find("<title>Sinew</title>"), std::string::npos);
    EXPECT_NE(s.get("/app.js").text.find("answer"), std::string::npos);
    for (const char* path : {"/../secret.txt", "/..%2fsecret.txt", "/%2e%2e/secret.txt", "/a/../../secret.txt",
                             "/..%5csecret.txt", "/nothing-here.js", "/link.txt"}) {
        const Reply r = s.get(path);
        EXPECT_TRUE(r.status == 400 || r.status == 404) << path << ": " << r.status;
        EXPECT_EQ(r.text.find("outside the web root"), std::string::npos) << path;
        EXPECT_TRUE(r.body.contains("error")) << path;
    }
}

TEST(ServerThreads, ConcurrentClientsAllGetAnswers) {
    TestServer& s = testServer();
    const std::string shared = s.newSession();
    std::vector<std::thread> threads;
    std::atomic<int> ok{0};
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            httplib::Client c("127.0.0.1", s.port());
            for (int i = 0; i < 10; ++i) {
                const Json body = {{"pose", {{"knee_angle_r", -10.0 * i - t}}}};
                auto r = c.Post("/api/pose", {{"X-Sinew-Session", shared}}, body.dump(), "application/json");
                if (t % 2) r = c.Patch("/api/muscles/soleus_r", {{"X-Sinew-Session", shared}},
                                       Json{{"activation", 0.1 * i}}.dump(), "application/json");
                if (r && r->status == 200) ++ok;
            }
        });
    for (auto& t : threads) t.join();
    EXPECT_EQ(ok.load(), 40);
}

TEST(ServerThreads, IdleKeepAliveConnectionsDoNotStarveOthers) {
    // Two browser tabs keep twelve connections open between requests.
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const auto start = std::chrono::steady_clock::now();
    std::vector<std::unique_ptr<httplib::Client>> idle;
    for (int i = 0; i < 12; ++i) {
        idle.push_back(std::make_unique<httplib::Client>("127.0.0.1", s.port()));
        idle.back()->set_keep_alive(true);
        auto r = idle.back()->Post("/api/pose", {{"X-Sinew-Session", id}}, "{}", "application/json");
        ASSERT_TRUE(r && r->status == 200);
    }
    httplib::Client fresh("127.0.0.1", s.port());
    auto r = fresh.Post("/api/pose", {{"X-Sinew-Session", id}}, "{}", "application/json");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(r && r->status == 200);
    EXPECT_LT(seconds, 2.0);  // none queued behind an idle connection's 5 s keep-alive
}

TEST(ServerMeshGeometry, SplitsQuadsAndFindsTheNearestPoint) {
    char name[] = "/tmp/sinew-quad-XXXXXX.vtp";
    const int fd = ::mkstemps(name, 4);
    ASSERT_GE(fd, 0);
    ::close(fd);
    std::ofstream(name) << "<?xml version=\"1.0\"?><VTKFile type=\"PolyData\"><PolyData><Piece NumberOfPoints=\"4\" NumberOfPolys=\"1\">"
                           "<Points><DataArray type=\"Float32\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 1 1 0 0 1 0</DataArray></Points>"
                           "<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">0 1 2 3</DataArray>"
                           "<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">4</DataArray></Polys></Piece></PolyData></VTKFile>";
    const server::Mesh mesh = server::readVtpMesh(name);
    ::unlink(name);
    ASSERT_EQ(mesh.triangles.size(), 2u);
    for (const auto& n : mesh.normals) EXPECT_NEAR(n[2], 1.0, 1e-15);
    auto near = server::nearestPointOnMesh(mesh, {0.25, 0.75, 0.5});  // above the face
    EXPECT_NEAR(near.distance, 0.5, 1e-15);
    EXPECT_NEAR(near.point[0], 0.25, 1e-15);
    near = server::nearestPointOnMesh(mesh, {2, 0.5, 0});  // beside an edge
    EXPECT_NEAR(near.distance, 1.0, 1e-15);
    near = server::nearestPointOnMesh(mesh, {-1, -1, 0});  // beyond a corner
    EXPECT_NEAR(near.distance, std::sqrt(2.0), 1e-15);
}

}  // namespace
}  // namespace sinew::test
