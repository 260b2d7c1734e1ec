// The front end's files, from the web root only: every path is canonicalized
// and must stay inside the canonical web root (no "..", no symlink out).
#include <climits>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

#include "server_state.h"

namespace sinew::server {

namespace {
std::string canonical(const std::string& path) {
    char* real = ::realpath(path.c_str(), nullptr);
    if (!real) return "";
    std::string out = real;
    std::free(real);
    return out;
}

const char* mimeType(const std::string& path) {
    static const std::pair<const char*, const char*> types[] = {
        {".html", "text/html; charset=utf-8"}, {".js", "text/javascript; charset=utf-8"},
        {".mjs", "text/javascript; charset=utf-8"}, {".css", "text/css; charset=utf-8"},
        {".json", "application/json"}, {".svg", "image/svg+xml"}, {".png", "image/png"},
        {".jpg", "image/jpeg"}, {".ico", "image/x-icon"}, {".woff2", "font/woff2"},
        {".woff", "font/woff"}, {".wasm", "application/wasm"}, {".map", "application/json"},
        {".txt", "text/plain; charset=utf-8"}};
    for (const auto& [ext, type] : types) {
        const std::string e(ext);
        if (path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0) return type;
    }
    return "application/octet-stream";
}
}  // namespace

/// The file under `root` that request path `path` names, or "" (404); 400 for
/// paths that try to leave it.
std::string staticFilePath(const std::string& root, const std::string& path) {
    if (path.find("..") != std::string::npos || path.find('\\') != std::string::npos ||
        path.find('\0') != std::string::npos)
        throw badRequest("refused path '" + path.substr(0, 100) + "': no '..' or '\\' in file paths");
    const std::string base = canonical(root);
    if (base.empty()) return "";
    std::string rel = path.empty() || path == "/" ? "/index.html" : path;
    if (rel.back() == '/') rel += "index.html";
    const std::string file = canonical(base + rel);
    if (file.empty() || file.compare(0, base.size() + 1, base + "/") != 0) return "";
    struct stat st;
    if (::stat(file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return "";
    return file;
}

void addStaticFiles(ServerState& state) {
    state.http.Get("/api/.*", guarded([](const httplib::Request& req, httplib::Response&) {
        throw notFound("unknown endpoint GET " + req.path.substr(0, 200));
    }));
    state.http.Get(".*", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        if (state.config.webRoot.empty()) throw notFound("no web root: this server serves the API only");
        const std::string file = staticFilePath(state.config.webRoot, req.path);
        if (file.empty()) {
            if (req.path == "/" || req.path == "/index.html")
                throw notFound("the front end is not built in " + state.config.webRoot +
                               " (tools/setup builds it; or pass --web-root DIR)");
            throw notFound("no such file: " + req.path.substr(0, 200));
        }
        std::ifstream in(file, std::ios::binary);
        std::ostringstream content;
        content << in.rdbuf();
        if (!in.good() && !in.eof()) throw notFound("cannot read " + req.path.substr(0, 200));
        res.set_content(content.str(), mimeType(file));
        res.set_header("Cache-Control", "no-cache");
    }));
}

}  // namespace sinew::server
