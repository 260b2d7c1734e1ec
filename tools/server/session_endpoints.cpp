// POST /api/sessions, GET /api/model and the lists of files a client may open.
#include <algorithm>
#include <dirent.h>

#include "model_json.h"
#include "server_state.h"

namespace sinew::server {

namespace {
bool endsWith(const std::string& s, const char* ext) {
    const std::string e(ext);
    return s.size() > e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

std::vector<std::string> filesIn(const std::string& folder, std::initializer_list<const char*> exts) {
    std::vector<std::string> out;
    DIR* d = ::opendir(folder.c_str());
    if (!d) return out;
    while (dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name.empty() || name[0] == '.') continue;
        for (const char* ext : exts)
            if (endsWith(name, ext)) out.push_back(name);
    }
    ::closedir(d);
    std::sort(out.begin(), out.end());
    return out;
}
}  // namespace

std::string surgeryFolder(const ServerState& state) { return state.modelDir + "/surgeries"; }

std::vector<std::string> surgeryPlans(const ServerState& state) {
    return filesIn(surgeryFolder(state), {".yaml", ".yml"});
}

namespace {
// Files of the model's folder that end in one of `exts`, then the --motion
// files `given` accepts, by plain name (the first of a name wins).
std::vector<std::pair<std::string, std::string>> listedFiles(const ServerState& state,
                                                             std::initializer_list<const char*> exts,
                                                             bool (*given)(const std::string& path)) {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& name : filesIn(state.modelDir, exts)) out.push_back({name, state.modelDir + "/" + name});
    for (const auto& path : state.config.motionFiles) {
        if (!given(path)) continue;
        const size_t slash = path.find_last_of('/');
        const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
        if (std::none_of(out.begin(), out.end(), [&](const auto& p) { return p.first == name; }))
            out.push_back({name, path});
    }
    return out;
}
bool isMarkerFile(const std::string& path) { return endsWith(path, ".trc"); }
}  // namespace

// A --motion file is a motion unless it is a .trc: those are marker files,
// played beside a motion. Any other name given with --motion stays a motion,
// as before, for the motion reader to judge.
std::vector<std::pair<std::string, std::string>> motionFiles(const ServerState& state) {
    return listedFiles(state, {".mot", ".sto"}, [](const std::string& path) { return !isMarkerFile(path); });
}

std::vector<std::pair<std::string, std::string>> markerFiles(const ServerState& state) {
    return listedFiles(state, {".trc"}, isMarkerFile);
}

void addSessionEndpoints(ServerState& state) {
    state.http.Post("/api/sessions", guarded([&state](const httplib::Request&, httplib::Response& res) {
        auto s = state.sessions.create();
        sendJson(res, {{"session", s->id}});
    }));
}

void addModelEndpoints(ServerState& state) {
    state.http.Get("/api/model", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        auto s = requestSession(state, req);
        ModelListing listing;
        listing.surgeries = surgeryPlans(state);
        for (const auto& m : motionFiles(state)) listing.motions.push_back(m.first);
        for (const auto& m : markerFiles(state)) listing.markerFiles.push_back(m.first);
        std::lock_guard<std::mutex> lock(s->mutex);
        sendJson(res, modelJson(*s, state.meshes, listing));
    }));
}

}  // namespace sinew::server
