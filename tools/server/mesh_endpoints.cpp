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

bool isMeshFileName(const std::string& file) {
    return file.size() > 4 && file.compare(file.size() - 4, 4, ".vtp") == 0;
}

void addMeshEndpoints(ServerState& state) {
    state.http.Get("/api/mesh", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        if (!req.has_param("file")) throw badRequest("GET /api/mesh: missing query parameter 'file'");
        const std::string file = req.get_param_value("file");
        checkPlainFileName(file, "mesh");
        // 404 for everything the view cannot use, so that it draws a stand-in.
        if (!isMeshFileName(file)) throw notFound("mesh '" + file + "': only VTK PolyData (.vtp) meshes are read");
        std::shared_ptr<const std::string> text;
        try {
            text = state.meshes.json(file);
        } catch (const std::exception& e) {
            throw notFound(e.what());
        }
        if (!text) throw notFound("mesh '" + file + "' is not in the model's geometry/ folder, a --geometry folder or the model's folder");
        res.set_content(*text, "application/json");
    }));
}

}  // namespace sinew::server
