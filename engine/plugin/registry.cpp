#include "plugin/registry.h"

#include <algorithm>
#include <cstdlib>
#include <dirent.h>
#include <dlfcn.h>
#include <sys/stat.h>
#include <unistd.h>

#include "spec/model_error.h"

namespace sinew {

const char* toString(PluginKind kind) {
    switch (kind) {
        case PluginKind::ModelImporter: return "model importer";
        case PluginKind::MuscleModel: return "muscle model";
        case PluginKind::Analysis: return "analysis";
        case PluginKind::Writer: return "writer";
    }
    return "?";
}

DiagnosticPolicy ImportOptions::policy() const {
    DiagnosticPolicy p = diagnostics;
    if (warning) p.setActionForWarnings([sink = warning](const Diagnostic& d) { sink(d.str()); });
    return p;
}

void ImportOptions::warn(const Diagnostic& d) const { policy().warning(d); }

ModelSpec ModelImporter::readOverlay(const std::string& path, ModelSpec, const ImportOptions&) const {
    throw PluginError("'" + path + "' cannot be a muscle overlay: its format has no overlays (use a .yaml file)");
}

void ModelImporter::write(const ModelSpec&, const std::string& path) const {
    throw PluginError("this format cannot be written: " + path);
}

PluginRegistry& PluginRegistry::instance() {
    static PluginRegistry registry;
    return registry;
}

void PluginRegistry::add(PluginEntry e) {
    if (e.name.empty())
        throw PluginError(std::string("a ") + toString(e.kind) + " plugin has an empty name" +
                          (loadingLibrary.empty() ? "" : " (in " + loadingLibrary + ")"));
    if (find(e.kind, e.name))
        throw PluginError(std::string("duplicate ") + toString(e.kind) + " plugin name '" + e.name + "'" +
                          (loadingLibrary.empty() ? "" : " (in " + loadingLibrary + ")"));
    const bool hasFactory = (e.kind == PluginKind::ModelImporter && e.importer) ||
                            (e.kind == PluginKind::Writer && (e.writer || e.plotter)) ||
                            (e.kind == PluginKind::MuscleModel && e.muscleModel) ||
                            (e.kind == PluginKind::Analysis && e.analysis);
    if (!hasFactory)
        throw PluginError(std::string(toString(e.kind)) + " plugin '" + e.name + "' has no factory");
    for (auto& x : e.extensions)
        std::transform(x.begin(), x.end(), x.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.library.empty()) e.library = loadingLibrary;
    entries_.push_back(std::move(e));
}

const PluginEntry* PluginRegistry::find(PluginKind kind, const std::string& name) const {
    for (const auto& e : entries_)
        if (e.kind == kind && e.name == name) return &e;
    return nullptr;
}

namespace {
std::string lowerExtension(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
    std::string ext = path.substr(dot);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    return ext;
}

// `plots`: among Writer entries, look only at plot writers (true) or table writers (false).
const PluginEntry* byExtension(const std::vector<PluginEntry>& entries, PluginKind kind,
                               const std::string& path, std::string& known, bool plots = false) {
    const std::string ext = lowerExtension(path);
    for (const auto& e : entries) {
        if (e.kind != kind) continue;
        if (kind == PluginKind::Writer && (plots ? !e.plotter : !e.writer)) continue;
        for (const auto& x : e.extensions) {
            known += (known.empty() ? "" : ", ") + x;
            if (x == ext) return &e;
        }
    }
    return nullptr;
}

bool isDirectory(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}
}  // namespace

const ModelImporter& PluginRegistry::importerFor(const std::string& path) const {
    std::string known;
    if (const auto* e = byExtension(entries_, PluginKind::ModelImporter, path, known)) return *e->importer;
    throw PluginError("no model importer for '" + path + "' (known extensions: " +
                      (known.empty() ? "none; were the plugins loaded?" : known) + ")");
}

const TableWriter& PluginRegistry::writerFor(const std::string& path) const {
    std::string known;
    if (const auto* e = byExtension(entries_, PluginKind::Writer, path, known)) return *e->writer;
    throw PluginError("no writer for '" + path + "' (known extensions: " +
                      (known.empty() ? "none; were the plugins loaded?" : known) + ")");
}

const PlotWriter& PluginRegistry::plotterFor(const std::string& path) const {
    std::string known;
    if (const auto* e = byExtension(entries_, PluginKind::Writer, path, known, true)) return *e->plotter;
    throw PluginError("no plot writer for '" + path + "' (known extensions: " +
                      (known.empty() ? "none; were the plugins loaded?" : known) + ")");
}

const MuscleModelFactory& PluginRegistry::muscleModel(const std::string& name) const {
    if (const auto* e = find(PluginKind::MuscleModel, name)) return *e->muscleModel;
    std::string known;
    for (const auto& e : entries_)
        if (e.kind == PluginKind::MuscleModel) known += (known.empty() ? "" : ", ") + e.name;
    throw PluginError("no muscle model named '" + name + "' (known: " +
                      (known.empty() ? "none; were the plugins loaded?" : known) + ")");
}

int PluginRegistry::loadFrom(const std::vector<std::string>& folders) {
    int count = 0;
    for (const auto& folder : folders) {
        DIR* dir = ::opendir(folder.c_str());
        if (!dir) continue;  // a search-path folder that does not exist is not an error
        std::vector<std::string> files;
        while (dirent* d = ::readdir(dir)) {
            const std::string n = d->d_name;
            if (n.size() > 3 && n.compare(n.size() - 3, 3, ".so") == 0) files.push_back(folder + "/" + n);
        }
        ::closedir(dir);
        std::sort(files.begin(), files.end());
        for (const auto& file : files) {
            char* real = ::realpath(file.c_str(), nullptr);
            const std::string key = real ? real : file;
            std::free(real);
            if (std::find(loaded_.begin(), loaded_.end(), key) != loaded_.end()) continue;
            void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
            if (!handle) throw PluginError("cannot load plugin " + file + ": " + ::dlerror());
            using Entry = void (*)(PluginRegistry&);
            auto entry = reinterpret_cast<Entry>(::dlsym(handle, "sinew_register_plugin"));
            if (!entry) throw PluginError("plugin " + file + " has no sinew_register_plugin entry point");
            loaded_.push_back(key);
            loadingLibrary = file;
            try {
                entry(*this);
            } catch (...) {
                loadingLibrary.clear();
                throw;
            }
            loadingLibrary.clear();
            ++count;
        }
    }
    return count;
}

std::vector<std::string> PluginRegistry::searchPath(const std::vector<std::string>& extra) {
    std::vector<std::string> path;
    char exe[4096];
    const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
    if (n > 0) {
        exe[n] = '\0';
        std::string dir(exe);
        dir = dir.substr(0, dir.find_last_of('/'));
        path.push_back(dir + "/../lib/sinew/plugins");
    }
    if (const char* env = std::getenv("SINEW_PLUGIN_PATH")) {
        std::string s(env);
        size_t start = 0;
        while (start <= s.size()) {
            const size_t colon = s.find(':', start);
            const std::string part = s.substr(start, colon == std::string::npos ? std::string::npos : colon - start);
            if (!part.empty()) path.push_back(part);
            if (colon == std::string::npos) break;
            start = colon + 1;
        }
    }
    path.insert(path.end(), extra.begin(), extra.end());
    return path;
}

void loadDefaultPlugins(const std::vector<std::string>& extra) {
    PluginRegistry::instance().loadFrom(PluginRegistry::searchPath(extra));
}

ModelSpec readModelFile(const std::string& path, const ImportOptions& options) {
    std::string file = path;
    if (isDirectory(file)) file += "/model.yaml";
    if (::access(file.c_str(), R_OK) != 0)
        throw ModelError(SourceLocation{file, 0}, "", "cannot open model file (no such file or not readable)");
    return PluginRegistry::instance().importerFor(file).read(file, options);
}

ModelSpec readMuscleOverlay(const std::string& overlay, ModelSpec base, const ImportOptions& options) {
    if (::access(overlay.c_str(), R_OK) != 0)
        throw ModelError(SourceLocation{overlay, 0}, "", "cannot open muscle overlay (no such file or not readable)");
    return PluginRegistry::instance().importerFor(overlay).readOverlay(overlay, std::move(base), options);
}

void writeModelFile(const ModelSpec& spec, const std::string& path) {
    const ModelImporter& importer = PluginRegistry::instance().importerFor(path);
    if (!importer.canWrite()) throw PluginError("the importer for '" + path + "' cannot write models");
    importer.write(spec, path);
}

void addMuscleModel(PluginRegistry& registry, const std::string& name, std::shared_ptr<MuscleModelFactory> factory) {
    PluginEntry entry;
    entry.name = name;
    entry.kind = PluginKind::MuscleModel;
    entry.description = factory ? factory->description() : "";
    entry.muscleModel = std::move(factory);
    registry.add(std::move(entry));
}

}  // namespace sinew
