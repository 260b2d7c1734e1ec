#include "fuzz_support.h"

#include <cerrno>
#include <cstdlib>
#include <dirent.h>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include "plugin/registry.h"
#include "spec/model_error.h"

#ifdef SINEW_FUZZ_SERVER
#include "http_error.h"
#endif

namespace sinew::fuzz {

Outcome run(const std::function<void()>& read) {
    Outcome out;
    auto clean = [&](Outcome::Kind kind, const char* what) {
        out.message = what ? what : "";
        out.kind = out.message.empty() ? Outcome::Unclean : kind;
    };
    try {
        read();
    } catch (const ModelError& e) {
        clean(Outcome::Rejected, e.what());
    } catch (const PluginError& e) {
        clean(Outcome::Rejected, e.what());
#ifdef SINEW_FUZZ_SERVER
    } catch (const server::HttpError& e) {
        clean(Outcome::Rejected, e.what());
#endif
    } catch (const std::exception& e) {
        clean(Outcome::OtherError, e.what());
    } catch (...) {
        out.kind = Outcome::Unclean;
        out.message = "an exception not derived from std::exception";
    }
    return out;
}

void loadPlugins() {
    static const bool loaded = [] {
        PluginRegistry::instance().loadFrom({SINEW_FUZZ_PLUGIN_DIR});
        return true;
    }();
    (void)loaded;
}

std::string shippedModelFile(const std::string& relative) { return std::string(SINEW_FUZZ_MODELS_DIR) + "/" + relative; }

namespace {
std::string gScratch;

void removeScratch() {
    if (gScratch.empty()) return;
    if (DIR* d = ::opendir(gScratch.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string name = e->d_name;
            if (name != "." && name != "..") ::unlink((gScratch + "/" + name).c_str());
        }
        ::closedir(d);
    }
    ::rmdir(gScratch.c_str());
}
}  // namespace

const std::string& scratchFolder() {
    static const bool made = [] {
        std::string pattern = "/tmp/sinew-fuzz-XXXXXX";
        if (!::mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
        gScratch = pattern;
        std::atexit(removeScratch);
        // The files a model may name by a plain relative path. Both shipped
        // models are called model.yaml: link them under their folder's name.
        const std::vector<std::pair<std::string, std::string>> links = {
            {"urdf_leg/leg.urdf", "leg.urdf"},
            {"urdf_leg/muscles.yaml", "muscles.yaml"},
            {"urdf_leg/model.yaml", "urdf_leg.yaml"},
            {"delp1990/model.yaml", "delp1990.yaml"},
        };
        for (const auto& [from, to] : links)
            if (::symlink(shippedModelFile(from).c_str(), (gScratch + "/" + to).c_str()) != 0 && errno != EEXIST)
                throw std::runtime_error("cannot link " + from);
        return true;
    }();
    (void)made;
    return gScratch;
}

std::string writeScratchFile(const std::string& name, const uint8_t* data, size_t size) {
    const std::string path = scratchFolder() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out) throw std::runtime_error("cannot write " + path);
    return path;
}

}  // namespace sinew::fuzz
