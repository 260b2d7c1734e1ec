// POST /api/pose: segment poses and muscle paths at a pose, for the view
// (called at every slider step: one setPose, then a pass over each muscle).
#include <cmath>

#include "analysis/muscle_state.h"
#include "pose_request.h"
#include "server_state.h"

namespace sinew::server {

std::vector<double> poseFromJson(const Model& model, const Json* pose, const std::string& what) {
    std::vector<double> q = model.defaultPose();
    if (!pose || pose->is_null()) return q;
    if (!pose->is_object()) throw badRequest(what + ": 'pose' must be an object of coordinate: value");
    for (auto it = pose->begin(); it != pose->end(); ++it) {
        const int i = model.findCoordinate(it.key());
        if (i < 0)
            throw badRequest(what + ": '" + it.key() + "' is not an independent coordinate of the model" +
                             (model.spec().findCoordinate(it.key()) ? " (it follows another coordinate)" : ""));
        const ModelCoordinate& c = model.coordinates()[i];
        const double v = fromDisplayUnits(c.motion, toFiniteNumber(it.value(), what + ": " + it.key()));
        if (c.locked && std::abs(v - c.defaultValue) > 1e-9)
            throw badRequest(what + ": coordinate '" + c.name + "' is locked at its default");
        q[i] = v;
    }
    model.checkPose(q);
    return q;
}

Json poseJson(const Session& s, const std::vector<double>& q) {
    const Model& model = *s.model;
    GeometryWorkspace& ws = *s.workspace;
    ws.setPose(q);
    Json segments = Json::object();
    std::array<double, 9> R;
    std::array<double, 3> p;
    for (const auto& seg : s.current.segments) {
        ws.segmentPose(seg.name, R, p);
        segments[seg.name] = {{"R", R}, {"p", p}};
    }
    Json muscles = Json::object();
    // Length and equilibrium only: the view draws no moment arms.
    MuscleStateOptions options;
    options.momentArms = false;
    MuscleState state;
    for (int k = 0; k < model.numMuscles(); ++k) {
        const MuscleSpec& spec = s.current.muscles[k];
        std::vector<int> indices;
        const auto points = ws.activePointsInGround(k, &indices);
        options.activation = s.activationOf(spec.name);
        calcMuscleState(model, ws, k, options, state);
        const double length = state.musculotendonLength;
        const MuscleEquilibrium& e = state.equilibrium;
        // Wrap tangent points are not points of the path: no name, index -1.
        Json names = Json::array();
        for (int i : indices) names.push_back(i >= 0 ? spec.path[i].name : std::string());
        muscles[model.muscleName(k)] = {{"points", points},
                                        {"point_names", names},
                                        {"point_indices", indices},
                                        {"length", length},
                                        {"tendon_force", e.tendonForce},
                                        {"active_fiber_force", e.activeFiberForce},
                                        {"passive_fiber_force", e.passiveFiberForce},
                                        {"normalized_fiber_length", e.normalizedFiberLength}};
    }
    return {{"segments", segments}, {"muscles", muscles}, {"units", {{"lengths", "m"}, {"forces", "N"}}}};
}

void addPoseEndpoint(ServerState& state) {
    state.http.Post("/api/pose", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const Json body = parseBody(req.body);
        checkKeys(body, {"pose"}, "POST /api/pose");
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        const auto q = poseFromJson(*s->model, body.contains("pose") ? &body["pose"] : nullptr, "POST /api/pose");
        sendJson(res, poseJson(*s, q));
    }));
}

}  // namespace sinew::server
