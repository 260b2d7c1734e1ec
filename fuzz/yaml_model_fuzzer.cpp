// Target yaml_model: the native model format (plugins/yaml), read as a file in
// a folder where `skeleton:`/`include:` can name the shipped leg.urdf,
// muscles.yaml, urdf_leg.yaml and delp1990.yaml. A model that reads is also
// written back (the writer sees what the reader let through) and built into a
// Simbody system, as every command does next.

#include <stdexcept>

#include "fuzz_support.h"
#include "model/model.h"
#include "plugin/registry.h"

SINEW_FUZZ_TARGET(yaml_model) {
    loadPlugins();
    const std::string path = writeScratchFile("input.yaml", data, size);
    return run([&] {
        ImportOptions options;
        options.diagnostics = DiagnosticPolicy::quiet();
        ModelSpec spec = readModelFile(path, options);
        const std::string written = scratchFolder() + "/written.yaml";
        writeModelFile(spec, written);
        try {
            readModelFile(written, options);
        } catch (const std::exception& e) {
            throw std::logic_error(std::string("the written model does not read back: ") + e.what());
        }
        Model model(std::move(spec));
    });
}
