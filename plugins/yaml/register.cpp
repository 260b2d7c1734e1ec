#include <memory>

#include "plugin/registry.h"
#include "util/atomic_file.h"
#include "yaml_model.h"

namespace {

class YamlModelImporter final : public sinew::ModelImporter {
public:
    sinew::ModelSpec read(const std::string& path) const override { return sinew::yamlmodel::readModel(path); }
    sinew::ModelSpec read(const std::string& path, const sinew::ImportOptions& options) const override {
        return sinew::yamlmodel::readModel(path, options);
    }
    sinew::ModelSpec readOverlay(const std::string& path, sinew::ModelSpec base,
                                 const sinew::ImportOptions& options) const override {
        return sinew::yamlmodel::readOverlay(path, std::move(base), options);
    }
    bool canWrite() const override { return true; }
    void write(const sinew::ModelSpec& spec, const std::string& path) const override {
        sinew::writeFileAtomically(path, [&](std::ostream& out) { sinew::yamlmodel::writeModel(spec, out); });
    }
};

}  // namespace

SINEW_PLUGIN_ENTRY {
    sinew::PluginEntry entry;
    entry.name = "yaml";
    entry.kind = sinew::PluginKind::ModelImporter;
    entry.description = "Sinew's own model format, read and written (docs/model-format.md)";
    entry.extensions = {".yaml", ".yml"};
    entry.importer = std::make_shared<YamlModelImporter>();
    registry.add(std::move(entry));
}
