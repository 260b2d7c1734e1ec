// Inverse kinematics of OpenSim's gait2354 walking trial (subject01_walk1.trc
// with subject01_Setup_IK.xml on subject01_simbody.osim, 73 frames), reported
// as frames per second (`frames_per_s`; per CPU second on one thread, per wall
// second on all cores):
// - IK/walk1/threads:N: solveInverseKinematics, Sinew's bounded
//   Levenberg-Marquardt on Simbody's kinematics, on N threads (0: all cores);
// - IK/walk1_assembler: the same fit with Simbody's Assembler and its Markers
//   and QValue goals, tracked frame to frame as OpenSim's
//   InverseKinematicsSolver does (accuracy 1e-5, the setup's), on the same
//   model: the natural tool, measured in the same run for the ratio.
// Reads ../shared/reference at run time and skips when it is absent.
#include <benchmark/benchmark.h>

#include <sys/stat.h>

#include "inverse/inverse_kinematics.h"
#include "inverse/inverse_kinematics_setup.h"
#include "model/model.h"
#include "model/model_impl.h"
#include "motion/marker_file.h"
#include "plugin/registry.h"

namespace {

using namespace sinew;

const std::string kDir = std::string(SINEW_MODELS_DIR) + "/../../shared/reference/opensim-pipelines/gait2354";

struct Trial {
    std::unique_ptr<Model> model;
    MarkerTrajectories markers;
    InverseKinematicsSetup setup;
};

const Trial* trial() {
    static std::unique_ptr<Trial> t = [] {
        struct stat st;
        if (::stat((kDir + "/subject01_Setup_IK.xml").c_str(), &st) != 0) return std::unique_ptr<Trial>();
        PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
        auto out = std::make_unique<Trial>();
        out->setup = readInverseKinematicsSetup(kDir + "/subject01_Setup_IK.xml", DiagnosticPolicy::quiet());
        out->model = std::make_unique<Model>(readModelFile(out->setup.modelFile));
        out->markers = readMarkerFile(out->setup.markerFile);
        return out;
    }();
    return t.get();
}

InverseKinematicsOptions optionsOf(const Trial& t) {
    InverseKinematicsOptions o;
    o.markerWeights = t.setup.markerTasks;
    o.coordinateTasks = t.setup.coordinateTasks;
    o.startTime = t.setup.startTime;
    o.endTime = t.setup.endTime;
    return o;
}

void BM_IK(benchmark::State& state) {
    const Trial* t = trial();
    if (!t) {
        state.SkipWithError("reference data absent");
        return;
    }
    InverseKinematicsOptions o = optionsOf(*t);
    o.threads = static_cast<int>(state.range(0));
    size_t frames = 0;
    for (auto _ : state) {
        const InverseKinematicsResult r = solveInverseKinematics(*t->model, t->markers, o, DiagnosticPolicy::quiet());
        frames = r.time.size();
        benchmark::DoNotOptimize(r.poses.data());
    }
    state.counters["frames_per_s"] =
        benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
}
// One thread: the rate per CPU second of the process (this machine is shared,
// so wall time drifts with the load); all cores: per wall second, which is
// what they buy.
BENCHMARK(BM_IK)->Name("IK/walk1")->ArgName("threads")->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK(BM_IK)
    ->Name("IK/walk1")
    ->ArgName("threads")
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->MeasureProcessCPUTime()
    ->UseRealTime();

void BM_IKAssembler(benchmark::State& state) {
    const Trial* t = trial();
    if (!t) {
        state.SkipWithError("reference data absent");
        return;
    }
    const Model::Impl& m = t->model->impl();
    const ModelSpec& spec = t->model->spec();
    // The frames IK solves (nearest rows to the time range's ends).
    size_t first = 0, last = t->markers.numFrames() - 1;
    for (size_t i = 0; i < t->markers.numFrames(); ++i) {
        if (t->markers.time[i] <= t->setup.startTime + 1e-9) first = i;
        if (t->markers.time[i] <= t->setup.endTime + 1e-9) last = i;
    }
    size_t frames = 0;
    for (auto _ : state) {
        SimTK::State s = m.defaultState;
        SimTK::Assembler assembler(m.system);
        assembler.setAccuracy(t->setup.accuracy);
        auto* goal = new SimTK::Markers();
        SimTK::Array_<SimTK::String> names;
        std::vector<int> column;
        for (const IKMarkerWeight& w : t->setup.markerTasks) {
            const MarkerSpec* mk = spec.findMarker(w.marker);
            const int c = t->markers.findMarker(w.marker);
            if (!mk || c < 0) continue;
            const auto& placement = m.segments.at(mk->segment);
            goal->addMarker(w.marker, placement.body, SimTK::Vec3(mk->location[0], mk->location[1], mk->location[2]),
                            w.weight);
            names.push_back(w.marker);
            column.push_back(c);
        }
        assembler.adoptAssemblyGoal(goal);
        goal->defineObservationOrder(names);
        for (const IKCoordinateTask& task : t->setup.coordinateTasks) {
            const int c = t->model->findCoordinate(task.coordinate);
            auto* q = new SimTK::QValue(m.coordinateBody[c], SimTK::MobilizerQIndex(m.coordinateMobility[c]),
                                        t->model->coordinates()[c].defaultValue);
            assembler.adoptAssemblyGoal(q, task.weight);
        }
        SimTK::Array_<SimTK::Vec3> observations(static_cast<unsigned>(column.size()));
        frames = 0;
        for (size_t f = first; f <= last; ++f) {
            for (size_t k = 0; k < column.size(); ++k) {
                const auto& x = t->markers.position(f, column[k]);
                observations[static_cast<unsigned>(k)] = SimTK::Vec3(x[0], x[1], x[2]);
            }
            goal->moveAllObservations(observations);
            if (f == first) {
                s.updTime() = t->markers.time[f];
                assembler.initialize(s);
                assembler.assemble();
            } else {
                assembler.track(t->markers.time[f]);
            }
            assembler.updateFromInternalState(s);
            ++frames;
        }
        benchmark::DoNotOptimize(s.getQ()[0]);
    }
    state.counters["frames_per_s"] =
        benchmark::Counter(static_cast<double>(frames), benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_IKAssembler)->Name("IK/walk1_assembler")->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace
