// sinew convert MODEL --out model.yaml|model.osim: any importable model (URDF,
// .osim, native, with a muscle overlay) written in the format the output's
// extension selects: the native format, or OpenSim's 4.x layout (docs/osim.md).
#include <cstdio>

#include "common.h"
#include "plugin/registry.h"
#include "spec/model_error.h"
#include "util/model_path.h"

namespace sinew {

namespace {
struct ConvertOptions {
    std::string model, out, muscles;
    ModelSource source;
};

int runConvert(const ConvertOptions& o) {
    ModelSource source = o.source;
    if (!o.muscles.empty()) {
        if (!isMuscleOverlay(o.muscles))
            throw ModelError(SourceLocation{o.muscles, 0}, "", "--muscles: no such muscle overlay file (.yaml)");
        source.overlay = o.muscles;
    }
    checkOutputPaths({o.out}, {resolveModelPath(o.model), source.overlay});
    if (!PluginRegistry::instance().importerFor(o.out).canWrite())
        throw ModelError(SourceLocation{o.out, 0}, "", "cannot write models in this format (write .yaml or .osim)");
    ModelSpec spec = loadModelSpec(o.model, source);
    // Build it once: a file that could not be built is not written.
    const Model model(spec);
    writeModelFile(spec, o.out);
    std::printf("wrote %s: %zu segments, %zu joints, %zu coordinates (%zu independent), %zu muscles\n", o.out.c_str(),
                spec.segments.size(), spec.joints.size(), model.coordinates().size() + spec.couplings.size(),
                model.coordinates().size(), spec.muscles.size());
    return kExitOk;
}
}  // namespace

void addConvertCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<ConvertOptions>();
    CLI::App* cmd = app.add_subcommand("convert", "Write any importable model (.urdf, .osim, .yaml, ...) as .yaml or .osim");
    cmd->footer("Examples:\n"
                "  sinew convert robot.urdf --out robot.yaml\n"
                "  sinew convert delp1990 --out delp1990.osim   (OpenSim 4.x, docs/osim.md)\n"
                "  sinew convert models/urdf_leg/leg.urdf --muscles models/urdf_leg/muscles.yaml --out leg.yaml");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    cmd->add_option("--out", o->out, "the model file to write: .yaml (native) or .osim (OpenSim 4.x)")->required()->type_name("FILE");
    cmd->add_option("--muscles", o->muscles, "a muscle overlay file (.yaml) to add before writing")->type_name("FILE");
    addImportOptions(cmd, o->source);
    cmd->callback([o, &run] { run = [o] { return runConvert(*o); }; });
}

}  // namespace sinew
