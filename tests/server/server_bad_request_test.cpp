// The bad-request corpus: each request must get 400, 404 or 413 with a JSON
// {"error": ...} that says what was wrong, must change nothing, and the
// server must answer normally afterwards.
#include <iterator>
#include <random>

#include <gtest/gtest.h>

#include "server_fixture.h"

namespace sinew::test {
namespace {

struct BadRequest {
    const char* name;
    const char* method;
    std::string path;
    std::string body;
    int status;
    const char* mentions;  ///< a word the message must hold ("" : any message)
    const char* contentType = "application/json";
    const char* host = nullptr;  ///< a Host header other than the client's own
};

// 400 000 nested arrays: 800 kB, under the body cap; dumping such a value (for a message) would
// recurse until the stack overflows.
std::string deepBody(const std::string& before, const std::string& after) {
    const size_t depth = 400000;
    return before + std::string(depth, '[') + std::string(depth, ']') + after;
}

std::string hugeBody() { return "{\"pose\": {}, \"pad\": \"" + std::string(2 << 20, 'x') + "\"}"; }

std::vector<BadRequest> corpus() {
    return {
        {"malformed JSON", "POST", "/api/pose", "{\"pose\": {", 400, "malformed JSON"},
        {"body not an object", "POST", "/api/pose", "[1, 2]", 400, "object"},
        {"NaN literal", "POST", "/api/pose", "{\"pose\": {\"knee_angle_r\": NaN}}", 400, "malformed"},
        {"number overflow", "POST", "/api/pose", "{\"pose\": {\"knee_angle_r\": 1e999}}", 400, ""},
        {"coordinate value of the wrong type", "POST", "/api/pose", "{\"pose\": {\"knee_angle_r\": \"sixty\"}}", 400, "knee_angle_r"},
        {"unknown coordinate", "POST", "/api/pose", "{\"pose\": {\"elbow_flexion_r\": 10}}", 400, "elbow_flexion_r"},
        {"pose out of range", "POST", "/api/pose", "{\"pose\": {\"knee_angle_r\": 500}}", 400, "unreachable"},
        {"misspelt field", "POST", "/api/pose", "{\"poses\": {}}", 400, "poses"},
        {"unknown muscle", "PATCH", "/api/muscles/biceps_r", "{\"activation\": 0.5}", 404, "biceps_r"},
        {"negative F0", "PATCH", "/api/muscles/soleus_r", "{\"parameters\": {\"max_isometric_force\": -5}}", 400, "max_isometric_force"},
        {"parameter of the wrong type", "PATCH", "/api/muscles/soleus_r", "{\"parameters\": {\"tendon_slack_length\": \"long\"}}", 400, "tendon_slack_length"},
        {"unknown parameter", "PATCH", "/api/muscles/soleus_r", "{\"parameters\": {\"stiffness\": 1}}", 400, "stiffness"},
        {"activation above 1", "PATCH", "/api/muscles/soleus_r", "{\"activation\": 2}", 400, "activation"},
        {"path of one point", "PATCH", "/api/muscles/soleus_r", "{\"path\": [{\"segment\": \"tibia_r\", \"location\": [0, 0, 0]}]}", 400, "path"},
        {"path point on an unknown segment", "PATCH", "/api/muscles/soleus_r",
         "{\"path\": [{\"segment\": \"tibia_r\", \"location\": [0,0,0]}, {\"segment\": \"humerus\", \"location\": [0,0,0]}]}", 400, "humerus"},
        {"non-monotonic knots", "PUT", "/api/joints/knee_r/functions/3", "{\"x\": [0, -10, -20], \"y\": [0, 0, 0]}", 400, "increasing"},
        {"knots of unequal length", "PUT", "/api/joints/knee_r/functions/3", "{\"x\": [-20, -10, 0], \"y\": [0, 0]}", 400, "same number"},
        {"knot dragged off the page", "PUT", "/api/joints/knee_r/functions/3", "{\"x\": [-120, 0, 10], \"y\": [0, 1e9, 0]}", 400, "10 m"},
        {"point dragged off the page", "PATCH", "/api/muscles/soleus_r",
         "{\"path\": [{\"segment\": \"tibia_r\", \"location\": [0,0,0]}, {\"segment\": \"calcn_r\", \"location\": [0,1e6,0]}]}", 400, "10 m"},
        {"F0 message names no file line", "PATCH", "/api/muscles/soleus_r", "{\"parameters\": {\"max_isometric_force\": 0}}", 400, "muscle 'soleus_r': max_isometric_force"},
        {"unknown joint", "PUT", "/api/joints/elbow_r/functions/0", "{\"x\": [0, 1], \"y\": [0, 1]}", 404, "elbow_r"},
        {"function index out of range", "PUT", "/api/joints/knee_r/functions/9", "{\"x\": [0, 1], \"y\": [0, 1]}", 400, "0..5"},
        {"sweep without x", "POST", "/api/sweep", "{\"muscles\": \"soleus_r\"}", 400, "'x'"},
        {"huge points count", "POST", "/api/sweep", "{\"x\": \"knee_angle_r\", \"points\": 100000000}", 400, "points"},
        {"unknown quantity", "POST", "/api/sweep", "{\"x\": \"knee_angle_r\", \"quantity\": \"power\"}", 400, "power"},
        {"unknown muscle in a sweep", "POST", "/api/sweep", "{\"x\": \"knee_angle_r\", \"muscles\": \"nobody_r\"}", 400, "nobody_r"},
        {"postop without a plan", "POST", "/api/sweep", "{\"x\": \"knee_angle_r\", \"model\": \"postop\"}", 400, "surgery"},
        {"sweep range outside the coordinate's", "POST", "/api/sweep", "{\"x\": \"knee_angle_r\", \"range\": [-300, 0]}", 400, "unreachable"},
        {"plan outside the surgeries folder", "POST", "/api/surgery", "{\"plan\": \"../model.yaml\"}", 400, "plain file name"},
        {"malformed plan text", "POST", "/api/surgery", "{\"text\": \"sinew_surgery_plan: 1\\nname: x\\noperations: [{op: bogus}]\"}", 400, "bogus"},
        {"save name with a folder", "POST", "/api/save", "{\"name\": \"../evil\"}", 400, "letters"},
        {"mesh path traversal", "GET", "/api/mesh?file=..%2F..%2Fmodel.yaml", "", 400, "plain file name"},
        {"motion that is not one", "POST", "/api/motion", "{\"text\": \"garbage\", \"name\": \"x.mot\"}", 400, "x.mot"},
        {"marker file that is not one", "POST", "/api/markers", "{\"text\": \"garbage\", \"name\": \"x.trc\"}", 400, "x.trc"},
        {"marker file path traversal", "GET", "/api/markers?file=..%2Fmodel.yaml", "", 400, "plain file name"},
        {"snap of a point that does not exist", "POST", "/api/muscles/soleus_r/snap", "{\"point\": 99}", 400, "99"},
        {"static path traversal", "GET", "/..%2f..%2f..%2fetc%2fpasswd", "", 400, ".."},
        {"unknown endpoint", "GET", "/api/nothing", "", 404, "unknown endpoint"},
        {"unknown method", "DELETE", "/api/model", "", 404, "unknown endpoint"},
        {"body too large", "POST", "/api/pose", hugeBody(), 413, "1 MiB"},
        {"deeply nested value in a field", "POST", "/api/pose", deepBody("{\"pose\": {\"knee_angle_r\": ", "}}"), 400, "deeper"},
        {"deeply nested body", "PATCH", "/api/muscles/soleus_r", deepBody("{\"parameters\": ", "}"), 400, "deeper"},
        {"a 100 kB field name", "POST", "/api/pose", "{\"" + std::string(100000, 'k') + "\": 1}", 400, "unknown field"},
        {"a form post (no CORS preflight from another site)", "POST", "/api/sessions", "a=1", 415, "application/json",
         "application/x-www-form-urlencoded"},
        {"a text/plain post", "POST", "/api/surgery", "{\"plan\": \"hamstring-lengthening.yaml\"}", 415, "application/json", "text/plain"},
        {"a DNS-rebinding Host", "GET", "/api/model", "", 403, "evil.example", "application/json", "evil.example:8080"},
    };
}

TEST(ServerBadRequests, EachGetsAnErrorAndTheServerKeepsAnswering) {
    TestServer& s = testServer();
    const std::string id = s.newSession();
    const Json modelBefore = s.get("/api/model", id).body;
    ASSERT_FALSE(modelBefore.is_null());
    const auto cases = corpus();
    ASSERT_GE(cases.size(), 15u);
    for (const auto& c : cases) {
        httplib::Headers extra;
        if (c.host) extra.emplace("Host", c.host);
        const Reply r = s.send(c.method, c.path, c.body, id, c.contentType, extra);
        EXPECT_LT(r.text.size(), 2000u) << c.name << ": an error message must not echo the request";
        EXPECT_EQ(r.status, c.status) << c.name << ": " << r.text.substr(0, 300);
        ASSERT_TRUE(r.body.is_object() && r.body.contains("error")) << c.name << ": " << r.text.substr(0, 300);
        const std::string message = r.body["error"];
        EXPECT_FALSE(message.empty()) << c.name;
        EXPECT_NE(message.find(c.mentions), std::string::npos) << c.name << ": " << message;
        // Still answering, and the session is as it was.
        const Reply after = s.get("/api/model", id);
        ASSERT_EQ(after.status, 200) << "after " << c.name;
        EXPECT_EQ(after.body, modelBefore) << "after " << c.name;
    }
}

TEST(ServerBadRequests, UnknownSessionIs404) {
    TestServer& s = testServer();
    for (const char* path : {"/api/model", "/api/model.yaml"}) {
        const Reply r = s.get(path, "not-a-session");
        EXPECT_EQ(r.status, 404) << path;
        EXPECT_NE(r.body.value("error", "").find("unknown session"), std::string::npos);
    }
    const Reply p = s.post("/api/pose", Json::object(), "not-a-session");
    EXPECT_EQ(p.status, 404);
}

}  // namespace
}  // namespace sinew::test

namespace sinew::test {
namespace {

// Valid requests with one field at a time replaced by a value of another type
// or an extreme: every answer must be a JSON success or a 4xx error with a
// message, never a crash, a hang or a 500.
Json randomValue(std::mt19937& rng) {
    static const Json values[] = {nullptr, true, 0, -1, 1, 3, 1e300, -1e300, 2147483648.0, -0.0, 1e-320, "", "all",
                                  "knee_angle_r", "group:", "../../x", std::string(5000, 'a'), Json::array(),
                                  Json::array({1, 2}), Json::array({"a"}), Json::object(), Json{{"knee_angle_r", "x"}},
                                  Json{{"knee_angle_r", 1e9}}, 100000, -100000, 0.5};
    return values[std::uniform_int_distribution<size_t>(0, std::size(values) - 1)(rng)];
}

TEST(ServerBadRequests, MutatedRequestsNeverBreakTheServer) {
    TestServer& s = testServer();
    struct Endpoint {
        const char* method;
        const char* path;
        Json body;
    };
    const std::vector<Endpoint> endpoints = {
        {"POST", "/api/pose", {{"pose", {{"knee_angle_r", -30}, {"hip_flexion_r", 10}}}}},
        {"POST", "/api/sweep", {{"x", "knee_angle_r"}, {"points", 50}, {"quantity", "moment"}, {"about", "knee_angle_r"},
                                {"muscles", "group:knee_extensors"}, {"total", true}, {"pose", {{"hip_flexion_r", 30}}},
                                {"activation", 0.5}, {"range", {-90, 0}}, {"model", "current"}}},
        {"PATCH", "/api/muscles/soleus_r", {{"parameters", {{"tendon_slack_length", 0.26}, {"pennation_angle", 20}}},
                                            {"activation", 0.7}, {"rigid_tendon", false}}},
        {"PUT", "/api/joints/knee_r/functions/4", {{"x", {-120, -60, 0}}, {"y", {-0.42, -0.40, -0.396}}}},
        {"POST", "/api/muscles/rect_fem_r/snap", {{"point", 1}}},
        {"POST", "/api/surgery", {{"plan", "hamstring-lengthening.yaml"}}},
        {"POST", "/api/motion", {{"text", "time\tknee_angle_r\n0\t0\n1\t-1\n"}, {"name", "m.mot"}}},
        {"POST", "/api/markers", {{"text", "PathFileType\t4\t(X/Y/Z)\tm.trc\nDataRate\tCameraRate\tNumFrames\tNumMarkers\t"
                                            "Units\n60\t60\t1\t1\tmm\nFrame#\tTime\tR.Heel\n\t\tX1\tY1\tZ1\n1\t0\t1\t2\t3\n"},
                                   {"name", "m.trc"}}},
        {"POST", "/api/save", {{"name", "fuzzed"}}},
    };
    std::mt19937 rng(8);
    int answered = 0;
    for (const auto& e : endpoints) {
        const std::string id = s.newSession();
        for (int trial = 0; trial < 40; ++trial) {
            Json body = e.body;
            std::vector<Json*> slots;
            for (auto& [key, value] : body.items()) {
                slots.push_back(&value);
                if (value.is_object())
                    for (auto& [k2, v2] : value.items()) slots.push_back(&v2);
            }
            *slots[std::uniform_int_distribution<size_t>(0, slots.size() - 1)(rng)] = randomValue(rng);
            if (trial % 7 == 0) body[std::string("extra")] = 1;
            const Reply r = s.send(e.method, e.path, body.dump(), id);
            ASSERT_TRUE(r.status == 200 || r.status == 400 || r.status == 404 || r.status == 409)
                << e.method << " " << e.path << " " << body.dump().substr(0, 200) << " -> " << r.status << " " << r.text.substr(0, 200);
            if (r.status != 200) {
                ASSERT_TRUE(r.body.is_object() && r.body.contains("error")) << r.text.substr(0, 200);
                EXPECT_FALSE(r.body["error"].get<std::string>().empty());
            }
            ++answered;
        }
        EXPECT_EQ(s.get("/api/model", id).status, 200) << "after fuzzing " << e.path;
    }
    EXPECT_EQ(answered, 360);
}

}  // namespace
}  // namespace sinew::test
