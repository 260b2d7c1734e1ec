// POST /api/sweep: one quantity of chosen muscles over one coordinate (the
// 1990 paper's plot maker), through engine/analysis/muscle_sweep.
#include <cmath>
#include <map>

#include "analysis/muscle_sweep.h"
#include "pose_request.h"
#include "server_state.h"

namespace sinew::server {

namespace {
constexpr int kMaxPoints = 2000;

struct Quantity {
    const char* name;
    const char* column;   // sweep table column; "moment:" and "moment_arm:" take the coordinate
    bool perCoordinate;
};
const Quantity kQuantities[] = {
    {"tendon_force", "tendon_force", false},
    {"active_fiber_force", "active_fiber_force", false},
    {"passive_fiber_force", "passive_fiber_force", false},
    {"moment", "moment:", true},
    {"length", "mt_length", false},
    {"moment_arm", "moment_arm:", true},
    {"fiber_length", "fiber_length", false},
    {"normalized_fiber_length", "normalized_fiber_length", false},
    {"tendon_length", "tendon_length", false},
    {"pennation_angle", "pennation_angle", false},
};

const char* unitOf(const std::string& q, MotionType about) {
    if (q == "moment") return about == MotionType::Rotational ? "N·m" : "N";
    if (q == "moment_arm") return about == MotionType::Rotational ? "m" : "";
    if (q == "normalized_fiber_length") return "";
    if (q == "pennation_angle") return "deg";
    if (q.find("force") != std::string::npos) return "N";
    return "m";
}

std::string muscleList(const Json& j) {
    if (j.is_string()) return j.get<std::string>();
    if (!j.is_array()) throw badRequest("POST /api/sweep: 'muscles' must be a string (\"rect_fem_r,group:hamstrings\", \"all\") or an array of names");
    std::string out;
    for (const auto& m : j) out += (out.empty() ? "" : ",") + toText(m, "POST /api/sweep: muscles");
    return out;
}
}  // namespace

void addSweepEndpoint(ServerState& state) {
    state.http.Post("/api/sweep", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const std::string what = "POST /api/sweep";
        const Json body = parseBody(req.body);
        checkKeys(body, {"x", "points", "range", "quantity", "about", "muscles", "total", "pose", "activation", "model"}, what);
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);

        const std::string which = body.contains("model") ? toText(body["model"], what + ": model") : "current";
        const Model* model = nullptr;
        if (which == "current") model = s->model.get();
        else if (which == "original") model = state.originalModel.get();
        else if (which == "postop") {
            if (!s->postop) throw badRequest(what + ": model 'postop' needs a surgery plan applied first (POST /api/surgery)");
            model = s->postop.get();
        } else throw badRequest(what + ": model must be current, original or postop, got '" + which + "'");

        const std::string xName = toText(requireField(body, "x", what), what + ": x");
        const int x = model->findCoordinate(xName);
        if (x < 0) throw badRequest(what + ": x '" + xName + "' is not an independent coordinate of the model");
        const ModelCoordinate& cx = model->coordinates()[x];
        if (cx.locked) throw badRequest(what + ": coordinate '" + xName + "' is locked");
        const int points = body.contains("points") ? toInteger(body["points"], what + ": points") : 100;
        if (points < 2 || points > kMaxPoints)
            throw badRequest(what + ": points must lie in [2, " + std::to_string(kMaxPoints) + "], got " + std::to_string(points));
        double lo = cx.rangeMin, hi = cx.rangeMax;
        if (body.contains("range")) {
            const auto r = toNumberArray(body["range"], what + ": range");
            if (r.size() != 2 || !(r[0] < r[1])) throw badRequest(what + ": range must be [min, max] with min < max");
            lo = fromDisplayUnits(cx.motion, r[0]);
            hi = fromDisplayUnits(cx.motion, r[1]);
        }

        const std::string quantity = body.contains("quantity") ? toText(body["quantity"], what + ": quantity") : "moment";
        const Quantity* qd = nullptr;
        for (const auto& q : kQuantities)
            if (quantity == q.name) qd = &q;
        if (!qd) throw badRequest(what + ": unknown quantity '" + quantity + "'");
        std::string column = qd->column;
        MotionType aboutMotion = cx.motion;
        std::string about;
        if (qd->perCoordinate) {
            about = body.contains("about") ? toText(body["about"], what + ": about") : xName;
            const int a = model->findCoordinate(about);
            if (a < 0) throw badRequest(what + ": about '" + about + "' is not an independent coordinate of the model");
            aboutMotion = model->coordinates()[a].motion;
            column += about;
        }

        const std::vector<int> muscles = model->selectMuscles(body.contains("muscles") ? muscleList(body["muscles"]) : "all");
        if (muscles.empty()) throw badRequest(what + ": no muscles selected");
        const bool total = body.contains("total") && toBool(body["total"], what + ": total");
        double override = -1;
        if (body.contains("activation")) {
            override = toFiniteNumber(body["activation"], what + ": activation");
            if (override < 0 || override > 1) throw badRequest(what + ": activation must lie in [0, 1]");
        }

        PoseGridBuilder builder(*model);
        const std::vector<double> base =
            poseFromJson(*model, body.contains("pose") ? &body["pose"] : nullptr, what + ": pose");
        for (size_t c = 0; c < base.size(); ++c) builder.set(static_cast<int>(c), base[c]);
        // The requested range's ends first, so that a refusal names the end the
        // request gave (build() checks every value, the first failing one named).
        for (double v : {lo, hi}) {
            std::vector<double> q = base;
            q[x] = v;
            model->checkPose(q);
        }
        const PoseGrid grid = builder.varyEvenly(x, lo, hi, static_cast<size_t>(points)).build();
        const PoseGrid::Axis& axis = grid.axes[0];

        // sweepMuscles takes one activation: one sweep per distinct activation.
        std::map<double, std::vector<int>> byActivation;
        for (int m : muscles) byActivation[override >= 0 ? override : s->activationOf(model->muscleName(m))].push_back(m);
        std::map<int, std::vector<double>> values;
        for (const auto& [a, group] : byActivation) {
            MuscleSweepOptions options;
            options.activation = a;
            options.threads = 1;  // a 100-pose sweep is faster than starting threads
            const MuscleSweep sweep = sweepMuscles(*model, grid, group, options);
            const int col = sweep.muscles.findColumn(column);
            if (col < 0) throw badRequest(what + ": no column " + column);
            for (size_t k = 0; k < group.size(); ++k) {
                auto& v = values[group[k]];
                for (int p = 0; p < points; ++p) v.push_back(sweep.muscles.displayNumber(p * group.size() + k, col));
            }
        }

        Json xValues = Json::array(), series = Json::array();
        for (double v : axis.values) xValues.push_back(toDisplayUnits(cx.motion, v));
        std::vector<double> sum(points, 0.0);
        for (int m : muscles) {
            series.push_back({{"name", model->muscleName(m)}, {"values", values[m]}});
            for (int p = 0; p < points; ++p) sum[p] += values[m][p];
        }
        Json y = {{"quantity", quantity}, {"unit", unitOf(quantity, aboutMotion)}};
        if (!about.empty()) y["about"] = about;
        Json out = {{"x", {{"name", xName}, {"unit", displayUnit(cx.motion)}, {"values", xValues}}},
                    {"y", y}, {"series", series}, {"model", which}};
        if (total) out["total"] = {{"values", sum}};
        sendJson(res, out);
    }));
}

}  // namespace sinew::server
