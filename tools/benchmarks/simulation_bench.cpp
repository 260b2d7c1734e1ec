// Forward dynamics on delp1990: the pelvis fixed (welded in the model), the
// seven leg coordinates free from the standing (default) pose, all 43 muscles
// at constant excitation 0.3, 1 s at accuracy 1e-4, one thread: ROS2
// (rosenbrock_integrator.h) against Simbody's RK-Merson and CPodes in the same run.
// Reported: real_time_factor = simulated time / wall time of the integration
// (model building excluded), with compliant and with rigid tendons, and the
// integrator's step count.
#include <benchmark/benchmark.h>

#include "math/scalar_function.h"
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

void BM_Simulate(benchmark::State& state, bool rigidTendon, IntegratorKind integrator) {
    const ModelSpec& spec = delp1990Spec();
    SimulationOptions o;
    o.duration = 1.0;
    o.reportInterval = 0.1;
    o.accuracy = 1e-4;
    o.rigidTendon = rigidTendon;
    o.integrator = integrator;
    const auto u = std::shared_ptr<const ScalarFunction>(makeConstant(0.3));
    for (const auto& m : spec.muscles) o.excitations[m.name] = u;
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

}  // namespace
