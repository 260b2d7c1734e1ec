#include "support/plugins.h"

#include <sys/stat.h>

#include "plugin/registry.h"
#include "spec/model_error.h"

namespace sinew::test {

void loadBuildPlugins() {
    static bool loaded = false;
    if (!loaded) PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
    loaded = true;
}

std::string shippedModel(const std::string& name) { return std::string(SINEW_MODELS_DIR) + "/" + name + "/model.yaml"; }

const ModelSpec& delp1990Spec() {
    static const ModelSpec spec = [] {
        loadBuildPlugins();
        return readModelFile(shippedModel("delp1990"));
    }();
    return spec;
}

std::string modelErrorOf(const std::string& path) {
    try {
        readModelFile(path);
    } catch (const ModelError& e) {
        return e.what();
    }
    return "";
}

bool referenceDir(const std::string& sub, std::string& dir) {
    dir = std::string(SINEW_REFERENCE_DIR) + "/" + sub;
    struct stat st;
    return ::stat(dir.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace sinew::test
