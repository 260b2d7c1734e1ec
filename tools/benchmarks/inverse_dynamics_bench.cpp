// The whole inverse dynamics of subject01's walk (issue 15): reading the model
// (subject01_simbody.osim), the motion (73 frames) and the ground reactions
// (the ExternalLoads XML and its 1501-row data file), building the model,
// filtering and splining the coordinates, and the generalized forces of every
// frame; then the same without the start-up (the ID alone, on a built model
// and read files), in the same run. OpenSim 4.6 takes about 220 ms of CPU for
// the whole. Reads ../shared/reference at run time and skips when it is absent.
#include <benchmark/benchmark.h>

#include <sys/stat.h>

#include "inverse/inverse_dynamics.h"
#include "model/model.h"
#include "motion/external_loads.h"
#include "motion/motion_file.h"
#include "plugin/registry.h"

namespace {

using namespace sinew;

const std::string kPipeline = std::string(SINEW_MODELS_DIR) + "/../../shared/reference/opensim-pipelines/gait2354";

bool present(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

const std::string kSetup = kPipeline + "/subject01_Setup_InverseDynamics.xml";
const std::string kMotion = kPipeline + "/OutputReference/subject01_walk1_ik.mot";

// Everything an inverse dynamics reads, read and built.
struct Inputs {
    InverseDynamicsSetup setup = readInverseDynamicsSetup(kSetup);
    Model model{withoutMuscles(readModelFile(setup.modelFile))};
    MotionTable motion = readMotionFile(kMotion);
    InverseDynamicsOptions options = optionsOf(setup);

    static InverseDynamicsOptions optionsOf(const InverseDynamicsSetup& setup) {
        InverseDynamicsOptions o;
        o.lowpassCutoff = setup.lowpassCutoff;
        o.startTime = setup.startTime;
        o.endTime = setup.endTime;
        o.externalLoads = std::make_shared<const ExternalLoads>(readExternalLoads(setup.externalLoadsFile));
        return o;
    }
};

bool ready(benchmark::State& state) {
    if (!present(kSetup) || !present(kMotion)) {
        state.SkipWithError("reference data absent");
        return false;
    }
    PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
    return true;
}

void BM_InverseDynamicsWhole(benchmark::State& state) {
    if (!ready(state)) return;
    size_t frames = 0;
    for (auto _ : state) {
        const Inputs in;
        const Table t = inverseDynamics(in.model, in.motion, in.options);
        frames = t.numRows();
        benchmark::DoNotOptimize(t.number(0, 1));
    }
    state.counters["frames"] = static_cast<double>(frames);
}
BENCHMARK(BM_InverseDynamicsWhole)->Name("InverseDynamics/subject01_walk_with_startup")->Unit(benchmark::kMillisecond);

void BM_InverseDynamicsOnly(benchmark::State& state) {
    if (!ready(state)) return;
    const Inputs in;
    for (auto _ : state) benchmark::DoNotOptimize(inverseDynamics(in.model, in.motion, in.options).number(0, 1));
}
BENCHMARK(BM_InverseDynamicsOnly)->Name("InverseDynamics/subject01_walk_no_startup")->Unit(benchmark::kMillisecond);

}  // namespace
