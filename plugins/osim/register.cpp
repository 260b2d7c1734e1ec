// The osim plugin: OpenSim model files (docs/osim.md), read and written.
#include <memory>

#include "osim_model.h"
#include "plugin/registry.h"
#include "util/atomic_file.h"

namespace {

class OsimModelImporter final : public sinew::ModelImporter {
public:
    sinew::ModelSpec read(const std::string& path) const override { return sinew::osim::readModel(path); }
    sinew::ModelSpec read(const std::string& path, const sinew::ImportOptions& options) const override {
        return sinew::osim::readModel(path, options.policy());
    }
    bool canWrite() const override { return true; }
    void write(const sinew::ModelSpec& spec, const std::string& path) const override {
        sinew::writeFileAtomically(path, [&](std::ostream& out) { sinew::osim::writeModel(spec, out); });
    }
};

}  // namespace

SINEW_PLUGIN_ENTRY {
    sinew::PluginEntry entry;
    entry.name = "osim";
    entry.kind = sinew::PluginKind::ModelImporter;
    entry.description = "OpenSim models (.osim, document versions 2.x to 4.x) read; written in the 4.x layout (docs/osim.md)";
    entry.extensions = {".osim"};
    entry.importer = std::make_shared<OsimModelImporter>();
    registry.add(std::move(entry));
}
