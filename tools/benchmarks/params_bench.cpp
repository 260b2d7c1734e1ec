// A parameter change and a sweep on delp1990 (with muscle forces): what a
// design search pays per candidate (issue 14: at most 0.3 ms). The sweep is 51
// poses of the knee (-120 to 0 deg, hip at 30 deg) for the first 11 muscles
// that span it: at each pose, the lengths and every moment arm, each muscle's
// isometric equilibrium at full activation, and its moments.
//
//   Params/TendonSlackLength  setMuscleParameter (one muscle's lTs), then the sweep
//   Params/PathPoint          setPathPointLocation (one fixed point), then the sweep
//   Params/JointKnots         setJointFunctionKnots (a knee translation spline), then the sweep
//   Params/Rebuild            the baseline: a new Model from the changed spec, a
//                             new workspace, then the same sweep
//   Params/SweepOnly          the sweep alone
//   Params/PosesOnly          its 51 setPose calls alone (realizing positions)
//   Params/GeometryOnly       the sweep without the equilibria
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "model/joint_function_parameters.h"
#include "model/model.h"
#include "muscle/muscle_model.h"
#include "muscle/muscle_parameters.h"
#include "path/geometry_workspace.h"
#include "path/path_parameters.h"
#include "plugin/registry.h"

namespace {

using namespace sinew;

const ModelSpec& delp1990Spec() {
    static const ModelSpec spec = [] {
        PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
        return readModelFile(std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml");
    }();
    return spec;
}

std::unique_ptr<Model> build(const ModelSpec& spec) { return std::make_unique<Model>(spec, ModelOptions{true, false}); }

struct Sweep {
    std::vector<int> muscles;
    std::vector<std::vector<double>> poses;
    std::vector<double> arms, moments;

    explicit Sweep(const Model& m) {
        const int knee = m.coordinateIndex("knee_angle_r");
        for (int k = 0; k < m.numMuscles() && muscles.size() < 11; ++k)
            for (int c : m.spannedCoordinates(k))
                if (c == knee) {
                    muscles.push_back(k);
                    break;
                }
        for (int i = 0; i <= 50; ++i) {
            std::vector<double> q = m.defaultPose();
            q[knee] = (-120.0 + 120.0 * i / 50) * M_PI / 180;
            q[m.coordinateIndex("hip_flexion_r")] = 30 * M_PI / 180;
            poses.push_back(q);
        }
        arms.resize(m.coordinates().size());
        moments.resize(m.coordinates().size());
    }

    double poses_(GeometryWorkspace& ws) {
        for (const auto& q : poses) ws.setPose(q);
        return ws.pose()[0];
    }
    double geometry(GeometryWorkspace& ws) {
        double sum = 0.0;
        for (const auto& q : poses) {
            ws.setPose(q);
            for (int k : muscles) sum += ws.lengthAndMomentArms(k, arms.data());
        }
        return sum;
    }

    double run(const Model& m, GeometryWorkspace& ws) {
        double sum = 0.0;
        for (const auto& q : poses) {
            ws.setPose(q);
            for (int k : muscles) {
                const double L = ws.lengthAndMomentArms(k, arms.data());
                const double T = m.muscleModel(k).equilibrium(L, 1.0).tendonForce;
                for (size_t c = 0; c < arms.size(); ++c) moments[c] = T * arms[c];
                sum += moments[0] + T;
            }
        }
        return sum;
    }
};

void perCandidate(benchmark::State& state) { state.SetLabel("51 poses x 11 muscles per iteration"); }

void BM_TendonSlackLength(benchmark::State& state) {
    auto model = build(delp1990Spec());
    GeometryWorkspace ws(*model);
    Sweep sweep(*model);
    const int muscle = sweep.muscles.front();
    const double lTs = model->spec().muscles[muscle].parameters.at("tendon_slack_length");
    int i = 0;
    for (auto _ : state) {
        setMuscleParameter(*model, muscle, MuscleParameter::TendonSlackLength, lTs * (1.0 + 0.01 * (++i % 7)));
        benchmark::DoNotOptimize(sweep.run(*model, ws));
    }
    perCandidate(state);
}
BENCHMARK(BM_TendonSlackLength)->Name("Params/TendonSlackLength")->Unit(benchmark::kMillisecond);

void BM_PathPoint(benchmark::State& state) {
    auto model = build(delp1990Spec());
    GeometryWorkspace ws(*model);
    Sweep sweep(*model);
    const int muscle = sweep.muscles.front();
    const Vec3d p = model->spec().muscles[muscle].path[0].location;
    int i = 0;
    for (auto _ : state) {
        setPathPointLocation(*model, muscle, 0, {p[0] + 0.001 * (++i % 7), p[1], p[2]});
        benchmark::DoNotOptimize(sweep.run(*model, ws));
    }
    perCandidate(state);
}
BENCHMARK(BM_PathPoint)->Name("Params/PathPoint")->Unit(benchmark::kMillisecond);

void BM_JointKnots(benchmark::State& state) {
    auto model = build(delp1990Spec());
    GeometryWorkspace ws(*model);
    Sweep sweep(*model);
    const FunctionSpec& f = model->spec().joints[2].transform[3].function;  // knee_r translation1
    FunctionKnots knots{{}, f.y};
    int i = 0;
    for (auto _ : state) {
        knots.y[1] = f.y[1] + 1e-4 * (++i % 7);
        setJointFunctionKnots(*model, "knee_r", 3, knots);
        benchmark::DoNotOptimize(sweep.run(*model, ws));
    }
    perCandidate(state);
}
BENCHMARK(BM_JointKnots)->Name("Params/JointKnots")->Unit(benchmark::kMillisecond);

void BM_Rebuild(benchmark::State& state) {
    ModelSpec spec = delp1990Spec();
    const auto first = build(spec);
    Sweep sweep(*first);
    const int muscle = sweep.muscles.front();
    const double lTs = spec.muscles[muscle].parameters.at("tendon_slack_length");
    int i = 0;
    for (auto _ : state) {
        spec.muscles[muscle].parameters["tendon_slack_length"] = lTs * (1.0 + 0.01 * (++i % 7));
        const auto model = build(spec);
        GeometryWorkspace ws(*model);
        benchmark::DoNotOptimize(sweep.run(*model, ws));
    }
    perCandidate(state);
}
BENCHMARK(BM_Rebuild)->Name("Params/Rebuild")->Unit(benchmark::kMillisecond);

void BM_SweepOnly(benchmark::State& state) {
    const auto model = build(delp1990Spec());
    GeometryWorkspace ws(*model);
    Sweep sweep(*model);
    for (auto _ : state) benchmark::DoNotOptimize(sweep.run(*model, ws));
    perCandidate(state);
}
BENCHMARK(BM_SweepOnly)->Name("Params/SweepOnly")->Unit(benchmark::kMillisecond);

void BM_PosesOnly(benchmark::State& state) {
    const auto model = build(delp1990Spec());
    GeometryWorkspace ws(*model);
    Sweep sweep(*model);
    for (auto _ : state) benchmark::DoNotOptimize(sweep.poses_(ws));
    perCandidate(state);
}
BENCHMARK(BM_PosesOnly)->Name("Params/PosesOnly")->Unit(benchmark::kMillisecond);

void BM_GeometryOnly(benchmark::State& state) {
    const auto model = build(delp1990Spec());
    GeometryWorkspace ws(*model);
    Sweep sweep(*model);
    for (auto _ : state) benchmark::DoNotOptimize(sweep.geometry(ws));
    perCandidate(state);
}
BENCHMARK(BM_GeometryOnly)->Name("Params/GeometryOnly")->Unit(benchmark::kMillisecond);

}  // namespace
