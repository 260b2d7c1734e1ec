// `sinew analyze` (analyzeMotion, lengths and moment arms only) over OpenSim's
// gait1018 walking motion, on the model it was recorded with and on gait2392
// (the coordinates they share; the rest at defaults). Reported per
// (frame x muscle): `per_frame_muscle`. Reads ../shared/reference at run time and
// skips when it is absent.
#include <benchmark/benchmark.h>

#include <cmath>
#include <sys/stat.h>

#include "analysis/motion_analysis.h"
#include "model/model.h"
#include "motion/motion_file.h"
#include "plugin/registry.h"

namespace {

using namespace sinew;

const std::string kReference = std::string(SINEW_MODELS_DIR) + "/../../shared/reference";

bool present(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0;
}

void BM_Analyze(benchmark::State& state, const std::string& modelFile) {
    const std::string motionFile = kReference + "/opensim-outputs/gait1018_lengths/walk_gait1018_state_reference.mot";
    if (!present(modelFile) || !present(motionFile)) {
        state.SkipWithError("reference data absent");
        return;
    }
    PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
    const Model model(readModelFile(modelFile));
    const MotionTable motion = readMotionFile(motionFile);
    std::vector<std::vector<double>> poses(motion.rows.size(), model.defaultPose());
    for (size_t j = 0; j < motion.labels.size(); ++j) {
        const int c = model.findCoordinate(coordinateOfLabel(motion.labels[j]));
        if (c < 0) continue;
        const double k = model.coordinates()[c].motion == MotionType::Rotational && motion.inDegrees ? M_PI / 180 : 1;
        for (size_t i = 0; i < poses.size(); ++i) poses[i][c] = motion.rows[i][j] * k;
    }
    std::vector<int> muscles(model.numMuscles());
    for (int m = 0; m < model.numMuscles(); ++m) muscles[m] = m;
    MotionAnalysisOptions options;
    options.forces = false;
    for (auto _ : state) benchmark::DoNotOptimize(analyzeMotion(model, motion.time, poses, muscles, options));
    state.counters["per_frame_muscle"] = benchmark::Counter(
        static_cast<double>(poses.size() * muscles.size()),
        benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(BM_Analyze, gait1018_walk,
                  kReference + "/opensim-outputs/gait1018_lengths/walk_gait1018_subject01.osim")
    ->Name("Analyze/gait1018_walk");
BENCHMARK_CAPTURE(BM_Analyze, gait2392_walk, kReference + "/osim-models/gait2392_thelen2003muscle.osim")
    ->Name("Analyze/gait2392_walk");

}  // namespace
