// Geometry sweep on delp1990: lengths and every moment arm of all 43 muscles,
// per pose. Reported as time per (pose x muscle): `per_pose_muscle`.
//
//   Jacobian/1thread     setPose (realize Position + one system Jacobian) and
//                        43 x lengthAndMomentArms, one thread.
//   SetPoseOnly          the per-pose part alone (what the muscles do not cost).
//   LandmarkJacobian     setPose and the position and d p/d q of every landmark
//                        (what inverse kinematics needs per pose); per landmark.
//   Sweep/threads:N      sweepGeometry over 2048 poses on N threads (real time).
//   MuscleSweep/threads/totals  sweepMuscles over the same grid: equilibrium
//                        forces and moments of all 43 muscles, with (1) and
//                        without (0) the totals, which add a passive equilibrium.
//   FiniteDifference     the baseline: central differences of the length, two
//                        realizations per coordinate, as a naive engine would.
//   Geometry/<model>     setPose and every muscle's length and all moment arms,
//                        one thread, on 256 random poses within the coordinates'
//                        ranges: delp1990 and four OpenSim models of
//                        ../shared/reference/osim-models (the ones MuJoCo's
//                        MyoHub conversions exist for; skipped when absent).
//                        Per (pose x muscle), `per_pose_muscle`.
//
// Freed memory is kept in the heap (mallopt), so that Sweep measures the engine
// in steady state rather than the first-touch page faults of its 12 MB output
// table, which cost ~40 ms per sweep in this sandbox (3 ms of real work).
#include <benchmark/benchmark.h>

#include <malloc.h>
#include <sys/stat.h>
#include <cmath>
#include <map>
#include <memory>
#include <random>

#include "analysis/geometry_sweep.h"
#include "analysis/muscle_sweep.h"
#include "model/model.h"
#include "muscle/workspace.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"

namespace {

using namespace sinew;

const Model& delp1990() {
    static std::unique_ptr<Model> m = [] {
        PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
        return std::make_unique<Model>(readModelFile(std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml"),
                                       ModelOptions{true, false});
    }();
    return *m;
}

// knee_angle_r=-120:0:1.875, hip_flexion_r=-10:90:3.125 (degrees), as the
// command line would build it: each value converted from degrees.
PoseGrid benchmarkGrid(const Model& m) {
    const auto radians = [](std::vector<double> degrees) {
        for (double& v : degrees) v *= M_PI / 180.0;
        return degrees;
    };
    return PoseGridBuilder(m)
        .vary(m.coordinateIndex("knee_angle_r"), radians(rangeValues(-120, 0, 1.875)))
        .vary(m.coordinateIndex("hip_flexion_r"), radians(rangeValues(-10, 90, 3.125)))
        .build();
}

std::vector<int> allMuscles(const Model& m) {
    std::vector<int> all(m.numMuscles());
    for (int k = 0; k < m.numMuscles(); ++k) all[k] = k;
    return all;
}

std::vector<std::vector<double>> randomPoses(const Model& m, int n) {
    std::mt19937 rng(42);
    std::vector<std::vector<double>> poses(n, m.defaultPose());
    for (auto& q : poses)
        for (size_t c = 0; c < q.size(); ++c)
            q[c] = std::uniform_real_distribution<double>(m.coordinates()[c].rangeMin, m.coordinates()[c].rangeMax)(rng);
    return poses;
}

void perPoseMuscle(benchmark::State& state, double pairsPerIteration) {
    state.counters["per_pose_muscle"] =
        benchmark::Counter(pairsPerIteration, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

// setPose and every muscle's length and moment arms, per iteration.
void lengthsAndMomentArms(benchmark::State& state, const Model& m) {
    GeometryWorkspace ws(m);
    const auto poses = randomPoses(m, 256);
    std::vector<double> arms(m.coordinates().size());
    size_t i = 0;
    for (auto _ : state) {
        ws.setPose(poses[i++ % poses.size()]);
        for (int k = 0; k < m.numMuscles(); ++k) benchmark::DoNotOptimize(ws.lengthAndMomentArms(k, arms.data()));
    }
    perPoseMuscle(state, m.numMuscles());
}

void BM_Jacobian(benchmark::State& state) { lengthsAndMomentArms(state, delp1990()); }
BENCHMARK(BM_Jacobian)->Name("Jacobian/1thread");

void BM_SetPoseOnly(benchmark::State& state) {
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    const auto poses = randomPoses(m, 256);
    size_t i = 0;
    for (auto _ : state) ws.setPose(poses[i++ % poses.size()]);
    perPoseMuscle(state, m.numMuscles());
}
BENCHMARK(BM_SetPoseOnly)->Name("SetPoseOnly");

void BM_LandmarkJacobian(benchmark::State& state) {
    const Model& m = delp1990();
    Workspace ws(m);
    const auto poses = randomPoses(m, 256);
    std::array<double, 3> p{};
    std::vector<double> J;
    const auto& landmarks = m.spec().landmarks;
    size_t i = 0;
    for (auto _ : state) {
        ws.setPose(poses[i++ % poses.size()]);
        for (const auto& l : landmarks) {
            ws.landmarkJacobian(l.name, p, J);
            benchmark::DoNotOptimize(J.data());
        }
    }
    state.counters["per_landmark"] = benchmark::Counter(static_cast<double>(landmarks.size()),
                                                        benchmark::Counter::kIsIterationInvariantRate |
                                                            benchmark::Counter::kInvert);
}
BENCHMARK(BM_LandmarkJacobian)->Name("LandmarkJacobian/1thread");

void BM_Sweep(benchmark::State& state) {
    const Model& m = delp1990();
    const PoseGrid grid = benchmarkGrid(m);
    const std::vector<int> all = allMuscles(m);
    const int threads = static_cast<int>(state.range(0));
    for (auto _ : state) benchmark::DoNotOptimize(sweepGeometry(m, grid, all, threads));
    perPoseMuscle(state, static_cast<double>(grid.size()) * m.numMuscles());
    state.counters["poses"] = static_cast<double>(grid.size());
}
BENCHMARK(BM_Sweep)->Name("Sweep/threads")->Arg(1)->Arg(hardwareThreads())->UseRealTime()->Unit(benchmark::kMillisecond);

void BM_MuscleSweep(benchmark::State& state) {
    const Model& m = delp1990();
    const PoseGrid grid = benchmarkGrid(m);
    const std::vector<int> all = allMuscles(m);
    MuscleSweepOptions options;
    options.activation = 1.0;
    options.totals = state.range(1) != 0;  // totals add the passive (a = 0) equilibrium of every muscle
    options.threads = static_cast<int>(state.range(0));
    for (auto _ : state) benchmark::DoNotOptimize(sweepMuscles(m, grid, all, options));
    perPoseMuscle(state, static_cast<double>(grid.size()) * m.numMuscles());
}
BENCHMARK(BM_MuscleSweep)
    ->Name("MuscleSweep/threads/totals")
    ->Args({1, 1})
    ->Args({hardwareThreads(), 1})
    ->Args({1, 0})
    ->Args({hardwareThreads(), 0})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

void BM_FiniteDifference(benchmark::State& state) {
    const Model& m = delp1990();
    GeometryWorkspace ws(m);
    const auto poses = randomPoses(m, 256);
    const double h = 1e-5;
    const size_t nc = m.coordinates().size();
    std::vector<double> arms(nc * m.numMuscles()), L(m.numMuscles());
    size_t i = 0;
    for (auto _ : state) {
        const auto& q = poses[i++ % poses.size()];
        ws.setPose(q);
        for (int k = 0; k < m.numMuscles(); ++k) L[k] = ws.length(k);
        for (size_t c = 0; c < nc; ++c) {
            auto qp = q, qm = q;
            qp[c] += h;
            qm[c] -= h;
            ws.setPose(qp);
            for (int k = 0; k < m.numMuscles(); ++k) arms[k * nc + c] = ws.length(k);
            ws.setPose(qm);
            for (int k = 0; k < m.numMuscles(); ++k) arms[k * nc + c] = -(arms[k * nc + c] - ws.length(k)) / (2 * h);
        }
        benchmark::DoNotOptimize(arms.data());
    }
    perPoseMuscle(state, m.numMuscles());
}
BENCHMARK(BM_FiniteDifference)->Name("FiniteDifference/baseline");

// Geometry/<model>: lengths and all moment arms per (pose x muscle).
void BM_Geometry(benchmark::State& state, const std::string& path) {
    struct stat st;
    if (stat(path.c_str(), &st) != 0) {
        state.SkipWithError(("no model file " + path).c_str());
        return;
    }
    // Built once per file (the benchmark runs this function several times).
    static std::map<std::string, std::unique_ptr<Model>> models;
    std::unique_ptr<Model>& built = models[path];
    if (!built) {
        PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
        built = std::make_unique<Model>(readModelFile(path), ModelOptions());
    }
    lengthsAndMomentArms(state, *built);
    state.counters["muscles"] = built->numMuscles();
}
const std::string kOsimModels = std::string(SINEW_REFERENCE_DIR) + "/osim-models/";
BENCHMARK_CAPTURE(BM_Geometry, delp1990, std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml")
    ->Name("Geometry/delp1990");
BENCHMARK_CAPTURE(BM_Geometry, gait2354, kOsimModels + "gait2354_simbody.osim")->Name("Geometry/gait2354");
BENCHMARK_CAPTURE(BM_Geometry, gait10dof18musc, kOsimModels + "gait10dof18musc.osim")
    ->Name("Geometry/gait10dof18musc");
BENCHMARK_CAPTURE(BM_Geometry, leg6dof9musc, kOsimModels + "leg6dof9musc.osim")->Name("Geometry/leg6dof9musc");
BENCHMARK_CAPTURE(BM_Geometry, arm26, kOsimModels + "arm26.osim")->Name("Geometry/arm26");

}  // namespace

int main(int argc, char** argv) {
    mallopt(M_MMAP_THRESHOLD, 1 << 30);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
