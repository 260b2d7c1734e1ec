// sinew id MODEL --motion ik.mot --external-loads grf.xml [--setup Setup_ID.xml]
// [--lowpass HZ] --out id.sto: OpenSim's InverseDynamicsTool (docs/id.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sys/stat.h>

#include "common.h"
#include "inverse/inverse_dynamics.h"
#include "motion/external_loads.h"
#include "spec/model_error.h"
#include "table/storage_file.h"
#include "util/model_path.h"

namespace sinew {

namespace {

struct IdOptions {
    std::string model, motion, externalLoads, setup, out;
    double lowpass = NAN;   // unset: the setup's, else none
    std::vector<double> timeRange;
    ModelSource source;
};

const SourceLocation kCommandLine{"command line", 0};

int runId(const IdOptions& o) {
    const auto start = std::chrono::steady_clock::now();
    InverseDynamicsSetup setup;
    if (!o.setup.empty()) setup = readInverseDynamicsSetup(o.setup, commandDiagnostics());
    // The command line wins over the setup.
    const std::string modelArg = !o.model.empty() ? o.model : setup.modelFile;
    const std::string motionFile = !o.motion.empty() ? o.motion : setup.coordinatesFile;
    const std::string loadsFile = !o.externalLoads.empty() ? o.externalLoads : setup.externalLoadsFile;
    std::string out = o.out;
    if (out.empty() && !setup.outputGenForceFile.empty()) {
        // The setup's results folder is made if missing, as OpenSim does (one level).
        ::mkdir(setup.resultsDirectory.c_str(), 0755);
        out = setup.resultsDirectory + "/" + setup.outputGenForceFile;
    }
    if (modelArg.empty()) throw ModelError(kCommandLine, "MODEL", "give a model (or a --setup with a model_file)");
    if (motionFile.empty()) throw ModelError(kCommandLine, "--motion", "give a motion (or a --setup with a coordinates_file)");
    if (out.empty()) throw ModelError(kCommandLine, "--out", "give an output file (or a --setup with output_gen_force_file)");
    if (!setup.forcesToExclude.empty() || !o.setup.empty()) {
        bool muscles = false;
        for (const std::string& f : setup.forcesToExclude) muscles |= f == "Muscles" || f == "All" || f == "muscles";
        if (!muscles)
            commandDiagnostics().warning({setup.file, setup.line}, "forces_to_exclude",
                                         "does not exclude Muscles, but Sinew's inverse dynamics never applies "
                                         "muscle forces (gravity and the external loads only)");
    }
    const std::string modelPath = resolveModelPath(modelArg);
    checkOutputPaths({out}, {modelPath, motionFile, loadsFile, o.setup});

    InverseDynamicsOptions options;
    options.lowpassCutoff = std::isnan(o.lowpass) ? setup.lowpassCutoff : o.lowpass;
    options.startTime = setup.startTime;
    options.endTime = setup.endTime;
    if (o.timeRange.size() == 2) {
        options.startTime = o.timeRange[0];
        options.endTime = o.timeRange[1];
    }
    const MotionTable motion = readMotion(motionFile);
    if (!loadsFile.empty())
        options.externalLoads = std::make_shared<const ExternalLoads>(readExternalLoads(loadsFile, commandDiagnostics()));
    else warn("no external loads: the generalized forces hold the whole weight and every contact force");
    const Model model(withoutMuscles(loadModelSpec(modelPath, o.source)));
    int used = 0;
    for (const std::string& label : motion.labels) used += model.findCoordinate(coordinateOfLabel(label)) >= 0;
    if (used < static_cast<int>(model.coordinates().size()))
        warn(std::to_string(model.coordinates().size() - used) + " of the model's " +
             std::to_string(model.coordinates().size()) + " coordinates are not in " + motionFile +
             ": held at their defaults");
    const Table forces = inverseDynamics(model, motion, options);
    writeStorageFile(forces, out, "Inverse Dynamics Generalized Forces");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    char filter[48] = "unfiltered";
    if (options.lowpassCutoff > 0) std::snprintf(filter, sizeof filter, "low-pass %.4g Hz", options.lowpassCutoff);
    std::printf("inverse dynamics of %zu frames (%.4g to %.4g s, %s) in %.3g s; wrote %s\n", forces.numRows(),
                forces.numRows() ? forces.number(0, 0) : 0.0,
                forces.numRows() ? forces.number(forces.numRows() - 1, 0) : 0.0, filter, seconds, out.c_str());
    return kExitOk;
}

}  // namespace

void addIdCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<IdOptions>();
    CLI::App* cmd = app.add_subcommand("id", "Inverse dynamics: joint moments of a motion under gravity and external loads");
    cmd->footer(
        "As OpenSim's InverseDynamicsTool: the coordinates padded, low-pass filtered (--lowpass, or the\n"
        "setup's cutoff) and splined (quintic) for speeds and accelerations; the generalized forces\n"
        "from Simbody with gravity and the external loads, muscles excluded. Reads OpenSim's setup and\n"
        "ExternalLoads files (paths relative to each file); options given here win over the setup's.\n"
        "Writes an OpenSim .sto (N m, N), columns <coordinate>_moment / <coordinate>_force.\n\n"
        "Examples:\n"
        "  sinew id subject01_simbody.osim --motion walk_ik.mot --external-loads grf.xml --lowpass 6 --out id.sto\n"
        "  sinew id --setup subject01_Setup_InverseDynamics.xml --motion walk_ik.mot --out id.sto");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name (else the setup's)");
    cmd->add_option("--motion", o->motion, "coordinates over time (.mot/.sto/.csv), as IK writes them")->type_name("FILE");
    cmd->add_option("--external-loads", o->externalLoads, "OpenSim ExternalLoads .xml (its datafile beside it)")
        ->type_name("FILE");
    cmd->add_option("--setup", o->setup, "OpenSim InverseDynamicsTool setup .xml")->type_name("FILE");
    addNumberOption(cmd, "--lowpass", o->lowpass, "low-pass cutoff of the coordinates (Hz; negative: none)")
        ->type_name("HZ");
    cmd->add_option("--time-range", o->timeRange, "START END (s)")->expected(2)->check(finiteNumber())->type_name("T0 T1");
    addImportOptions(cmd, o->source);
    cmd->add_option("--out", o->out, "output .sto (else the setup's results_directory/output_gen_force_file)")
        ->type_name("FILE");
    cmd->callback([o, &run] { run = [o] { return runId(*o); }; });
}

}  // namespace sinew
