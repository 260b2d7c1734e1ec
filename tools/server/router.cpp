// The Server: routes, the error policy, and the state every endpoint shares.
#include <cctype>
#include <climits>
#include <cstdlib>

#include "plugin/registry.h"
#include "server_state.h"
#include "spec/model_error.h"
#include "util/model_path.h"

namespace sinew::server {

namespace {
std::string folderOf(const std::string& file) {
    char* real = ::realpath(file.c_str(), nullptr);
    std::string path = real ? real : file;
    std::free(real);
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

// <model folder>/geometry, then --geometry, then what every command searches
// (the model folder, SINEW_GEOMETRY_PATH).
std::vector<std::string> meshFolders(const std::string& modelDir, const ModelSpec& spec, const ServerConfig& config) {
    std::vector<std::string> folders = {modelDir + "/geometry"};
    for (const auto& d : config.geometryDirs) folders.push_back(d);
    folders.push_back(modelDir);
    const auto common = geometrySearchPath(spec);
    for (size_t i = 2; i < common.size(); ++i) folders.push_back(common[i]);
    return folders;
}

// Set by the pre-routing handler on a request from an origin this server refuses (refusedOrigin).
constexpr const char* kRefusedHeader = "X-Sinew-Refused-Origin";

bool isLoopbackName(std::string host) {
    for (char& c : host) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

// The host part of a Host header: "127.0.0.1:8080" -> 127.0.0.1, "[::1]:8080" -> ::1.
std::string hostOfHeader(const std::string& header) {
    if (!header.empty() && header[0] == '[') return header.substr(1, header.find(']') - 1);
    const size_t colon = header.find(':');
    return colon == std::string::npos || header.find(':', colon + 1) != std::string::npos ? header
                                                                                          : header.substr(0, colon);
}

// Requests a page of another site can make a browser send. A server on loopback answers only requests
// naming a loopback Host: a DNS-rebinding page (evil.example resolving to 127.0.0.1) names its own.
// And a body must be declared JSON: a form or text/plain POST needs no CORS preflight, so another
// site could otherwise open sessions (evicting this user's) or run plans; a JSON body can only come
// from this page or a client that is not a browser. Every session request also needs the
// X-Sinew-Session header, which forces a preflight that this server never grants.
std::string refusedOrigin(const ServerState& state, const httplib::Request& req) {
    if (state.loopbackOnly && req.has_header("Host") && !isLoopbackName(hostOfHeader(req.get_header_value("Host"))))
        return "Host '" + req.get_header_value("Host").substr(0, 100) +
               "' is not this server's: it answers 127.0.0.1, localhost and [::1] only";
    const bool hasBody = req.has_header("Content-Length") ? req.get_header_value("Content-Length") != "0"
                                                          : req.has_header("Transfer-Encoding");
    if ((req.method == "POST" || req.method == "PUT" || req.method == "PATCH") && hasBody &&
        req.get_header_value("Content-Type").rfind("application/json", 0) != 0)
        return "the body must be sent as Content-Type: application/json, not '" +
               req.get_header_value("Content-Type").substr(0, 100) + "'";
    return "";
}

const char* statusMessage(int status) {
    switch (status) {
    case 400: return "bad request";
    case 404: return "unknown endpoint";
    case 405: return "method not allowed";
    case 413: return "request body too large";
    case 414: return "request URI too long";
    default: return "request failed";
    }
}
}  // namespace

ServerState::ServerState(ModelSpec model, ServerConfig c)
    : config(std::move(c)),
      modelDir(folderOf(config.modelFile.empty() ? model.sourceFile : config.modelFile)),
      original(std::make_shared<const ModelSpec>(std::move(model))),
      originalModel(std::make_unique<Model>(*original, sessionModelOptions())),
      sessions(original, config.maxSessions),
      meshes(meshFolders(modelDir, *original, config)) {}

std::shared_ptr<Session> requestSession(ServerState& state, const httplib::Request& req) {
    std::string id = req.get_header_value("X-Sinew-Session");
    if (id.empty() && req.has_param("session")) id = req.get_param_value("session");
    if (id.empty()) throw notFound("unknown session: name it with the X-Sinew-Session header or ?session=ID (POST /api/sessions makes one)");
    auto s = state.sessions.find(id);
    if (!s) throw notFound("unknown session '" + id.substr(0, 64) + "' (expired or never made: POST /api/sessions)");
    return s;
}

void sendJson(httplib::Response& res, const Json& body, int status) {
    res.status = status;
    // Invalid UTF-8 in a name must not throw while answering.
    res.set_content(body.dump(-1, ' ', false, Json::error_handler_t::replace), "application/json");
}

httplib::Server::Handler guarded(Handler handler) {
    return [handler](const httplib::Request& req, httplib::Response& res) {
        int status = 400;
        std::string message;
        try {
            if (req.has_header(kRefusedHeader)) {
                const std::string refused = req.get_header_value(kRefusedHeader);
                throw HttpError(refused.rfind("Host", 0) == 0 ? 403 : 415, refused);
            }
            handler(req, res);
            return;
        } catch (const HttpError& e) {
            status = e.status();
            message = e.what();
        } catch (const ModelError& e) {
            message = e.what();
        } catch (const Json::exception& e) {
            message = std::string("bad JSON value: ") + e.what();
        } catch (const std::exception& e) {
            message = e.what();
        } catch (...) {
            message = "unknown error";
        }
        res.headers.clear();
        sendJson(res, {{"error", message}}, status);
    };
}

Server::Server(ModelSpec model, ServerConfig config)
    : state_(std::make_unique<ServerState>(std::move(model), std::move(config))) {
    httplib::Server& http = state_->http;
    http.set_payload_max_length(state_->config.maxBodyBytes);
    // Headers and body go out in separate writes: without TCP_NODELAY, Nagle's
    // algorithm and the peer's delayed ACK hold each answer back by 40 ms.
    http.set_tcp_nodelay(true);
    // A browser keeps up to six connections open, each holding a pool thread
    // while idle (keep-alive): with httplib's default of 8 threads, two tabs
    // would leave requests waiting for a connection to time out.
    http.new_task_queue = [] { return new httplib::ThreadPool(32); };
    http.set_keep_alive_max_count(1000);  // a dragged slider is many requests on one connection
    // No compression: httplib compresses whatever the client accepts, and its
    // Brotli (quality 11) takes 100 ms for one 20 kB pose answer, gzip 10 ms,
    // against 3 ms to send it plain; a server on this machine gains nothing.
    // The request is httplib's own non-const object, handed to us as const.
    // A refused origin is only marked here and answered by `guarded`: pre-routing runs before httplib
    // reads the body, and answering then would leave the body in the connection, where it would be
    // parsed as the next request on that keep-alive connection.
    http.set_pre_routing_handler([state = state_.get()](const httplib::Request& req, httplib::Response&) {
        auto& headers = const_cast<httplib::Request&>(req).headers;
        headers.erase("Accept-Encoding");
        headers.erase(kRefusedHeader);  // only this server sets it
        const std::string refused = refusedOrigin(*state, req);
        if (!refused.empty()) headers.emplace(kRefusedHeader, refused);
        return httplib::Server::HandlerResponse::Unhandled;
    });
    // Errors httplib finds itself (no route, body too large) get a JSON body too.
    http.set_error_handler(httplib::Server::HandlerWithResponse([](const httplib::Request& req, httplib::Response& res) {
        if (!res.body.empty()) return httplib::Server::HandlerResponse::Unhandled;
        std::string message = statusMessage(res.status);
        if (res.status == 404) message += " " + req.method + " " + req.path.substr(0, 200);
        if (res.status == 413) message += " (the limit is 1 MiB)";
        if (res.status == 400) message += " (a POST, PUT or PATCH needs a JSON body, at least {})";
        sendJson(res, {{"error", message}}, res.status);
        return httplib::Server::HandlerResponse::Handled;
    }));
    http.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        sendJson(res, {{"error", "internal error"}}, 500);
    });
    addSessionEndpoints(*state_);
    addModelEndpoints(*state_);
    addMeshEndpoints(*state_);
    addPoseEndpoint(*state_);
    addSweepEndpoint(*state_);
    addMuscleEndpoints(*state_);
    addJointEndpoints(*state_);
    addSurgeryEndpoints(*state_);
    addSaveEndpoints(*state_);
    addMotionEndpoints(*state_);
    addMarkerEndpoints(*state_);
    addStaticFiles(*state_);  // last: it answers every other GET
}

Server::~Server() { stop(); }

bool Server::bind(const std::string& host, int port) {
    state_->loopbackOnly = isLoopbackName(host);
    return state_->http.bind_to_port(host, port);
}
int Server::bindToAnyPort(const std::string& host) {
    state_->loopbackOnly = isLoopbackName(host);
    return state_->http.bind_to_any_port(host);
}
bool Server::listenAfterBind() { return state_->http.listen_after_bind(); }
void Server::stop() {
    if (state_->http.is_running()) state_->http.stop();
}
bool Server::isRunning() const { return state_->http.is_running(); }

}  // namespace sinew::server
