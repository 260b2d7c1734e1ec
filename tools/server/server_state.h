// What every endpoint shares: the configuration, the loaded model, the
// sessions and the mesh cache; and the helpers that find a request's session.
#pragma once

#include <atomic>

#include <memory>
#include <mutex>
#include <string>

#include <httplib.h>

#include "http_error.h"
#include "mesh.h"
#include "server.h"
#include "session_store.h"

namespace sinew::server {

struct ServerState {
    ServerConfig config;
    std::string modelDir;                       ///< canonical folder of config.modelFile
    std::shared_ptr<const ModelSpec> original;  ///< as loaded
    std::unique_ptr<Model> originalModel;       ///< built once, shared read-only by every session
    SessionStore sessions;
    MeshCache meshes;
    std::mutex saveMutex;                       ///< one save at a time: "never overwrites" holds
    /// Bound to a loopback address: requests must then name a loopback Host (router.cpp).
    std::atomic<bool> loopbackOnly{true};
    httplib::Server http;

    ServerState(ModelSpec model, ServerConfig config);
};

/// The session a request names (header X-Sinew-Session or query ?session=); 404 if unknown.
std::shared_ptr<Session> requestSession(ServerState& state, const httplib::Request& req);

/// Sets a JSON response body.
void sendJson(httplib::Response& res, const Json& body, int status = 200);

using Handler = std::function<void(const httplib::Request&, httplib::Response&)>;
/// Wraps a handler so that every exception becomes a JSON error response
/// (HttpError: its status; bad input of any kind: 400). Nothing escapes to the server.
httplib::Server::Handler guarded(Handler handler);

/// Files a client may name: plan files in <model folder>/surgeries; motion
/// files (.mot, .sto) in the model's folder and those given with --motion;
/// marker files (.trc) in the model's folder and those given with --motion;
/// as (name, path).
std::string surgeryFolder(const ServerState& state);
std::vector<std::string> surgeryPlans(const ServerState& state);
std::vector<std::pair<std::string, std::string>> motionFiles(const ServerState& state);
std::vector<std::pair<std::string, std::string>> markerFiles(const ServerState& state);

/// A file name a client sent: non-empty, no folder parts, no "..", at most
/// 200 characters; 400 naming `what` otherwise.
void checkPlainFileName(const std::string& name, const std::string& what);

// The endpoints, one registration function per concern (router.cpp calls them).
void addSessionEndpoints(ServerState& state);
void addModelEndpoints(ServerState& state);
void addMeshEndpoints(ServerState& state);
void addPoseEndpoint(ServerState& state);
void addSweepEndpoint(ServerState& state);
void addMuscleEndpoints(ServerState& state);
void addJointEndpoints(ServerState& state);
void addSurgeryEndpoints(ServerState& state);
void addSaveEndpoints(ServerState& state);
void addMotionEndpoints(ServerState& state);
void addMarkerEndpoints(ServerState& state);
void addStaticFiles(ServerState& state);

}  // namespace sinew::server
