// Forward dynamics on delp1990: the pelvis fixed (welded in the model), the
// seven leg coordinates free from the standing (default) pose, all 43 muscles
// at constant excitation 0.3, 1 s at accuracy 1e-4, one thread: ROS2
// (rosenbrock_integrator.h) against Simbody's RK-Merson and CPodes in the same run.
// Reported: real_time_factor = simulated time / wall time of the integration
// (model building excluded), with compliant and with rigid tendons, and the
// integrator's step count. Simulate/reuse runs on one Model and Workspace built
// before the loop (simulate(model, workspace, options)): its iteration time is
// the run alone, the model build that BM_Simulate's iterations include left out.
//
// Simulate/gait2354 and Simulate/gait10dof18musc: the shared OpenSim models
// (../shared/reference/osim-models; skipped when absent) as the files are
// (pelvis free, no contact: gait2354's Thelen 2003 and gait10dof18musc's
// Millard 2012 muscles), every muscle at excitation 0.3, 1 s from the default
// pose, RK-Merson at accuracy 1e-3, one thread, the same rows as MuJoCo's and
// OpenSim's figures in issue 16. Each row (delp1990's too) also reports
// `max_dq`: the largest coordinate difference (rad or m) at the end against
// the same run at accuracy 1e-8, computed once, outside the timed loop.
#include <benchmark/benchmark.h>

#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <map>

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

// The largest |q(T) - q_ref(T)| over the coordinates, q_ref the same run at
// accuracy 1e-8 (one per spec and options, cached).
double maxCoordinateError(const ModelSpec& spec, SimulationOptions o, const SimulationResult& r) {
    static std::map<std::string, std::vector<double>> references;
    const std::string key = spec.sourceFile + (o.rigidTendon ? "/rigid" : "/compliant");
    std::vector<double>& ref = references[key];
    const auto finalCoordinates = [&](const SimulationResult& run) {
        // The coordinate columns: not time, speeds (<coord>_u) or muscle states (<muscle>.activation, ...).
        std::vector<double> q;
        const Table& t = run.states;
        for (size_t col = 1; col < t.numColumns() && t.numRows() > 0; ++col) {
            const std::string& name = t.column(col).name;
            const bool speed = name.size() > 2 && name.compare(name.size() - 2, 2, "_u") == 0;
            if (!speed && name.find('.') == std::string::npos) q.push_back(t.number(t.numRows() - 1, col));
        }
        return q;
    };
    if (ref.empty()) {
        o.accuracy = 1e-8;
        o.integrator = IntegratorKind::RungeKuttaMerson;
        const SimulationResult reference = simulate(spec, o);
        if (!reference.completed) return NAN;
        ref = finalCoordinates(reference);
    }
    const std::vector<double> q = finalCoordinates(r);
    if (q.size() != ref.size()) return NAN;
    double worst = 0.0;
    for (size_t i = 0; i < q.size(); ++i) worst = std::max(worst, std::fabs(q[i] - ref[i]));
    return worst;
}

void BM_Simulate(benchmark::State& state, bool rigidTendon, IntegratorKind integrator) {
    const ModelSpec& spec = delp1990Spec();
    const SimulationOptions o = benchOptions(rigidTendon, integrator);
    SimulationResult last;
    double wall = 0.0, simulated = 0.0;
    int steps = 0;
    for (auto _ : state) {
        const SimulationResult r = simulate(spec, o);
        if (!r.completed) state.SkipWithError(r.failure.c_str());
        wall += r.wallTime;
        simulated += r.simulatedTime;
        steps = r.steps;
        last = r;
    }
    state.counters["real_time_factor"] = wall > 0 ? simulated / wall : 0.0;
    state.counters["steps"] = steps;
    state.counters["max_dq"] = maxCoordinateError(spec, o, last);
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

// The timed loop of runs on one Model and Workspace; sets real_time_factor
// (wall clock), cpu_real_time_factor (simulated seconds per CPU second of the
// whole simulate() call, the initial equilibrium too: the wall-clock factor on
// an idle core, as the MuJoCo and OpenSim figures were measured),
// steps and max_dq.
void runReused(benchmark::State& state, const ModelSpec& spec, const SimulationOptions& o) {
    const Model model(spec, simulationModelOptions(o));
    Workspace workspace(model);
    SimulationResult last;
    double wall = 0.0, simulated = 0.0;
    for (auto _ : state) {
        last = simulate(model, workspace, o);
        if (!last.completed) state.SkipWithError(last.failure.c_str());
        wall += last.wallTime;
        simulated += last.simulatedTime;
    }
    state.counters["real_time_factor"] = wall > 0 ? simulated / wall : 0.0;
    state.counters["cpu_real_time_factor"] =
        benchmark::Counter(last.simulatedTime, benchmark::Counter::kIsIterationInvariantRate);
    state.counters["steps"] = last.steps;
    state.counters["max_dq"] = maxCoordinateError(spec, o, last);
}

void BM_SimulateReuse(benchmark::State& state, bool rigidTendon, IntegratorKind integrator) {
    runReused(state, delp1990Spec(), benchOptions(rigidTendon, integrator));
}
BENCHMARK_CAPTURE(BM_SimulateReuse, compliant/rk-merson, false, IntegratorKind::RungeKuttaMerson)
    ->Name("Simulate/reuse/compliant/rk-merson")->Unit(benchmark::kMillisecond)->Iterations(3);

// Simulate/<osim model>: the file as it is, every muscle at 0.3, 1 s at 1e-3.
void BM_SimulateOsim(benchmark::State& state, const std::string& file) {
    const std::string path = std::string(SINEW_REFERENCE_DIR) + "/osim-models/" + file;
    struct stat st;
    if (stat(path.c_str(), &st) != 0) {
        state.SkipWithError(("no model file " + path).c_str());
        return;
    }
    static std::map<std::string, ModelSpec> specs;
    if (!specs.count(path)) {
        PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
        specs[path] = readModelFile(path);
    }
    const ModelSpec& spec = specs[path];
    SimulationOptions o;
    o.duration = 1.0;
    o.reportInterval = 0.1;
    o.accuracy = 1e-3;
    o.integrator = IntegratorKind::RungeKuttaMerson;
    const auto u = std::shared_ptr<const ScalarFunction>(makeConstant(0.3));
    for (const auto& m : spec.muscles) o.excitations[m.name] = u;
    runReused(state, spec, o);
}
BENCHMARK_CAPTURE(BM_SimulateOsim, gait2354, std::string("gait2354_simbody.osim"))
    ->Name("Simulate/gait2354")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_SimulateOsim, gait10dof18musc, std::string("gait10dof18musc.osim"))
    ->Name("Simulate/gait10dof18musc")->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
