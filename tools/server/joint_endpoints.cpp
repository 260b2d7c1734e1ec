// The joint editor: replace one of a joint's six functions by new knots, or
// restore the joint as loaded.
#include <cmath>

#include "model_json.h"
#include "server_state.h"

namespace sinew::server {

namespace {
constexpr size_t kMaxKnots = 200;
constexpr double kMaxTranslation = 10.0;  // m: beyond it a knot was dragged off the page

int jointIndex(const ModelSpec& spec, const std::string& name) {
    for (size_t i = 0; i < spec.joints.size(); ++i)
        if (spec.joints[i].name == name) return static_cast<int>(i);
    throw notFound("unknown joint '" + name.substr(0, 100) + "'");
}
}  // namespace

void addJointEndpoints(ServerState& state) {
    state.http.Put("/api/joints/([^/]+)/functions/([^/]+)", guarded([&state](const httplib::Request& req,
                                                                             httplib::Response& res) {
        const Json body = parseBody(req.body);
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        const std::string name = req.matches[1];
        const int j = jointIndex(s->current, name);
        const std::string indexText = req.matches[2];
        if (indexText.size() != 1 || indexText[0] < '0' || indexText[0] > '5')
            throw badRequest("joint '" + name + "': function index must be 0..5 (rotation1..3, translation1..3), got '" +
                             indexText.substr(0, 20) + "'");
        const int index = indexText[0] - '0';
        const std::string what = "joint '" + name + "' function " + indexText;
        checkKeys(body, {"x", "y"}, what);
        ModelSpec edited = s->current;
        TransformAxisSpec& t = edited.joints[j].transform[index];
        if (t.coordinate.empty()) throw badRequest(what + ": is a constant of no coordinate; it has no knots");
        const auto x = toNumberArray(requireField(body, "x", what), what + ": x");
        const auto y = toNumberArray(requireField(body, "y", what), what + ": y");
        if (x.size() != y.size()) throw badRequest(what + ": x and y need the same number of knots");
        if (x.size() < 2 || x.size() > kMaxKnots)
            throw badRequest(what + ": needs 2 to " + std::to_string(kMaxKnots) + " knots, got " + std::to_string(x.size()));
        for (size_t i = 1; i < x.size(); ++i)
            if (!(x[i] > x[i - 1]))
                throw badRequest(what + ": x must be strictly increasing, but x[" + std::to_string(i) + "] = " +
                                 Json(x[i]).dump() + " follows " + Json(x[i - 1]).dump());
        const double xs = displayScale(edited, t.coordinate, what);
        const double ys = index < 3 ? 180.0 / M_PI : 1.0;
        FunctionSpec f = t.function;
        if (!hasKnots(f.kind)) f = FunctionSpec::spline({}, {});  // a constant or line becomes a spline
        f.x.clear();
        f.y.clear();
        for (size_t i = 0; i < x.size(); ++i) {
            if (index >= 3 && std::abs(y[i]) > kMaxTranslation)
                throw badRequest(what + ": y[" + std::to_string(i) + "] is a translation of more than 10 m");
            f.x.push_back(x[i] / xs);
            f.y.push_back(y[i] / ys);
        }
        f.where = SourceLocation{"edit", 0};  // messages about it must not cite the file's line
        t.function = f;
        s->replaceCurrent(std::move(edited));
        sendJson(res, jointJson(s->current, s->current.joints[j]));
    }));

    state.http.Post("/api/joints/([^/]+)/restore", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        const std::string name = req.matches[1];
        const int j = jointIndex(s->current, name);
        const JointSpec* original = nullptr;
        for (const auto& joint : s->original->joints)
            if (joint.name == name) original = &joint;
        if (!original) throw badRequest("joint '" + name + "' is not in the model as loaded");
        ModelSpec edited = s->current;
        edited.joints[j] = *original;
        s->replaceCurrent(std::move(edited));
        sendJson(res, jointJson(s->current, s->current.joints[j]));
    }));
}

}  // namespace sinew::server
