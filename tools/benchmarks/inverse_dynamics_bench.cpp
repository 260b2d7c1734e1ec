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

InverseDynamicsOptions optionsOf(const InverseDynamicsSetup& setup) {
    InverseDynamicsOptions o;
    o.lowpassCutoff = setup.lowpassCutoff;
    o.startTime = setup.startTime;
    o.endTime = setup.endTime;
    return o;
}

void BM_InverseDynamicsWhole(benchmark::State& state) {
    const std::string setupFile = kPipeline + "/subject01_Setup_InverseDynamics.xml";
    const std::string motionFile = kPipeline + "/OutputReference/subject01_walk1_ik.mot";
    if (!present(setupFile) || !present(motionFile)) {
        state.SkipWithError("reference data absent");
        return;
    }
    PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
    size_t frames = 0;
    for (auto _ : state) {
        const InverseDynamicsSetup setup = readInverseDynamicsSetup(setupFile);
        const Model model(withoutMuscles(readModelFile(setup.modelFile)));
        const MotionTable motion = readMotionFile(motionFile);
        InverseDynamicsOptions o = optionsOf(setup);
        o.externalLoads = std::make_shared<const ExternalLoads>(readExternalLoads(setup.externalLoadsFile));
        const Table t = inverseDynamics(model, motion, o);
        frames = t.numRows();
        benchmark::DoNotOptimize(t.number(0, 1));
    }
    state.counters["frames"] = static_cast<double>(frames);
}
BENCHMARK(BM_InverseDynamicsWhole)->Name("InverseDynamics/subject01_walk_with_startup")->Unit(benchmark::kMillisecond);

void BM_InverseDynamicsOnly(benchmark::State& state) {
    const std::string setupFile = kPipeline + "/subject01_Setup_InverseDynamics.xml";
    const std::string motionFile = kPipeline + "/OutputReference/subject01_walk1_ik.mot";
    if (!present(setupFile) || !present(motionFile)) {
        state.SkipWithError("reference data absent");
        return;
    }
    PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
    const InverseDynamicsSetup setup = readInverseDynamicsSetup(setupFile);
    const Model model(withoutMuscles(readModelFile(setup.modelFile)));
    const MotionTable motion = readMotionFile(motionFile);
    InverseDynamicsOptions o = optionsOf(setup);
    o.externalLoads = std::make_shared<const ExternalLoads>(readExternalLoads(setup.externalLoadsFile));
    for (auto _ : state) benchmark::DoNotOptimize(inverseDynamics(model, motion, o).number(0, 1));
}
BENCHMARK(BM_InverseDynamicsOnly)->Name("InverseDynamics/subject01_walk_no_startup")->Unit(benchmark::kMillisecond);

}  // namespace
