// Saving the edited model: a download, or a new file in the save folder
// (written to a temporary file and renamed by the yaml plugin; never over an
// existing file).
#include <sys/stat.h>

#include "model_file.h"
#include "plugin/registry.h"
#include "server_state.h"

namespace sinew::server {

void addSaveEndpoints(ServerState& state) {
    state.http.Get("/api/model.yaml", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        res.set_content(modelYamlText(s->current), "application/x-yaml");
        res.set_header("Content-Disposition", "attachment; filename=\"" + s->current.name + "-edited.yaml\"");
    }));

    state.http.Post("/api/save", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const std::string what = "POST /api/save";
        const Json body = parseBody(req.body);
        checkKeys(body, {"name"}, what);
        const std::string name = toText(requireField(body, "name", what), what + ": name");
        if (name.empty() || name.size() > 100) throw badRequest(what + ": name must have 1 to 100 characters");
        for (char c : name)
            if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
                throw badRequest(what + ": name '" + name.substr(0, 100) + "' may hold only letters, digits, '-' and '_'");
        auto s = requestSession(state, req);
        ModelSpec spec;
        {
            std::lock_guard<std::mutex> lock(s->mutex);
            spec = s->current;
        }
        const std::string path = state.config.saveDir + "/" + name + ".yaml";
        std::lock_guard<std::mutex> lock(state.saveMutex);
        struct stat st;
        if (::stat(path.c_str(), &st) == 0) throw HttpError(409, what + ": " + path + " exists; choose another name");
        spec.sourceFile = path;
        writeModelFile(spec, path);
        sendJson(res, {{"path", path}});
    }));
}

}  // namespace sinew::server
