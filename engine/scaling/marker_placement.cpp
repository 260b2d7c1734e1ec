#include "scaling/marker_placement.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "model/model.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

// Solves A x = b for a symmetric positive definite A (n x n, row-major) by
// Cholesky; false if A is not positive definite.
bool solveCholesky(std::vector<double> A, std::vector<double>& x, size_t n) {
    for (size_t j = 0; j < n; ++j) {
        double d = A[j * n + j];
        for (size_t k = 0; k < j; ++k) d -= A[j * n + k] * A[j * n + k];
        if (!(d > 0.0)) return false;
        const double l = std::sqrt(d);
        A[j * n + j] = l;
        for (size_t i = j + 1; i < n; ++i) {
            double s = A[i * n + j];
            for (size_t k = 0; k < j; ++k) s -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = s / l;
        }
    }
    for (size_t i = 0; i < n; ++i) {
        double s = x[i];
        for (size_t k = 0; k < i; ++k) s -= A[i * n + k] * x[k];
        x[i] = s / A[i * n + i];
    }
    for (size_t i = n; i-- > 0;) {
        double s = x[i];
        for (size_t k = i + 1; k < n; ++k) s -= A[k * n + i] * x[k];
        x[i] = s / A[i * n + i];
    }
    return true;
}

struct MarkerOnSegment {
    std::string segment;
    std::array<double, 3> location;
    std::array<double, 3> target;
    double sqrtWeight;
};

class StaticPoseProblem {
public:
    StaticPoseProblem(const Model& model, std::vector<MarkerOnSegment> markers, std::vector<CoordinateTarget> coords)
        : model_(model), workspace_(model), markers_(std::move(markers)), coords_(std::move(coords)),
          n_(model.coordinates().size()), jacobian_(3 * n_) {}

    size_t numResiduals() const { return 3 * markers_.size() + coords_.size(); }

    // Residuals r (weighted) and, if J is given, dr/dq (row-major, rows x n).
    double evaluate(const std::vector<double>& q, std::vector<double>& r, std::vector<double>* J) {
        workspace_.setPose(q);
        r.assign(numResiduals(), 0.0);
        if (J) J->assign(numResiduals() * n_, 0.0);
        size_t row = 0;
        std::array<double, 3> p;
        for (const MarkerOnSegment& m : markers_) {
            workspace_.stationJacobian(m.segment, m.location, p, jacobian_.data(), jacobian_.size());
            for (int i = 0; i < 3; ++i, ++row) {
                r[row] = m.sqrtWeight * (p[i] - m.target[i]);
                if (J)
                    for (size_t c = 0; c < n_; ++c) (*J)[row * n_ + c] = m.sqrtWeight * jacobian_[i * n_ + c];
            }
        }
        for (const CoordinateTarget& c : coords_) {
            const double w = std::sqrt(c.weight);
            r[row] = w * (q[c.coordinate] - c.value);
            if (J) (*J)[row * n_ + c.coordinate] = w;
            ++row;
        }
        double cost = 0.0;
        for (double v : r) cost += v * v;
        return cost;
    }

    std::array<double, 3> markerInGround(size_t i) {
        std::array<double, 9> R;
        std::array<double, 3> p;
        workspace_.segmentPose(markers_[i].segment, R, p);
        const auto& l = markers_[i].location;
        return {p[0] + R[0] * l[0] + R[1] * l[1] + R[2] * l[2], p[1] + R[3] * l[0] + R[4] * l[1] + R[5] * l[2],
                p[2] + R[6] * l[0] + R[7] * l[1] + R[8] * l[2]};
    }

private:
    const Model& model_;
    GeometryWorkspace workspace_;
    std::vector<MarkerOnSegment> markers_;
    std::vector<CoordinateTarget> coords_;
    size_t n_;
    std::vector<double> jacobian_;
};

std::vector<MarkerOnSegment> markersOnSegments(const Model& model, const std::vector<MarkerTarget>& targets) {
    // Simbody's Markers goal is the weighted mean of the squared errors,
    // sum w_i |e_i|^2 / sum w_i (Simbody AssemblyCondition_Markers.cpp), added
    // with weight 1 beside each coordinate goal's w_c (q - v)^2
    // (OpenSim AssemblySolver::setupGoals).
    double total = 0.0;
    for (const MarkerTarget& t : targets)
        if (t.weight > 0.0) total += t.weight;
    std::vector<MarkerOnSegment> out;
    for (const MarkerTarget& t : targets) {
        const MarkerSpec* m = model.spec().findMarker(t.marker);
        if (!m) throw std::invalid_argument("fitStaticPose: no marker '" + t.marker + "' in the model");
        if (!(t.weight > 0.0)) continue;
        out.push_back({m->segment, {m->location[0], m->location[1], m->location[2]},
                       {t.position[0], t.position[1], t.position[2]}, std::sqrt(t.weight / total)});
    }
    return out;
}

}  // namespace

StaticPoseFit fitStaticPose(const Model& model, const std::vector<MarkerTarget>& markers,
                            const std::vector<CoordinateTarget>& coordinates, const std::vector<double>& initialPose) {
    const std::vector<MarkerOnSegment> onSegments = markersOnSegments(model, markers);
    if (onSegments.empty())
        throw ModelError(SourceLocation{}, "", "no marker with a positive weight to fit the static pose to");
    StaticPoseProblem problem(model, onSegments, coordinates);
    const auto& coords = model.coordinates();
    const size_t n = coords.size();
    std::vector<size_t> free;
    for (size_t c = 0; c < n; ++c)
        if (!coords[c].locked) free.push_back(c);
    auto project = [&](std::vector<double>& q) {
        for (size_t c = 0; c < n; ++c) {
            if (coords[c].locked) q[c] = coords[c].defaultValue;
            else if (coords[c].clamped) q[c] = std::min(std::max(q[c], coords[c].rangeMin), coords[c].rangeMax);
        }
    };

    StaticPoseFit fit;
    fit.pose = initialPose;
    project(fit.pose);
    std::vector<double> r, J, rTrial;
    double cost = problem.evaluate(fit.pose, r, &J);
    const size_t m = problem.numResiduals(), k = free.size();
    double lambda = 1e-3;
    // Levenberg-Marquardt (Marquardt's diagonal scaling), each step projected
    // onto the clamped ranges; stops when a step no longer changes the pose
    // (1e-12 rad or m) or the cost (relative 1e-15).
    for (int iteration = 0; iteration < 500; ++iteration) {
        fit.iterations = iteration + 1;
        std::vector<double> H(k * k, 0.0), g(k, 0.0);
        for (size_t row = 0; row < m; ++row)
            for (size_t a = 0; a < k; ++a) {
                const double ja = J[row * n + free[a]];
                if (ja == 0.0) continue;
                g[a] += ja * r[row];
                for (size_t b = 0; b < k; ++b) H[a * k + b] += ja * J[row * n + free[b]];
            }
        bool accepted = false;
        double stepSize = 0.0;
        for (int attempt = 0; attempt < 30 && !accepted; ++attempt) {
            std::vector<double> A = H, step(k);
            for (size_t a = 0; a < k; ++a) {
                A[a * k + a] += lambda * std::max(H[a * k + a], 1e-12);
                step[a] = -g[a];
            }
            if (!solveCholesky(A, step, k)) {
                lambda *= 10.0;
                continue;
            }
            std::vector<double> q = fit.pose;
            for (size_t a = 0; a < k; ++a) q[free[a]] += step[a];
            project(q);
            stepSize = 0.0;
            for (size_t c = 0; c < n; ++c) stepSize = std::max(stepSize, std::abs(q[c] - fit.pose[c]));
            const double trialCost = problem.evaluate(q, rTrial, nullptr);
            if (trialCost <= cost) {
                const double decrease = cost - trialCost;
                fit.pose = q;
                lambda = std::max(lambda / 3.0, 1e-12);
                accepted = true;
                cost = problem.evaluate(fit.pose, r, &J);
                if (stepSize < 1e-12 || decrease <= 1e-15 * cost) iteration = 1 << 20;
            } else {
                lambda *= 4.0;
            }
        }
        if (!accepted) break;
    }
    problem.evaluate(fit.pose, r, nullptr);
    double sum = 0.0;
    for (size_t i = 0; i < onSegments.size(); ++i) {
        const auto p = problem.markerInGround(i);
        double e2 = 0.0;
        for (int j = 0; j < 3; ++j) e2 += std::pow(p[j] - onSegments[i].target[j], 2);
        sum += e2;
        if (std::sqrt(e2) > fit.maxError) {
            fit.maxError = std::sqrt(e2);
            size_t seen = 0;
            for (const MarkerTarget& t : markers)
                if (t.weight > 0.0 && seen++ == i) fit.worstMarker = t.marker;
        }
    }
    fit.rmsError = std::sqrt(sum / static_cast<double>(onSegments.size()));
    return fit;
}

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
    // The fit's targets: TimeSeriesTable::averageRow, the mean of the rows whose
    // time lies in [t0, t1] (MarkerPlacer solves IK on that, while it moves the
    // markers onto MarkerData::averageFrames' mean, below).
    std::vector<MarkerTarget> targets;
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
        Vec3d sum{0, 0, 0};
        size_t count = 0;
        bool missing = false;
        for (size_t f = 0; f < trial.numFrames(); ++f) {
            if (trial.time[f] < t0 || trial.time[f] > t1) continue;
            ++count;
            if (trial.isMissing(f, index)) {
                missing = true;
                continue;
            }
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
        targets.push_back({task.marker, {sum[0] / count, sum[1] / count, sum[2] / count}, task.weight});
    }
    std::vector<CoordinateTarget> coordinateTargets;
    for (const CoordinateTask& task : setup.coordinateTasks) {
        if (!task.apply) continue;
        const std::string element = "IKCoordinateTask '" + task.coordinate + "'";
        const int c = model.findCoordinate(task.coordinate);
        if (c < 0) {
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
        const double value =
            task.valueType == CoordinateTask::Value::Manual ? task.value : model.coordinates()[c].defaultValue;
        coordinateTargets.push_back({c, value, task.weight});
    }
    errors.throwIfAny();

    result.fit = fitStaticPose(model, targets, coordinateTargets, model.defaultPose());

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
