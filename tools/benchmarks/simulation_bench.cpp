// Forward dynamics on delp1990: the pelvis fixed (welded in the model), the
// seven leg coordinates free from the standing (default) pose, all 43 muscles
// at constant excitation 0.3, 1 s at accuracy 1e-4, one thread: ROS2
// (rosenbrock_integrator.h) against Simbody's RK-Merson and CPodes in the same run.
// Reported: real_time_factor = simulated time / wall time of the integration
// (model building excluded), with compliant and with rigid tendons, and the
// integrator's step count. Simulate/reuse runs on one Model and Workspace built
// before the loop (simulate(model, workspace, options)): its iteration time is
// the run alone, the model build that BM_Simulate's iterations include left out.
#include <benchmark/benchmark.h>

#include "math/scalar_function.h"
#include "model/model.h"
#include "muscle/workspace.h"
#include "plugin/registry.h"
#include "simulation/simulation.h"

namespace {

using namespace sinew;

const ModelSpec& delp1990Spec() {
    static const ModelSpec spec = [] {
        PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
        return readModelFile(std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml");
    }();
    return spec;
}

SimulationOptions benchOptions(bool rigidTendon, IntegratorKind integrator) {
    const ModelSpec& spec = delp1990Spec();
    SimulationOptions o;
    o.duration = 1.0;
    o.reportInterval = 0.1;
    o.accuracy = 1e-4;
    o.rigidTendon = rigidTendon;
    o.integrator = integrator;
    const auto u = std::shared_ptr<const ScalarFunction>(makeConstant(0.3));
    for (const auto& m : spec.muscles) o.excitations[m.name] = u;
    return o;
}

void BM_Simulate(benchmark::State& state, bool rigidTendon, IntegratorKind integrator) {
    const ModelSpec& spec = delp1990Spec();
    const SimulationOptions o = benchOptions(rigidTendon, integrator);
    double wall = 0.0, simulated = 0.0;
    int steps = 0;
    for (auto _ : state) {
        const SimulationResult r = simulate(spec, o);
        if (!r.completed) state.SkipWithError(r.failure.c_str());
        wall += r.wallTime;
        simulated += r.simulatedTime;
        steps = r.steps;
    }
    state.counters["real_time_factor"] = wall > 0 ? simulated / wall : 0.0;
    state.counters["steps"] = steps;
}
// Rows: tendons (compliant: short ones rigid, the default; or all rigid), integrator.
// RK-Merson (the default) first; ROS2 and CPodes for the ratio in the same run.
BENCHMARK_CAPTURE(BM_Simulate, compliant/rk-merson, false, IntegratorKind::RungeKuttaMerson)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Simulate, rigid/rk-merson, true, IntegratorKind::RungeKuttaMerson)
    ->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Simulate, compliant/rosenbrock, false, IntegratorKind::Rosenbrock)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Simulate, rigid/rosenbrock, true, IntegratorKind::Rosenbrock)
    ->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_CAPTURE(BM_Simulate, compliant/cpodes, false, IntegratorKind::CPodes)
    ->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SimulateReuse(benchmark::State& state, bool rigidTendon, IntegratorKind integrator) {
    const SimulationOptions o = benchOptions(rigidTendon, integrator);
    const Model model(delp1990Spec(), simulationModelOptions(o));
    Workspace workspace(model);
    double wall = 0.0, simulated = 0.0;
    for (auto _ : state) {
        const SimulationResult r = simulate(model, workspace, o);
        if (!r.completed) state.SkipWithError(r.failure.c_str());
        wall += r.wallTime;
        simulated += r.simulatedTime;
    }
    state.counters["real_time_factor"] = wall > 0 ? simulated / wall : 0.0;
}
BENCHMARK_CAPTURE(BM_SimulateReuse, compliant/rk-merson, false, IntegratorKind::RungeKuttaMerson)
    ->Name("Simulate/reuse/compliant/rk-merson")->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
