#include <memory>

#include "plugin/registry.h"
#include "urdf_reader.h"

namespace {

class UrdfImporter final : public sinew::ModelImporter {
public:
    sinew::ModelSpec read(const std::string& path) const override { return read(path, {}); }
    sinew::ModelSpec read(const std::string& path, const sinew::ImportOptions& options) const override {
        return sinew::urdf::readUrdf(path, options);
    }
};

}  // namespace

SINEW_PLUGIN_ENTRY {
    sinew::PluginEntry entry;
    entry.name = "urdf";
    entry.kind = sinew::PluginKind::ModelImporter;
    entry.description = "URDF skeletons through urdfdom, read only (docs/urdf.md)";
    entry.extensions = {".urdf"};
    entry.importer = std::make_shared<UrdfImporter>();
    registry.add(std::move(entry));
}
