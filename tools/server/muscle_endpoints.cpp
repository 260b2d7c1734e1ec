// The muscle editor: PATCH a muscle, restore it, snap a path point to bone.
// Every edit is made on a copy of the session's spec and checked before it
// replaces the session's: a refused edit changes nothing. An edit of values
// only (parameters, point locations) changes the model in place; any other is
// rebuilt (Session::editMuscle).
#include <cmath>

#include "model_json.h"
#include "server_state.h"

namespace sinew::server {

namespace {
int muscleIndex(const ModelSpec& spec, const std::string& name) {
    for (size_t i = 0; i < spec.muscles.size(); ++i)
        if (spec.muscles[i].name == name) return static_cast<int>(i);
    throw notFound("unknown muscle '" + name.substr(0, 100) + "'");
}
}  // namespace

void addMuscleEndpoints(ServerState& state) {
    state.http.Patch("/api/muscles/([^/]+)", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const Json body = parseBody(req.body);
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        const std::string name = req.matches[1];
        const int m = muscleIndex(s->current, name);
        ModelSpec edited = s->current;
        applyMusclePatch(edited, edited.muscles[m], body);
        double activation = s->activationOf(name);
        if (body.contains("activation")) {
            activation = toFiniteNumber(body["activation"], "muscle '" + name + "': activation");
            if (activation < 0 || activation > 1)
                throw badRequest("muscle '" + name + "': activation must lie in [0, 1], got " + body["activation"].dump());
        }
        const bool rebuild = body.contains("parameters") || body.contains("path") || body.contains("rigid_tendon");
        if (rebuild) s->editMuscle(m, edited.muscles[m]);
        s->activation[name] = activation;
        sendJson(res, muscleJson(s->current, s->current.muscles[m], activation));
    }));

    state.http.Post("/api/muscles/([^/]+)/restore", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        const std::string name = req.matches[1];
        const int m = muscleIndex(s->current, name);
        const MuscleSpec* original = s->original->findMuscle(name);
        if (!original) throw badRequest("muscle '" + name + "' is not in the model as loaded");
        s->editMuscle(m, *original);
        s->activation.erase(name);
        sendJson(res, muscleJson(s->current, s->current.muscles[m], 1.0));
    }));

    state.http.Post("/api/muscles/([^/]+)/snap", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const Json body = parseBody(req.body);
        checkKeys(body, {"point"}, "snap");
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        const std::string name = req.matches[1];
        const int m = muscleIndex(s->current, name);
        const std::string what = "muscle '" + name + "': snap";
        const int index = toInteger(requireField(body, "point", what), what + ": point");
        const auto& path = s->current.muscles[m].path;
        if (index < 0 || index >= static_cast<int>(path.size()))
            throw badRequest(what + ": point " + std::to_string(index) + " is not in 0.." + std::to_string(path.size() - 1));
        const PathPointSpec& point = path[index];
        if (point.kind == PathPointKind::Moving)
            throw badRequest(what + ": point '" + point.name + "' moves with its coordinate and has no fixed location");
        const SegmentSpec* segment = s->current.findSegment(point.segment);
        NearestPoint best;
        std::string meshFile;
        if (segment)
            for (const auto& file : segment->meshes) {
                if (file.find('/') != std::string::npos || !isMeshFileName(file)) continue;
                auto mesh = state.meshes.find(file);
                if (!mesh) continue;
                const NearestPoint n = nearestPointOnMesh(*mesh, point.location);
                if (n.distance >= 0 && (best.distance < 0 || n.distance < best.distance)) {
                    best = n;
                    meshFile = file;
                }
            }
        if (best.distance < 0)
            throw badRequest(what + ": segment '" + point.segment + "' has no bone-surface mesh available");
        MuscleSpec edited = s->current.muscles[m];
        edited.path[index].location = best.point;
        s->editMuscle(m, edited);
        sendJson(res, {{"location", best.point}, {"distance", best.distance}, {"mesh", meshFile},
                       {"muscle", muscleJson(s->current, s->current.muscles[m], s->activationOf(name))}});
    }));
}

}  // namespace sinew::server
