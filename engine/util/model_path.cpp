#include "util/model_path.h"

#include <cstdlib>
#include <sys/stat.h>
#include <unistd.h>

#include "spec/model_error.h"

namespace sinew {

namespace {
bool exists(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}
bool isDirectory(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
std::vector<std::string> splitPath(const char* env) {
    std::vector<std::string> out;
    if (!env) return out;
    std::string s(env);
    size_t start = 0;
    while (start <= s.size()) {
        size_t colon = s.find(':', start);
        if (colon == std::string::npos) colon = s.size();
        if (colon > start) out.push_back(s.substr(start, colon - start));
        start = colon + 1;
    }
    return out;
}
}  // namespace

std::string resolveModelPath(const std::string& arg) {
    if (exists(arg)) return isDirectory(arg) ? arg + "/model.yaml" : arg;
    std::vector<std::string> roots = splitPath(std::getenv("SINEW_MODEL_PATH"));
    roots.push_back(SINEW_SOURCE_MODELS_DIR);
    const bool plainName = arg.find('/') == std::string::npos && arg.find('.') == std::string::npos;
    if (plainName) {
        for (const auto& r : roots) {
            const std::string f = r + "/" + arg + "/model.yaml";
            if (exists(f)) return f;
        }
    }
    std::string tried;
    for (const auto& r : roots) tried += (tried.empty() ? "" : ", ") + r;
    throw ModelError(SourceLocation{arg, 0}, "",
                     plainName ? "no such model file, and no shipped model of that name (searched " + tried + ")"
                               : "no such model file or folder");
}

std::vector<std::string> geometrySearchPath(const ModelSpec& spec) {
    std::vector<std::string> path;
    std::string dir = spec.sourceFile;
    const size_t slash = dir.find_last_of('/');
    dir = (slash == std::string::npos) ? "." : dir.substr(0, slash);
    path.push_back(dir + "/geometry");
    path.push_back(dir);
    for (const auto& p : splitPath(std::getenv("SINEW_GEOMETRY_PATH"))) path.push_back(p);
    return path;
}

std::vector<std::string> missingMeshes(const ModelSpec& spec) {
    const auto path = geometrySearchPath(spec);
    std::vector<std::string> missing;
    for (const auto& s : spec.segments) {
        for (const auto& mesh : s.meshes) {
            bool found = false;
            for (const auto& d : path) found = found || exists(d + "/" + mesh);
            if (!found) missing.push_back(mesh);
        }
    }
    return missing;
}

}  // namespace sinew
