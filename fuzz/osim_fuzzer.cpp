// Target osim: OpenSim model files (plugins/osim), read as input.osim; a
// model that reads is built into a Simbody system too.
#include "fuzz_support.h"
#include "model/model.h"
#include "plugin/registry.h"

SINEW_FUZZ_TARGET(osim) {
    loadPlugins();
    const std::string path = writeScratchFile("input.osim", data, size);
    return run([&] {
        ImportOptions options;
        options.diagnostics = DiagnosticPolicy::quiet();
        Model model(readModelFile(path, options));
    });
}
