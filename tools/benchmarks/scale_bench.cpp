// The whole scale of OpenSim's gait2354 example (subject01_Setup_Scale.xml on
// gait2354_simbody.osim): OpenSim 4.6 takes 0.22 s of CPU for its whole
// process on this machine kind (../shared/reference/opensim-pipelines/README.md).
//
//   ScaleCommand    `sinew scale` in a child process, start-up included: the
//                   process, plugins, reading the setup, model, marker set and
//                   trial, scaling, the static pose, writing the four files.
//                   cpu_s (user + system, from wait4) is the figure to set
//                   beside OpenSim's 0.22 s; opensim_over_sinew their ratio.
//   ScaleInProcess  the same work in this process without the writes (the
//                   plugins already loaded): what a server or script pays.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <fcntl.h>
#include <string>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "motion/marker_file.h"
#include "plugin/registry.h"
#include "scaling/marker_placement.h"
#include "scaling/scaling.h"

namespace {

constexpr double kOpenSimSeconds = 0.22;

std::string pipeline() { return std::string(SINEW_REFERENCE_DIR) + "/opensim-pipelines/gait2354"; }
std::string genericModel() { return std::string(SINEW_REFERENCE_DIR) + "/osim-models/gait2354_simbody.osim"; }

bool haveReference() {
    struct stat st;
    return ::stat(pipeline().c_str(), &st) == 0 && ::stat(genericModel().c_str(), &st) == 0;
}

// CPU seconds (user + system) of one `sinew scale`, or -1.
double runScaleCommand(const std::string& out) {
    const std::string bin = std::string(SINEW_BIN_DIR) + "/sinew";
    const std::string setup = pipeline() + "/subject01_Setup_Scale.xml";
    const std::string model = genericModel();
    const pid_t pid = ::fork();
    if (pid == 0) {
        const int null = ::open("/dev/null", O_WRONLY);
        ::dup2(null, 1);
        ::dup2(null, 2);
        ::execl(bin.c_str(), bin.c_str(), "scale", model.c_str(), "--setup", setup.c_str(), "--out", out.c_str(),
                static_cast<char*>(nullptr));
        ::_exit(127);
    }
    int status = 0;
    struct rusage usage {};
    if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return -1;
    return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

void ScaleCommand(benchmark::State& state) {
    if (!haveReference()) {
        state.SkipWithError("no reference data (../shared/reference)");
        return;
    }
    char dir[] = "/tmp/sinew_scale_bench_XXXXXX";
    const std::string base = ::mkdtemp(dir);
    double cpu = 0.0;
    int n = 0;
    for (auto _ : state) {
        const double c = runScaleCommand(base + "/out" + std::to_string(n));
        if (c < 0) {
            state.SkipWithError("sinew scale failed");
            return;
        }
        cpu += c;
        ++n;
    }
    state.counters["cpu_s"] = cpu / n;
    state.counters["opensim_over_sinew"] = kOpenSimSeconds / (cpu / n);
    const std::string clean = "rm -rf " + base;
    (void)std::system(clean.c_str());
}

void ScaleInProcess(benchmark::State& state) {
    using namespace sinew;
    if (!haveReference()) {
        state.SkipWithError("no reference data (../shared/reference)");
        return;
    }
    PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
    const DiagnosticPolicy quiet = DiagnosticPolicy::quiet();
    for (auto _ : state) {
        const ScaleSetup setup = readScaleSetup(pipeline() + "/subject01_Setup_Scale.xml", quiet);
        ModelSpec generic = readModelFile(genericModel(), ImportOptions{});
        readMarkerSetFile(setup.markerSetFile, generic, quiet);
        const MarkerTrajectories trial = readMarkerFile(setup.scaler.markerFile, quiet);
        const ScaleFactors factors = calcScaleFactors(generic, setup.scaler, &trial, quiet);
        const ModelSpec scaled =
            scaleModel(generic, factors.segments, setup.scaler.preserveMassDistribution, setup.mass);
        const ModelSpec placed = placeMarkers(scaled, setup.placer, trial, quiet);
        benchmark::DoNotOptimize(placed.markers.data());
    }
}

}  // namespace

BENCHMARK(ScaleCommand)->Iterations(20)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(ScaleInProcess)->Unit(benchmark::kMillisecond);
