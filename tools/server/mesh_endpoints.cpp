// GET /api/mesh?file=NAME: a bone surface for the view.
#include "server_state.h"

namespace sinew::server {

void checkPlainFileName(const std::string& name, const std::string& what) {
    if (name.empty()) throw badRequest(what + ": empty file name");
    if (name.size() > 200) throw badRequest(what + ": file name too long");
    if (name.find('/') != std::string::npos || name.find('\\') != std::string::npos ||
        name.find("..") != std::string::npos || name.find('\0') != std::string::npos || name[0] == '.')
        throw badRequest(what + ": '" + name.substr(0, 64) + "' must be a plain file name (no folders, no '..')");
}

void addMeshEndpoints(ServerState& state) {
    state.http.Get("/api/mesh", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        if (!req.has_param("file")) throw badRequest("GET /api/mesh: missing query parameter 'file'");
        const std::string file = req.get_param_value("file");
        checkPlainFileName(file, "mesh");
        auto text = state.meshes.json(file);
        if (!text) throw notFound("mesh '" + file + "' is not in the model's geometry/ folder or a --geometry folder");
        res.set_content(*text, "application/json");
    }));
}

}  // namespace sinew::server
