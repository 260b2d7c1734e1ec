#include "common.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sys/stat.h>
#include <unistd.h>

#include "spec/model_error.h"

#include "model/model.h"
#include "plugin/registry.h"
#include "util/model_path.h"

namespace sinew {

const DiagnosticPolicy& commandDiagnostics() {
    static const DiagnosticPolicy policy;  // immutable: prints each warning on stderr
    return policy;
}

void warn(const std::string& message) { commandDiagnostics().warning(SourceLocation{}, "", message); }

void addImportOptions(CLI::App* command, ModelSource& source) {
    command->add_flag("--floating-base", source.import.floatingBase,
                      "join the root segment to ground with a free 6-dof joint instead of a weld (URDF)");
}

const CLI::Validator& finiteNumber() {
    // CLI11 converts with strtold, which takes "nan", "inf" and overflows to
    // inf; each would then pass CLI::PositiveNumber (nan > 0 is false, but so
    // is nan <= 0) and reach the engine as a parameter.
    static const CLI::Validator check(
        [](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (end == text.c_str()) return "";  // not a number at all: CLI11's conversion says so
            if (!std::isfinite(v)) return "expected a finite number, got '" + text + "'";
            return "";
        },
        "", "finite number");
    return check;
}

const CLI::Validator& finiteNumbersIn() {
    // Values such as COORD=VALUE, COORD=FROM:TO:STEP, TARGET=0.3, 5% or FROM:TO
    // are parsed after the model is loaded; their numbers are checked here, at
    // parse time, so that a non-finite one is a usage error like any other.
    // Only what follows the first '=' is looked at: names before it stay free.
    static const CLI::Validator check(
        [](std::string& text) -> std::string {
            const size_t eq = text.find('=');
            const std::string values = eq == std::string::npos ? text : text.substr(eq + 1);
            size_t begin = 0;
            while (begin <= values.size()) {
                const size_t end = std::min(values.find_first_of(":,;%() ", begin), values.size());
                const std::string token = values.substr(begin, end - begin);
                char* stop = nullptr;
                const double v = token.empty() ? 0.0 : std::strtod(token.c_str(), &stop);
                if (!token.empty() && *stop == '\0' && !std::isfinite(v))
                    return "expected finite numbers, got '" + token + "' in '" + text + "'";
                begin = end + 1;
            }
            return "";
        },
        "", "finite numbers");
    return check;
}

CLI::Option* addNumberOption(CLI::App* command, const std::string& name, double& value,
                             const std::string& description) {
    return command->add_option(name, value, description)->check(finiteNumber());
}

bool isMuscleOverlay(const std::string& value) {
    auto endsWith = [&](const char* ext) {
        const std::string e(ext);
        return value.size() > e.size() && value.compare(value.size() - e.size(), e.size(), e) == 0;
    };
    struct stat st;
    return (endsWith(".yaml") || endsWith(".yml")) && ::stat(value.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

ModelSpec loadModelSpec(const std::string& argument, const ModelSource& source) {
    ModelSpec spec = readModelFile(resolveModelPath(argument), source.import);
    if (!source.overlay.empty()) spec = readMuscleOverlay(source.overlay, std::move(spec), source.import);
    return spec;
}

std::unique_ptr<Model> loadModel(const std::string& argument, ModelOptions options, bool needMeshes,
                                 const ModelSource& source) {
    ModelSpec spec = loadModelSpec(argument, source);
    const auto missing = needMeshes ? missingMeshes(spec) : std::vector<std::string>{};
    if (!missing.empty()) {
        std::string names;
        for (size_t i = 0; i < missing.size() && i < 4; ++i) names += (i ? ", " : "") + missing[i];
        if (missing.size() > 4) names += ", ...";
        warn(std::to_string(missing.size()) + " mesh file(s) not found (" + names +
             "); put them in the model's geometry/ folder or set SINEW_GEOMETRY_PATH");
    }
    return std::make_unique<Model>(std::move(spec), options);
}

MotionTable readMotion(const std::string& path) {
    return readMotionFile(path, commandDiagnostics());
}

namespace {
// The absolute path a file would have: its folder resolved, its name kept.
std::string canonicalFile(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    char* real = ::realpath(dir.c_str(), nullptr);
    if (!real) return "";
    std::string out = std::string(real) + "/" + name;
    std::free(real);
    return out;
}
}  // namespace

void checkOutputPaths(const std::vector<std::string>& outputs, const std::vector<std::string>& inputs) {
    std::vector<std::string> seen;
    for (const auto& in : inputs)
        if (!in.empty()) seen.push_back(canonicalFile(in));
    const size_t numInputs = seen.size();
    for (const auto& out : outputs) {
        if (out.empty()) continue;
        const std::string file = canonicalFile(out);
        struct stat st;
        if (file.empty())
            throw ModelError(SourceLocation{out, 0}, "", "cannot write: its folder does not exist");
        const std::string dir = file.substr(0, file.find_last_of('/'));
        if (::access(dir.empty() ? "/" : dir.c_str(), W_OK) != 0)
            throw ModelError(SourceLocation{out, 0}, "", "cannot write: its folder is not writable");
        if (::stat(file.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
            throw ModelError(SourceLocation{out, 0}, "", "cannot write: it is a folder");
        for (size_t i = 0; i < seen.size(); ++i)
            if (seen[i] == file)
                throw ModelError(SourceLocation{out, 0}, "",
                                 i < numInputs ? "cannot write: it is one of the inputs"
                                               : "cannot write: the same file is given for two outputs");
        seen.push_back(file);
    }
}

void checkOutputFolderCanBeMade(const std::string& folder) {
    struct stat st;
    if (::stat(folder.c_str(), &st) == 0) return;
    std::string ancestor = folder;
    while (true) {
        const size_t end = ancestor.find_last_not_of('/');
        const size_t slash = end == std::string::npos ? std::string::npos : ancestor.find_last_of('/', end);
        ancestor = slash == std::string::npos ? "." : slash == 0 ? "/" : ancestor.substr(0, slash);
        if (::stat(ancestor.c_str(), &st) == 0) break;
        if (ancestor == "." || ancestor == "/") break;
    }
    if (!S_ISDIR(st.st_mode))
        throw ModelError(SourceLocation{folder, 0}, "", "cannot create the output folder: '" + ancestor + "' is not a folder");
    if (::access(ancestor.c_str(), W_OK) != 0)
        throw ModelError(SourceLocation{folder, 0}, "",
                         "cannot create the output folder: '" + ancestor + "' is not writable");
}

ProgressCallback progressBar(const char* unit) {
    if (!::isatty(2)) return {};
    const auto start = std::chrono::steady_clock::now();
    auto shown = std::make_shared<bool>(false);
    const std::string what = unit;
    return [start, shown, what](size_t done, size_t total) {
        if (!*shown && std::chrono::steady_clock::now() - start < std::chrono::seconds(1)) return;
        *shown = true;
        const int width = 40, filled = total ? static_cast<int>(width * done / total) : width;
        std::fprintf(stderr, "\r[%s%s] %3d%% (%zu/%zu %s)", std::string(filled, '=').c_str(),
                     std::string(width - filled, ' ').c_str(), total ? static_cast<int>(100 * done / total) : 100,
                     done, total, what.c_str());
        if (done == total) std::fprintf(stderr, "\n");
        std::fflush(stderr);
    };
}

}  // namespace sinew
