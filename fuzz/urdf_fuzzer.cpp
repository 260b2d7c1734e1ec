// Target urdf: URDF skeletons (plugins/urdf, through urdfdom), read as
// input.urdf, with a fixed or a floating base (the last byte's low
// bit chooses); a skeleton that reads is built into a Simbody system too.
#include "fuzz_support.h"
#include "model/model.h"
#include "plugin/registry.h"

SINEW_FUZZ_TARGET(urdf) {
    loadPlugins();
    const std::string path = writeScratchFile("input.urdf", data, size);
    return run([&] {
        ImportOptions options;
        options.floatingBase = size > 0 && (data[size - 1] & 1);
        options.diagnostics = DiagnosticPolicy::quiet();
        Model model(readModelFile(path, options));
    });
}
