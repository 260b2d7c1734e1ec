#include "scaling/marker_placement.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "inverse/inverse_kinematics.h"
#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

ModelSpec placeMarkers(const ModelSpec& scaled, const MarkerPlacerSetup& setup, const MarkerTrajectories& trial,
                       const DiagnosticPolicy& diagnostics, MarkerPlacement* placement) {
    DiagnosticList errors;
    const SourceLocation rangeWhere = setup.timeRangeWhere.line ? setup.timeRangeWhere : setup.where;
    if (trial.numFrames() == 0 || trial.time.front() > setup.timeRange[1] || trial.time.back() < setup.timeRange[0])
        throw ModelError(rangeWhere, "MarkerPlacer",
                         "no frame of " + trial.file + " lies in the time range " + std::to_string(setup.timeRange[0]) +
                             " to " + std::to_string(setup.timeRange[1]) + " s");
    // MarkerPlacer clips the range to the trial's times.
    const double t0 = std::max(setup.timeRange[0], trial.time.front());
    const double t1 = std::min(setup.timeRange[1], trial.time.back());

    // Model::deleteUnusedMarkers: markers the trial does not have leave the model.
    ModelSpec out = scaled;
    MarkerPlacement result;
    std::vector<MarkerSpec> kept;
    for (const MarkerSpec& m : out.markers) {
        if (trial.findMarker(m.name) >= 0) kept.push_back(m);
        else result.removed.push_back(m.name);
    }
    out.markers = kept;
    if (!result.removed.empty()) {
        std::string names;
        for (const std::string& n : result.removed) names += (names.empty() ? "" : ", ") + n;
        diagnostics.warning(setup.markerFileWhere, "MarkerPlacer",
                            "model markers not in " + trial.file + " are removed (as OpenSim): " + names);
    }

    const Model model(out);
    // The fit's target: TimeSeriesTable::averageRow, the mean of the rows whose
    // time lies in [t0, t1] (MarkerPlacer solves IK on that one row, while it
    // moves the markers onto MarkerData::averageFrames' mean, below).
    MarkerTrajectories target;
    target.file = trial.file;
    target.units = trial.units;
    target.time = {t0};
    InverseKinematicsOptions options;
    options.startTime = options.endTime = t0;
    options.timeRangeWhere = rangeWhere;
    for (const MarkerTask& task : setup.markerTasks) {
        if (!task.apply) continue;
        const std::string element = "IKMarkerTask '" + task.marker + "'";
        if (!scaled.findMarker(task.marker)) {
            errors.add(task.where, element, "the model has no marker '" + task.marker + "'");
            continue;
        }
        const int index = trial.findMarker(task.marker);
        if (index < 0) {
            diagnostics.warning(task.where, element,
                                "marker '" + task.marker + "' is not in " + trial.file + ": not fitted");
            continue;
        }
        std::array<double, 3> sum{0, 0, 0};
        size_t count = 0;
        bool missing = false;
        for (size_t f = 0; f < trial.numFrames(); ++f) {
            if (trial.time[f] < t0 || trial.time[f] > t1) continue;
            if (count++ == 0 && target.frameNumbers.empty()) {
                target.frameNumbers = {trial.frameNumbers[f]};
                target.lines = {trial.lines[f]};
            }
            if (trial.isMissing(f, index)) missing = true;
            else
                for (int i = 0; i < 3; ++i) sum[i] += trial.position(f, index)[i];
        }
        if (count == 0) {
            errors.add(rangeWhere, "MarkerPlacer",
                       "no frame of " + trial.file + " has its time in " + std::to_string(t0) + " to " +
                           std::to_string(t1) + " s");
            break;
        }
        if (missing) {
            diagnostics.warning(task.where, element,
                                "marker '" + task.marker + "' is missing in frames of " + trial.file +
                                    " in the time range: not fitted");
            continue;
        }
        target.names.push_back(task.marker);
        target.positions.push_back({sum[0] / count, sum[1] / count, sum[2] / count});
        options.markerWeights.push_back({task.marker, task.weight, task.where});
    }
    for (const CoordinateTask& task : setup.coordinateTasks) {
        if (!task.apply) continue;
        const std::string element = "IKCoordinateTask '" + task.coordinate + "'";
        if (model.findCoordinate(task.coordinate) < 0) {
            errors.add(task.where, element,
                       scaled.findCoordinate(task.coordinate)
                           ? "'" + task.coordinate + "' follows a coupling: it cannot be a task of its own"
                           : "the model has no coordinate '" + task.coordinate + "'");
            continue;
        }
        if (task.valueType == CoordinateTask::Value::FromFile) {
            errors.add(task.where, element, "from_file coordinate tasks are not supported (coordinate files are not "
                                            "read); use default_value or manual_value");
            continue;
        }
        IKCoordinateTask t;
        t.coordinate = task.coordinate;
        t.weight = task.weight;
        t.valueType = task.valueType == CoordinateTask::Value::Manual ? IKCoordinateTask::ValueType::ManualValue
                                                                      : IKCoordinateTask::ValueType::DefaultValue;
        t.value = task.value;
        t.where = task.where;
        options.coordinateTasks.push_back(std::move(t));
    }
    if (target.names.empty() && errors.empty())
        errors.add(setup.where, "MarkerPlacer", "no marker task names a marker of both the model and " + trial.file +
                                                    ": there is nothing to fit the static pose to");
    errors.throwIfAny();

    const InverseKinematicsResult ik = solveInverseKinematics(model, target, options, diagnostics);
    result.fit.pose = ik.poses[0];
    result.fit.rmsError = ik.rmsError[0];
    result.fit.maxError = ik.maxError[0];
    result.fit.worstMarker = ik.worstMarker[0] >= 0 ? ik.markers[ik.worstMarker[0]] : "";
    result.fit.iterations = ik.iterations[0];
    // OpenSim's MarkerPlacer stops its Assembler at AssemblySolver's default
    // accuracy, 1e-4, short of the minimum found above (on gait2354 subject01
    // 0.59 degrees of lumbar bending away, which moves the torso markers 9 mm).
    // The markers are placed at OpenSim's pose, so that a subject scaled here
    // carries the markers OpenSim's would; the exact fit stays in result.exactFit.
    result.exactFit = result.fit;
    const std::vector<double> asOpenSim = assembleFrameAsOpenSim(model, target, 0, options, 1e-4, DiagnosticPolicy{});
    if (!asOpenSim.empty()) {
        GeometryWorkspace fitted(model);
        fitted.setPose(asOpenSim);
        double sum = 0, worst = -1;
        std::string worstName;
        size_t n = 0;
        for (const IKMarkerWeight& w : options.markerWeights) {
            const int mi = fitted.findMarker(w.marker), ti = target.findMarker(w.marker);
            if (mi < 0 || ti < 0 || w.weight <= 0) continue;
            double p[3];
            fitted.markerPositions(&mi, 1, p);
            const auto& x = target.position(0, ti);
            const double e2 = (p[0] - x[0]) * (p[0] - x[0]) + (p[1] - x[1]) * (p[1] - x[1]) + (p[2] - x[2]) * (p[2] - x[2]);
            sum += e2;
            ++n;
            if (e2 > worst) {
                worst = e2;
                worstName = w.marker;
            }
        }
        result.fit.pose = asOpenSim;
        result.fit.rmsError = n ? std::sqrt(sum / n) : 0.0;
        result.fit.maxError = worst > 0 ? std::sqrt(worst) : 0.0;
        result.fit.worstMarker = worstName;
        result.fit.iterations = 0;
        result.asOpenSim = true;
    }

    // MarkerPlacer::moveModelMarkersToPose: onto MarkerData::averageFrames' mean.
    result.averaged = averageFrames(trial, t0, t1, setup.maxMarkerMovement, diagnostics);
    GeometryWorkspace workspace(model);
    workspace.setPose(result.fit.pose);
    for (MarkerSpec& m : out.markers) {
        if (m.fixed) continue;
        const int index = result.averaged.findMarker(m.name);
        if (index < 0) continue;
        if (result.averaged.isMissing(0, index)) {
            diagnostics.warning(setup.markerFileWhere, "MarkerPlacer",
                                "marker '" + m.name + "' has no position in " + trial.file +
                                    " over the time range: not moved");
            continue;
        }
        const auto& x = result.averaged.position(0, index);
        if (m.segment == "ground") {
            m.location = {x[0], x[1], x[2]};
        } else {
            std::array<double, 9> R;
            std::array<double, 3> p;
            workspace.segmentPose(m.segment, R, p);
            const double d[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
            // p_S = R_GS^T (x - p_GS)
            for (int i = 0; i < 3; ++i) m.location[i] = R[i] * d[0] + R[3 + i] * d[1] + R[6 + i] * d[2];
        }
        result.moved.push_back(m.name);
    }
    if (placement) *placement = std::move(result);
    return out;
}

}  // namespace sinew
