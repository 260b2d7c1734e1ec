// sinew ik MODEL --markers TRIAL.trc [--setup Setup_IK.xml] --out MOTION.mot:
// OpenSim's InverseKinematicsTool (docs/ik.md).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "common.h"
#include "inverse/inverse_kinematics.h"
#include "inverse/inverse_kinematics_setup.h"
#include "math/scalar_function.h"
#include "motion/marker_file.h"
#include "spec/model_error.h"
#include "table/storage_file.h"
#include "util/atomic_file.h"
#include "util/model_path.h"

namespace sinew {

namespace {
struct IkOptions {
    std::string model, markers, setup, out;
    std::vector<std::string> weights;
    int threads = 1;
};

// "walk_ik.mot" -> "walk_ik_marker_errors.sto", beside it.
std::string errorsPathFor(const std::string& out) {
    const size_t slash = out.find_last_of('/');
    const size_t dot = out.find_last_of('.');
    const std::string stem = dot == std::string::npos || (slash != std::string::npos && dot < slash) ? out
                                                                                                       : out.substr(0, dot);
    return stem + "_marker_errors.sto";
}

// From-file coordinate tasks: OpenSim fits a quintic GCV spline to each column
// of the coordinate file (InverseKinematicsTool::populateReferences,
// GCVSplineSet(5, ...)); here its interpolating quintic natural spline.
void attachTrajectories(const Model& model, InverseKinematicsSetup& setup) {
    bool needed = false;
    for (const IKCoordinateTask& t : setup.coordinateTasks)
        needed = needed || t.valueType == IKCoordinateTask::ValueType::FromFile;
    if (!needed) return;
    if (setup.coordinateFile.empty())
        for (const IKCoordinateTask& t : setup.coordinateTasks)
            if (t.valueType == IKCoordinateTask::ValueType::FromFile)
                throw ModelError(t.where, "IKCoordinateTask '" + t.coordinate + "'",
                                 "value_type from_file, but the setup names no coordinate_file");
    const MotionTable motion = readMotion(setup.coordinateFile);
    for (IKCoordinateTask& t : setup.coordinateTasks) {
        if (t.valueType != IKCoordinateTask::ValueType::FromFile) continue;
        int column = -1;
        for (size_t j = 0; j < motion.labels.size(); ++j)
            if (coordinateOfLabel(motion.labels[j]) == t.coordinate) column = static_cast<int>(j);
        if (column < 0)
            throw ModelError(t.where, "IKCoordinateTask '" + t.coordinate + "'",
                             "the coordinate file " + setup.coordinateFile + " has no column for it");
        const int c = model.findCoordinate(t.coordinate);
        const bool degrees = motion.inDegrees && c >= 0 && model.coordinates()[c].motion == MotionType::Rotational;
        std::vector<double> values;
        for (const auto& row : motion.rows) values.push_back(row[column] * (degrees ? M_PI / 180 : 1.0));
        const int degree = motion.time.size() > 5 ? 5 : (motion.time.size() > 3 ? 3 : 1);
        t.trajectory = degree == 1 ? std::shared_ptr<const ScalarFunction>(
                                         makeFunction(FunctionSpec::piecewiseLinear(motion.time, values)))
                                   : std::shared_ptr<const ScalarFunction>(
                                         makeFunction(FunctionSpec::naturalSpline(degree, motion.time, values)));
    }
}

int runIk(const IkOptions& o) {
    InverseKinematicsSetup setup;
    if (!o.setup.empty()) setup = readInverseKinematicsSetup(o.setup, commandDiagnostics());
    const std::string markerFile = o.markers.empty() ? setup.markerFile : o.markers;
    if (markerFile.empty())
        throw ModelError(SourceLocation{o.setup, 0}, "", "no marker file: give --markers, or a setup with marker_file");
    const std::string out = o.out.empty() ? setup.outputMotionFile : o.out;
    if (out.empty()) throw ModelError(SourceLocation{o.setup, 0}, "", "no output: give --out FILE.mot");
    const std::string errorsPath = errorsPathFor(out);
    const std::string modelPath = resolveModelPath(o.model);
    checkOutputPaths({out, errorsPath}, {modelPath, markerFile, o.setup});

    const MarkerTrajectories trial = readMarkerFile(markerFile, commandDiagnostics());
    const auto model = loadModel(modelPath);
    attachTrajectories(*model, setup);

    InverseKinematicsOptions options;
    options.coordinateTasks = setup.coordinateTasks;
    if (setup.hasTimeRange) {
        options.startTime = setup.startTime;
        options.endTime = setup.endTime;
        options.timeRangeWhere = setup.timeRangeWhere;
    }
    options.threads = o.threads;
    // The markers: the setup's applied tasks if it has marker tasks (OpenSim
    // tracks only those), else every model marker in the trial at weight 1;
    // then --weight changes or adds one.
    if (setup.hasMarkerTasks) {
        options.markerWeights = setup.markerTasks;
    } else {
        for (const MarkerSpec& m : model->spec().markers)
            if (trial.findMarker(m.name) >= 0) options.markerWeights.push_back({m.name, 1.0, {}});
    }
    for (const std::string& w : o.weights) {
        const size_t eq = w.find('=');
        const std::string name = w.substr(0, eq);
        char* end = nullptr;
        const double value = eq == std::string::npos ? NAN : std::strtod(w.c_str() + eq + 1, &end);
        if (eq == std::string::npos || !end || *end || !(value >= 0) || !std::isfinite(value))
            throw ModelError(SourceLocation{}, "--weight", "expected MARKER=W with W >= 0, got '" + w + "'");
        if (!model->spec().findMarker(name)) throw ModelError(SourceLocation{}, "--weight", "the model has no marker '" + name + "'");
        if (trial.findMarker(name) < 0)
            throw ModelError(SourceLocation{markerFile, 4}, "--weight", "the marker file has no marker '" + name + "'");
        bool found = false;
        for (IKMarkerWeight& mw : options.markerWeights)
            if (mw.marker == name) {
                mw.weight = value;
                found = true;
            }
        if (!found) options.markerWeights.push_back({name, value, {}});
    }
    options.progress = progressBar("frames");

    const auto start = std::chrono::steady_clock::now();
    const InverseKinematicsResult r = solveInverseKinematics(*model, trial, options, commandDiagnostics());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    OutputSet outputs;  // both files or none
    outputs.write(out, [&](const std::string& path) { writeMotionFile(*model, r.time, r.poses, path); });
    outputs.write(errorsPath, [&](const std::string& path) {
        writeStorageFile(markerErrorTable(r), path, "Model Marker Errors from IK");
    });
    outputs.commit();

    double worstRms = 0, worstMax = 0;
    size_t worstFrame = 0;
    for (size_t i = 0; i < r.time.size(); ++i) {
        if (r.rmsError[i] > worstRms) worstRms = r.rmsError[i];
        if (r.maxError[i] > worstMax) {
            worstMax = r.maxError[i];
            worstFrame = i;
        }
    }
    double iterations = 0;
    for (int n : r.iterations) iterations += n;
    std::printf("solved %zu frames (%.3f to %.3f s) with %zu markers in %.3f s (%.0f frames/s, %.1f iterations per "
                "frame)\n",
                r.time.size(), r.time.front(), r.time.back(), r.markers.size(), seconds, r.time.size() / seconds,
                iterations / r.time.size());
    std::printf("marker error: RMS up to %.2f mm; max %.2f mm (%s at %.3f s)\n", 1e3 * worstRms, 1e3 * worstMax,
                r.worstMarker[worstFrame] >= 0 ? r.markers[r.worstMarker[worstFrame]].c_str() : "-",
                r.time[worstFrame]);
    std::printf("wrote %s and %s\n", out.c_str(), errorsPath.c_str());
    return kExitOk;
}
}  // namespace

void addIkCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<IkOptions>();
    CLI::App* cmd = app.add_subcommand(
        "ik", "inverse kinematics: the model's pose in every frame of a marker trial (OpenSim's IK tool)");
    cmd->footer(
        "Per frame, the weighted least-squares fit of the model's markers to the trial's (.trc, mm or m),\n"
        "with OpenSim's coordinate tasks, coordinate ranges (clamped) and locked coordinates. The setup is\n"
        "OpenSim's InverseKinematicsTool XML: marker and coordinate tasks, time_range, and (when --markers\n"
        "or --out are not given) marker_file and output_motion_file, relative to the setup's folder.\n"
        "Writes the motion (.mot, degrees) and beside it <out>_marker_errors.sto: per frame the total\n"
        "squared error, RMS and largest marker error (m) and the worst marker.\n\n"
        "Examples:\n"
        "  sinew ik subject01_simbody.osim --markers walk1.trc --setup subject01_Setup_IK.xml --out walk1_ik.mot\n"
        "  sinew ik model.osim --markers walk.trc --weight R.Heel=10 --threads 0 --out walk_ik.mot");
    cmd->add_option("MODEL", o->model, "model file (.yaml, .osim), folder with model.yaml, or shipped model name")
        ->required();
    cmd->add_option("--markers", o->markers, "marker trajectories (.trc)")->type_name("FILE");
    cmd->add_option("--setup", o->setup, "OpenSim InverseKinematicsTool setup (.xml)")->type_name("FILE");
    cmd->add_option("--weight", o->weights, "marker weight MARKER=W (repeatable; W=0 drops a marker)")
        ->type_name("MARKER=W")
        ->check(finiteNumbersIn());
    cmd->add_option("--threads", o->threads, "worker threads (0: all cores; default 1)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--out", o->out, "output motion (.mot)")->type_name("FILE");
    cmd->callback([o, &run] { run = [o] { return runIk(*o); }; });
}

}  // namespace sinew
