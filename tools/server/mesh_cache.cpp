#include <cmath>
#include <cstdio>
#include <sys/stat.h>

#include <nlohmann/json.hpp>

#include "mesh.h"

namespace sinew::server {

std::string MeshCache::locate(const std::string& file) const {
    for (const auto& folder : folders_) {
        const std::string path = folder + "/" + file;
        struct stat st;
        if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode)) return path;
    }
    return "";
}

std::shared_ptr<const Mesh> MeshCache::find(const std::string& file) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = meshes_.find(file);
        if (it != meshes_.end()) return it->second;
    }
    const std::string path = locate(file);
    if (path.empty()) return nullptr;
    // Read outside the lock; two first readers of one file both read it, harmlessly.
    auto mesh = std::make_shared<const Mesh>(readVtpMesh(path));
    std::lock_guard<std::mutex> lock(mutex_);
    return meshes_.emplace(file, mesh).first->second;
}

namespace {
// Seven significant digits for positions (micrometres on a bone) and four for
// normals are finer than a screen shows, and keep the text small.
void appendNumbers(std::string& out, const char* key, const std::vector<std::array<double, 3>>& v, const char* format) {
    out += "\"";
    out += key;
    out += "\":[";
    char buf[32];
    for (size_t i = 0; i < v.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            std::snprintf(buf, sizeof buf, format, std::isfinite(v[i][k]) ? v[i][k] : 0.0);
            if (i || k) out += ',';
            out += buf;
        }
    out += "]";
}
}  // namespace

std::shared_ptr<const std::string> MeshCache::json(const std::string& file) {
    {
        std::lock_guard<std::mutex> lock(mutex_);
        auto it = json_.find(file);
        if (it != json_.end()) return it->second;
    }
    auto mesh = find(file);
    if (!mesh) return nullptr;
    std::string out = "{\"file\":" + nlohmann::json(file).dump() + ",\"units\":\"m\",\"frame\":\"segment\",";
    appendNumbers(out, "positions", mesh->positions, "%.7g");
    out += ",";
    appendNumbers(out, "normals", mesh->normals, "%.4g");
    out += ",\"triangles\":[";
    for (size_t i = 0; i < mesh->triangles.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            if (i || k) out += ',';
            out += std::to_string(mesh->triangles[i][k]);
        }
    out += "]}";
    auto text = std::make_shared<const std::string>(std::move(out));
    std::lock_guard<std::mutex> lock(mutex_);
    return json_.emplace(file, text).first->second;
}

}  // namespace sinew::server
