// Target server_json: the request bodies of `sinew serve` (tools/server),
// handed to the endpoints' own handlers without a socket.
//
// An input is up to four requests, each a line "METHOD /path[?query]"
// followed by its JSON body (the lines up to the next request line), e.g.
//   PATCH /api/muscles/soleus_r
//   {"parameters": {"tendon_slack_length": 0.3}}
//   POST /api/pose
//   {"pose": {"ankle_angle_r": 10}}
// They go to one session of the shipped delp1990 model: a fresh session when
// any of them may edit it, otherwise one kept untouched for the whole run
// (sessions take milliseconds to build). Every answer must be
// valid JSON (but for the model.yaml downloads) and not a 5xx; POST /api/save
// writes into a scratch folder emptied after each input. SINEW_FUZZ_VERBOSE=1
// prints each answer's status and start (to check what a seed reaches).
//
// httplib keeps its routes private and offers no way to dispatch a request
// without a connection, so the route tables are read through the one legal
// way around access control: a pointer to member named in an explicit
// template instantiation ([temp.explicit]/14 waives access checking there).
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <dirent.h>
#include <memory>
#include <regex>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>
#include <vector>

#include "fuzz_support.h"
#include "plugin/registry.h"
#include "server_state.h"

namespace {

using HandlerList = std::vector<std::pair<std::regex, httplib::Server::Handler>>;
using RouteTable = HandlerList httplib::Server::*;

template <typename Tag, RouteTable member>
struct Expose {
    friend RouteTable routes(Tag) { return member; }
};
struct GetTag { friend RouteTable routes(GetTag); };
struct PostTag { friend RouteTable routes(PostTag); };
struct PutTag { friend RouteTable routes(PutTag); };
struct PatchTag { friend RouteTable routes(PatchTag); };
struct DeleteTag { friend RouteTable routes(DeleteTag); };
template struct Expose<GetTag, &httplib::Server::get_handlers_>;
template struct Expose<PostTag, &httplib::Server::post_handlers_>;
template struct Expose<PutTag, &httplib::Server::put_handlers_>;
template struct Expose<PatchTag, &httplib::Server::patch_handlers_>;
template struct Expose<DeleteTag, &httplib::Server::delete_handlers_>;

struct Request {
    std::string method, path, query, body;
};

const std::vector<std::string> kMethods = {"GET", "POST", "PUT", "PATCH", "DELETE"};

bool isRequestLine(const std::string& line, Request& out) {
    const size_t space = line.find(' ');
    if (space == std::string::npos || line.compare(space + 1, 1, "/") != 0) return false;
    const std::string method = line.substr(0, space);
    if (std::find(kMethods.begin(), kMethods.end(), method) == kMethods.end()) return false;
    out = Request{method, line.substr(space + 1), "", ""};
    const size_t q = out.path.find('?');
    if (q != std::string::npos) {
        out.query = out.path.substr(q + 1);
        out.path.resize(q);
    }
    return true;
}

std::vector<Request> splitRequests(const std::string& text) {
    std::vector<Request> out;
    size_t at = 0;
    while (at <= text.size() && out.size() <= 4) {
        size_t end = text.find('\n', at);
        if (end == std::string::npos) end = text.size();
        const std::string line = text.substr(at, end - at);
        Request r;
        if (isRequestLine(line, r)) {
            out.push_back(r);
        } else if (!out.empty()) {
            out.back().body += line + "\n";
        }
        at = end + 1;
    }
    if (out.size() > 4) out.resize(4);
    return out;
}

// A request that may change the session's model (or the server's files).
bool mayEdit(const Request& r) {
    if (r.method == "GET") return false;
    return !(r.method == "POST" && (r.path == "/api/pose" || r.path == "/api/sweep"));
}

void emptyFolder(const std::string& folder) {
    if (DIR* d = ::opendir(folder.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name != "." && name != "..") ::unlink((folder + "/" + name).c_str());
        }
        ::closedir(d);
    }
}

struct Harness {
    std::unique_ptr<sinew::server::ServerState> state;
    std::shared_ptr<sinew::server::Session> untouched;
    std::string saveDir;

    Harness() {
        using namespace sinew;
        fuzz::loadPlugins();
        saveDir = fuzz::scratchFolder() + "/saved";
        ::mkdir(saveDir.c_str(), 0755);
        server::ServerConfig config;
        config.modelFile = fuzz::shippedModelFile("delp1990/model.yaml");
        config.saveDir = saveDir;
        config.maxSessions = 4;
        // The bone meshes, when the reference data is here: snapping a path point needs them.
        struct stat st;
        const std::string geometry = std::string(SINEW_FUZZ_REFERENCE_DIR) + "/geometry";
        if (::stat(geometry.c_str(), &st) == 0) config.geometryDirs.push_back(geometry);
        state = std::make_unique<server::ServerState>(readModelFile(config.modelFile), config);
        server::addSessionEndpoints(*state);
        server::addModelEndpoints(*state);
        server::addMeshEndpoints(*state);
        server::addPoseEndpoint(*state);
        server::addSweepEndpoint(*state);
        server::addMuscleEndpoints(*state);
        server::addJointEndpoints(*state);
        server::addSurgeryEndpoints(*state);
        server::addSaveEndpoints(*state);
        server::addMotionEndpoints(*state);
        untouched = state->sessions.create();
    }

    const HandlerList& table(const std::string& method) const {
        httplib::Server& http = state->http;
        if (method == "GET") return http.*routes(GetTag{});
        if (method == "POST") return http.*routes(PostTag{});
        if (method == "PUT") return http.*routes(PutTag{});
        if (method == "PATCH") return http.*routes(PatchTag{});
        return http.*routes(DeleteTag{});
    }

    // What httplib's dispatch_request does: the first route whose pattern matches the whole path.
    httplib::Response answer(const Request& r, const std::string& session) const {
        httplib::Request req;
        req.method = r.method;
        req.path = r.path;
        req.body = r.body;
        req.headers.emplace("Content-Type", "application/json");
        req.headers.emplace("Host", "127.0.0.1");
        req.headers.emplace("X-Sinew-Session", session);
        size_t at = 0;
        while (at < r.query.size()) {
            size_t end = r.query.find('&', at);
            if (end == std::string::npos) end = r.query.size();
            const std::string pair = r.query.substr(at, end - at);
            const size_t eq = pair.find('=');
            req.params.emplace(pair.substr(0, eq), eq == std::string::npos ? "" : pair.substr(eq + 1));
            at = end + 1;
        }
        httplib::Response res;
        res.status = 404;
        res.body = "{}";  // what the server's error handler answers an unrouted request with is JSON too
        for (const auto& [pattern, handler] : table(r.method)) {
            if (std::regex_match(req.path, req.matches, pattern)) {
                res.status = 200;
                handler(req, res);
                break;
            }
        }
        return res;
    }
};

}  // namespace

SINEW_FUZZ_TARGET(server_json) {
    static Harness harness;
    static const bool verbose = std::getenv("SINEW_FUZZ_VERBOSE") && std::string(std::getenv("SINEW_FUZZ_VERBOSE")) == "1";
    const auto requests = splitRequests(std::string(reinterpret_cast<const char*>(data), size));
    if (requests.empty()) return {};
    Outcome out;
    out.kind = Outcome::Rejected;
    out.message = "no request answered 200";
    // Evicted by the fresh sessions of earlier inputs (the store keeps the most recently used).
    if (!harness.state->sessions.find(harness.untouched->id)) harness.untouched = harness.state->sessions.create();
    std::shared_ptr<server::Session> session = harness.untouched;
    for (const auto& r : requests)
        if (mayEdit(r)) session = harness.state->sessions.create();
    for (const auto& r : requests) {
        const httplib::Response res = harness.answer(r, session->id);
        if (res.status >= 500) return {Outcome::Unclean, r.method + " " + r.path + " answered " + std::to_string(res.status) + ": " + res.body};
        if (verbose) std::fprintf(stderr, "%s %s -> %d %s\n", r.method.c_str(), r.path.c_str(), res.status, res.body.substr(0, 160).c_str());
        const bool json = res.get_header_value("Content-Type").rfind("application/json", 0) == 0;
        if ((json || res.status != 200) && nlohmann::json::parse(res.body, nullptr, false).is_discarded())
            return {Outcome::Unclean, r.method + " " + r.path + " answered with a body that is not JSON: " + res.body.substr(0, 200)};
        if (res.status == 200) out = {};
    }
    emptyFolder(harness.saveDir);
    return out;
}
