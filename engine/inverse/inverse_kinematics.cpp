#include "inverse/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "analysis/parallel.h"
#include "math/scalar_function.h"
#include "model/model.h"
#include "model/model_impl.h"
#include "motion/marker_file.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"
#include "table/storage_file.h"
#include "table/table.h"

namespace sinew {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// What every frame shares: the markers in use, the free coordinates, the tasks.
struct Problem {
    std::vector<int> modelMarker;   // per marker in use: index in ModelSpec::markers
    std::vector<int> trialMarker;   // ... and in the trial
    std::vector<double> weight;     // ... its weight
    std::vector<int> freeCoordinate;            // free variable j -> model coordinate
    std::vector<int> variableOf;                // model coordinate -> free variable, or -1
    std::vector<double> lower, upper;           // per free variable (clamped ranges, else infinite)
    // Per marker in use: the free variables that can move it (structural
    // non-zeros of its Jacobian columns) and their model coordinates.
    std::vector<std::vector<int>> markerVariables;
    struct Task {
        int variable;  // free variable (locked coordinates have no task)
        double weight;
        IKCoordinateTask::ValueType type;
        double value;
        const ScalarFunction* trajectory;
    };
    std::vector<Task> tasks;
    std::vector<double> initialPose;            // the model's defaults
};

// One thread's solver: a workspace and the scratch of one frame's iterations.
class FrameSolver {
public:
    FrameSolver(const Model& model, const Problem& problem)
        : problem_(problem), ws_(model), nc_(model.coordinates().size()), n_(problem.freeCoordinate.size()) {
        const size_t nm = problem.modelMarker.size();
        active_.reserve(nm);
        target_.resize(3 * nm);
        p_.resize(3 * nm);
        J_.resize(3 * nm * nc_);
        pTrial_.resize(3 * nm);
        JTrial_.resize(3 * nm * nc_);
        S_.assign(n_ * n_, 0.0);
        for (auto* v : {&gOld_, &s_, &y_, &ySharp_, &Ss_, &v_}) v->assign(n_, 0.0);
        H_.resize(n_ * n_);
        A_.resize(n_ * n_);
        g_.resize(n_);
        step_.resize(n_);
        fixed_.resize(n_);
        taskValue_.resize(problem.tasks.size());
    }

    GeometryWorkspace& workspace() { return ws_; }

    // Solves one frame from `q` (in: the start, out: the solution); returns
    // the iterations (trial points evaluated).
    int solve(const MarkerTrajectories& trial, size_t frame, std::vector<double>& q, double tolerance,
              int maxIterations) {
        setFrame(trial, frame);
        double f = evaluate(q, p_, J_);
        assembleNormalEquations(q);
        double mu = 1e-8;
        int iterations = 0;
        std::vector<double>& trialQ = trialQ_;
        trialQ.resize(nc_);
        while (iterations < maxIterations) {
            if (!solveStep(mu, true)) {
                // The secant term made the model indefinite: forget it (Gauss-Newton).
                std::fill(S_.begin(), S_.end(), 0.0);
                solveStep(mu, false);
            }
            trialQ = q;
            double largest = 0;
            for (size_t j = 0; j < n_; ++j) {
                const int c = problem_.freeCoordinate[j];
                const double v = std::clamp(q[c] + step_[j], problem_.lower[j], problem_.upper[j]);
                largest = std::max(largest, std::fabs(v - q[c]));
                trialQ[c] = v;
            }
            if (largest == 0) break;  // at a bounded minimum
            ++iterations;
            const double fTrial = evaluate(trialQ, pTrial_, JTrial_);
            // Rounding: f is known to about 1e-16 f, so changes below 1e-13 f
            // say nothing about the step; the frame is solved.
            const bool resolved = std::fabs(f - fTrial) <= 1e-13 * f;
            if (fTrial <= f) {
                for (size_t j = 0; j < n_; ++j)
                    s_[j] = trialQ[problem_.freeCoordinate[j]] - q[problem_.freeCoordinate[j]];
                secantResidualChange();  // needs J at both points, before the swap
                q.swap(trialQ);
                p_.swap(pTrial_);
                J_.swap(JTrial_);
                f = fTrial;
                gOld_ = g_;
                assembleNormalEquations(q);
                updateSecant();
                mu = std::max(mu * 0.1, 1e-12);
                if (largest < tolerance || resolved) break;
            } else {
                // Levenberg-Marquardt: a shorter, more gradient-like step from
                // the same model. Below the tolerance a rejected step is
                // rounding: the frame is solved.
                if (largest < tolerance || resolved) break;
                mu *= 10;
                if (mu > 1e12) break;
            }
        }
        return iterations;
    }

    // The unweighted marker errors at the last evaluated pose (the solution).
    void errors(double& total, double& rms, double& max, int& worst) const {
        total = 0;
        max = 0;
        worst = -1;
        for (size_t k = 0; k < active_.size(); ++k) {
            double e2 = 0;
            for (int i = 0; i < 3; ++i) {
                const double e = p_[3 * k + i] - target_[3 * k + i];
                e2 += e * e;
            }
            total += e2;
            if (worst < 0 || e2 > max) {
                max = e2;
                worst = active_[k];
            }
        }
        rms = active_.empty() ? 0 : std::sqrt(total / active_.size());
        max = std::sqrt(max);
    }

    // After a solve: the pivots of the undamped normal equations, in free
    // variable order (LDL^T without pivoting): a pivot that vanishes against
    // its diagonal marks a variable that the markers and tasks do not fix
    // given the ones before it.
    std::vector<int> undeterminedVariables() {
        std::vector<int> out;
        A_ = H_;
        double largest = 0;
        for (size_t j = 0; j < n_; ++j) largest = std::max(largest, H_[j * n_ + j]);
        for (size_t j = 0; j < n_; ++j) {
            double d = A_[j * n_ + j];
            for (size_t k = 0; k < j; ++k) d -= A_[j * n_ + k] * A_[j * n_ + k];
            if (!(d > 1e-10 * std::max(H_[j * n_ + j], 1e-300)) || H_[j * n_ + j] <= 1e-14 * largest) {
                out.push_back(static_cast<int>(j));
                for (size_t i = j; i < n_; ++i) A_[i * n_ + j] = 0;
                continue;
            }
            const double l = std::sqrt(d);
            A_[j * n_ + j] = l;
            for (size_t i = j + 1; i < n_; ++i) {
                double s = A_[i * n_ + j];
                for (size_t k = 0; k < j; ++k) s -= A_[i * n_ + k] * A_[j * n_ + k];
                A_[i * n_ + j] = s / l;
            }
        }
        return out;
    }

private:
    void setFrame(const MarkerTrajectories& trial, size_t frame) {
        active_.clear();
        activeModel_.clear();
        weightTotal_ = 0;
        for (size_t k = 0; k < problem_.modelMarker.size(); ++k) {
            if (trial.isMissing(frame, problem_.trialMarker[k])) continue;
            const auto& x = trial.position(frame, problem_.trialMarker[k]);
            const size_t a = active_.size();
            for (int i = 0; i < 3; ++i) target_[3 * a + i] = x[i];
            active_.push_back(static_cast<int>(k));
            activeModel_.push_back(problem_.modelMarker[k]);
            weightTotal_ += problem_.weight[k];
        }
        const double t = trial.time[frame];
        for (size_t i = 0; i < problem_.tasks.size(); ++i) {
            const Problem::Task& task = problem_.tasks[i];
            taskValue_[i] = task.type == IKCoordinateTask::ValueType::FromFile ? task.trajectory->value(t) : task.value;
        }
    }

    // f(q); realizes q and writes the marker positions and Jacobians to `p`, `J`.
    double evaluate(const std::vector<double>& q, std::vector<double>& p, std::vector<double>& J) {
        ws_.setPose(q);
        const size_t m = active_.size();
        ws_.markerJacobians(activeModel_.data(), m, p.data(), J.data());
        double f = 0;
        if (weightTotal_ > 0)
            for (size_t a = 0; a < m; ++a) {
                double e2 = 0;
                for (int i = 0; i < 3; ++i) {
                    const double e = p[3 * a + i] - target_[3 * a + i];
                    e2 += e * e;
                }
                f += problem_.weight[active_[a]] * e2;
            }
        f = weightTotal_ > 0 ? f / (2 * weightTotal_) : 0;
        for (size_t i = 0; i < problem_.tasks.size(); ++i) {
            const Problem::Task& task = problem_.tasks[i];
            const double e = q[problem_.freeCoordinate[task.variable]] - taskValue_[i];
            f += 0.5 * task.weight * e * e;
        }
        return f;
    }

    // Gauss-Newton: H = J_r^T J_r, g = J_r^T r for the residuals
    // r = sqrt(w_i / W) (p_i - x_i) and sqrt(w_k) (q_k - v_k), from the
    // Jacobians of the last evaluate(); only each marker's structural columns.
    void assembleNormalEquations(const std::vector<double>& q) {
        std::fill(H_.begin(), H_.end(), 0.0);
        std::fill(g_.begin(), g_.end(), 0.0);
        for (size_t a = 0; a < active_.size(); ++a) {
            const int k = active_[a];
            const double s = weightTotal_ > 0 ? problem_.weight[k] / weightTotal_ : 0;
            const std::vector<int>& vars = problem_.markerVariables[k];
            const double* J = &J_[3 * a * nc_];
            for (int i = 0; i < 3; ++i) {
                const double* row = J + i * nc_;
                const double e = s * (p_[3 * a + i] - target_[3 * a + i]);
                for (size_t x = 0; x < vars.size(); ++x) {
                    const int jx = vars[x];
                    const double Jx = row[problem_.freeCoordinate[jx]];
                    if (Jx == 0) continue;
                    g_[jx] += Jx * e;
                    const double sJx = s * Jx;
                    for (size_t y = 0; y <= x; ++y) {
                        const int jy = vars[y];
                        H_[jx * n_ + jy] += sJx * row[problem_.freeCoordinate[jy]];
                    }
                }
            }
        }
        for (size_t i = 0; i < problem_.tasks.size(); ++i) {
            const Problem::Task& task = problem_.tasks[i];
            const int j = task.variable;
            g_[j] += task.weight * (q[problem_.freeCoordinate[j]] - taskValue_[i]);
            H_[j * n_ + j] += task.weight;
        }
        // markerVariables are increasing, so only H's lower triangle was filled.
        for (size_t j = 0; j < n_; ++j)
            for (size_t i = 0; i < j; ++i) H_[i * n_ + j] = H_[j * n_ + i];
        // The bounds' active set: a variable at a bound whose gradient pushes
        // it outwards stays there this step (projected Gauss-Newton).
        for (size_t j = 0; j < n_; ++j) {
            const double v = q[problem_.freeCoordinate[j]];
            fixed_[j] = (v <= problem_.lower[j] && g_[j] > 0) || (v >= problem_.upper[j] && g_[j] < 0);
        }
    }

    // (H + S + mu diag(H) + eps I) step = -g on the variables not fixed, by
    // Cholesky (S only `withSecant`). False when the matrix is not positive
    // definite (only possible with S).
    bool solveStep(double mu, bool withSecant) {
        double largest = 0;
        for (size_t j = 0; j < n_; ++j) largest = std::max(largest, H_[j * n_ + j]);
        const double eps = 1e-12 * std::max(largest, 1e-12);
        for (size_t i = 0; i < n_; ++i)
            for (size_t j = 0; j <= i; ++j) {
                double v = (fixed_[i] || fixed_[j]) ? (i == j ? 1.0 : 0.0)
                                                    : H_[i * n_ + j] + (withSecant ? S_[i * n_ + j] : 0.0);
                if (i == j && !fixed_[i]) v += mu * H_[i * n_ + i] + eps;
                A_[i * n_ + j] = v;
            }
        for (size_t j = 0; j < n_; ++j) {
            double d = A_[j * n_ + j];
            for (size_t k = 0; k < j; ++k) d -= A_[j * n_ + k] * A_[j * n_ + k];
            if (withSecant && !(d > eps)) return false;
            const double l = std::sqrt(std::max(d, eps));
            A_[j * n_ + j] = l;
            for (size_t i = j + 1; i < n_; ++i) {
                double s = A_[i * n_ + j];
                for (size_t k = 0; k < j; ++k) s -= A_[i * n_ + k] * A_[j * n_ + k];
                A_[i * n_ + j] = s / l;
            }
        }
        for (size_t i = 0; i < n_; ++i) {  // L y = -g
            double s = fixed_[i] ? 0.0 : -g_[i];
            for (size_t k = 0; k < i; ++k) s -= A_[i * n_ + k] * step_[k];
            step_[i] = s / A_[i * n_ + i];
        }
        for (size_t i = n_; i-- > 0;) {  // L^T step = y
            double s = step_[i];
            for (size_t k = i + 1; k < n_; ++k) s -= A_[k * n_ + i] * step_[k];
            step_[i] = s / A_[i * n_ + i];
        }
        for (size_t j = 0; j < n_; ++j)
            if (fixed_[j]) step_[j] = 0;
        return true;
    }

    // The markers are far from their model positions (RMS 2 cm in a walk), so
    // Gauss-Newton alone converges only linearly: the Hessian's second-order
    // term S = sum_i r_i d2r_i/dq2 is not small. It is estimated by the
    // structured secant update of Dennis, Gay & Welsch (ACM TOMS 7:348, 1981;
    // NL2SOL) from y# = (J_new - J_old)^T r_new, which S s should equal, and
    // kept from frame to frame (it changes slowly along a trial).
    void secantResidualChange() {
        std::fill(ySharp_.begin(), ySharp_.end(), 0.0);
        for (size_t a = 0; a < active_.size(); ++a) {
            const int k = active_[a];
            const double w = weightTotal_ > 0 ? problem_.weight[k] / weightTotal_ : 0;
            const std::vector<int>& vars = problem_.markerVariables[k];
            for (int i = 0; i < 3; ++i) {
                const double* rowNew = &JTrial_[(3 * a + i) * nc_];
                const double* rowOld = &J_[(3 * a + i) * nc_];
                const double e = w * (pTrial_[3 * a + i] - target_[3 * a + i]);
                for (int j : vars) {
                    const int c = problem_.freeCoordinate[j];
                    ySharp_[j] += (rowNew[c] - rowOld[c]) * e;
                }
            }
        }
    }

    void updateSecant() {
        double sy = 0, ss = 0, yy = 0;
        for (size_t j = 0; j < n_; ++j) {
            y_[j] = g_[j] - gOld_[j];
            sy += s_[j] * y_[j];
            ss += s_[j] * s_[j];
            yy += y_[j] * y_[j];
        }
        if (!(sy > 1e-12 * std::sqrt(ss * yy))) return;
        double sSs = 0, sYs = 0;
        for (size_t i = 0; i < n_; ++i) {
            double v = 0;
            for (size_t j = 0; j < n_; ++j) v += S_[i * n_ + j] * s_[j];
            Ss_[i] = v;
            sSs += s_[i] * v;
            sYs += s_[i] * ySharp_[i];
        }
        // NL2SOL's sizing: shrink S when it overestimates the curvature along s.
        const double tau = sSs > 0 ? std::min(1.0, std::fabs(sYs) / sSs) : 1.0;
        double vs = 0;
        for (size_t i = 0; i < n_; ++i) {
            Ss_[i] *= tau;
            v_[i] = ySharp_[i] - Ss_[i];
            vs += v_[i] * s_[i];
        }
        for (size_t i = 0; i < n_; ++i)
            for (size_t j = 0; j < n_; ++j)
                S_[i * n_ + j] = tau * S_[i * n_ + j] + (v_[i] * y_[j] + y_[i] * v_[j]) / sy - vs * y_[i] * y_[j] / (sy * sy);
    }

    const Problem& problem_;
    GeometryWorkspace ws_;
    size_t nc_, n_;
    std::vector<int> active_, activeModel_;
    double weightTotal_ = 0;
    std::vector<double> target_, p_, J_, H_, A_, g_, step_, taskValue_, trialQ_;
    std::vector<double> pTrial_, JTrial_;             // at the trial point
    std::vector<double> S_, gOld_, s_, y_, ySharp_, Ss_, v_;  // the secant term and its update
    std::vector<char> fixed_;
};

std::string number(double v) {
    std::ostringstream o;
    o << v;
    return o.str();
}

std::string segmentOfCoordinate(const Model& model, int c) {
    const ModelCoordinate& mc = model.coordinates()[c];
    for (const JointSpec& j : model.spec().joints)
        if (j.name == mc.joint) return j.child;
    return "";
}

Problem setUp(const Model& model, const MarkerTrajectories& trial, const InverseKinematicsOptions& options,
              const DiagnosticPolicy& diagnostics) {
    Problem pb;
    const ModelSpec& spec = model.spec();
    const size_t nc = model.coordinates().size();
    pb.initialPose = model.defaultPose();
    pb.variableOf.assign(nc, -1);
    for (size_t c = 0; c < nc; ++c) {
        const ModelCoordinate& mc = model.coordinates()[c];
        if (mc.locked) continue;
        pb.variableOf[c] = static_cast<int>(pb.freeCoordinate.size());
        pb.freeCoordinate.push_back(static_cast<int>(c));
        pb.lower.push_back(mc.clamped ? mc.rangeMin : -kInf);
        pb.upper.push_back(mc.clamped ? mc.rangeMax : kInf);
    }

    auto modelMarkerIndex = [&](const std::string& name) {
        for (size_t i = 0; i < spec.markers.size(); ++i)
            if (spec.markers[i].name == name) return static_cast<int>(i);
        return -1;
    };
    if (options.markerWeights.empty()) {
        for (size_t i = 0; i < spec.markers.size(); ++i) {
            const int t = trial.findMarker(spec.markers[i].name);
            if (t < 0) continue;
            pb.modelMarker.push_back(static_cast<int>(i));
            pb.trialMarker.push_back(t);
            pb.weight.push_back(1.0);
        }
    } else {
        std::map<std::string, size_t> seen;
        for (const IKMarkerWeight& mw : options.markerWeights) {
            const std::string element = "marker task '" + mw.marker + "'";
            if (!(mw.weight >= 0) || !std::isfinite(mw.weight))
                throw ModelError(mw.where, element, "the weight must be a finite number >= 0, got " + number(mw.weight));
            const int m = modelMarkerIndex(mw.marker);
            if (m < 0) {
                diagnostics.warning(mw.where, element, "the model has no marker of this name; the task is ignored");
                continue;
            }
            const int t = trial.findMarker(mw.marker);
            if (t < 0) {
                diagnostics.warning(mw.where, element,
                                    "the marker file " + trial.file + " has no marker of this name; the task is ignored");
                continue;
            }
            if (mw.weight == 0) continue;
            const auto it = seen.find(mw.marker);
            if (it != seen.end()) {  // a later task for the same marker wins
                pb.weight[it->second] = mw.weight;
                continue;
            }
            seen[mw.marker] = pb.modelMarker.size();
            pb.modelMarker.push_back(m);
            pb.trialMarker.push_back(t);
            pb.weight.push_back(mw.weight);
        }
    }
    if (pb.modelMarker.empty())
        throw ModelError({trial.file, 0}, "",
                         "no marker to track: none of the model's markers (" + std::to_string(spec.markers.size()) +
                             ") is both weighted and in the marker file");

    for (const IKCoordinateTask& task : options.coordinateTasks) {
        const std::string element = "coordinate task '" + task.coordinate + "'";
        const int c = model.findCoordinate(task.coordinate);
        if (c < 0) {
            if (spec.findCoordinate(task.coordinate))
                throw ModelError(task.where, element,
                                 "the coordinate is coupled to another (a function of it); a task can only hold an "
                                 "independent coordinate");
            throw ModelError(task.where, element, "the model has no coordinate of this name");
        }
        if (!(task.weight >= 0) || !std::isfinite(task.weight))
            throw ModelError(task.where, element, "the weight must be a finite number >= 0");
        if (task.valueType == IKCoordinateTask::ValueType::FromFile && !task.trajectory)
            throw ModelError(task.where, element, "value_type from_file, but no coordinate file gives its values");
        // A locked coordinate stays at its value (OpenSim's AssemblySolver
        // locks it and drops the task).
        if (pb.variableOf[c] < 0 || task.weight == 0) continue;
        Problem::Task t{pb.variableOf[c], task.weight, task.valueType, task.value, task.trajectory.get()};
        if (task.valueType == IKCoordinateTask::ValueType::DefaultValue) t.value = model.coordinates()[c].defaultValue;
        pb.tasks.push_back(t);
    }

    GeometryWorkspace probe(model);
    for (int m : pb.modelMarker) {
        std::vector<int> vars;
        for (int c : probe.markerCoordinates(m))
            if (pb.variableOf[c] >= 0) vars.push_back(pb.variableOf[c]);
        pb.markerVariables.push_back(vars);
    }
    return pb;
}

}  // namespace

InverseKinematicsResult solveInverseKinematics(const Model& model, const MarkerTrajectories& trial,
                                               const InverseKinematicsOptions& options,
                                               const DiagnosticPolicy& diagnostics) {
    if (trial.time.empty()) throw ModelError({trial.file, 0}, "", "the marker file has no frames");
    const Problem pb = setUp(model, trial, options, diagnostics);

    // InverseKinematicsTool::run: the range clipped to the data, then the rows
    // nearest its ends (getNearestRowIndexForTime).
    const double t0 = trial.time.front(), t1 = trial.time.back();
    const double start = std::max(options.startTime, t0), end = std::min(options.endTime, t1);
    if (!(end >= start)) {
        std::ostringstream msg;
        msg << "no frames in the time range [" << options.startTime << ", " << options.endTime
            << "] s: the marker file " << trial.file << " spans [" << t0 << ", " << t1 << "] s";
        throw ModelError(options.timeRangeWhere, "time_range", msg.str());
    }
    const auto nearest = [&](double t) {
        const auto it = std::lower_bound(trial.time.begin(), trial.time.end(), t);
        if (it == trial.time.end()) return trial.time.size() - 1;
        size_t i = static_cast<size_t>(it - trial.time.begin());
        if (i > 0 && t - trial.time[i - 1] <= trial.time[i] - t) --i;
        return i;
    };
    const size_t first = nearest(start), last = nearest(end);
    const size_t count = last - first + 1;

    InverseKinematicsResult r;
    for (int m : pb.modelMarker) r.markers.push_back(model.spec().markers[m].name);
    r.time.assign(trial.time.begin() + first, trial.time.begin() + last + 1);
    r.poses.assign(count, {});
    r.totalSquaredError.assign(count, 0);
    r.rmsError.assign(count, 0);
    r.maxError.assign(count, 0);
    r.worstMarker.assign(count, -1);
    r.iterations.assign(count, 0);

    // The first frame alone first: its fit says which coordinates nothing
    // determines; the first block then starts from it (the same numbers it
    // would compute, from the same start).
    {
        FrameSolver solver(model, pb);
        std::vector<double> q = pb.initialPose;
        r.iterations[0] = solver.solve(trial, first, q, options.tolerance, options.maxIterations);
        r.poses[0] = q;
        solver.errors(r.totalSquaredError[0], r.rmsError[0], r.maxError[0], r.worstMarker[0]);
        for (int j : solver.undeterminedVariables()) {
            const int c = pb.freeCoordinate[j];
            const ModelCoordinate& mc = model.coordinates()[c];
            const std::string segment = segmentOfCoordinate(model, c);
            diagnostics.warning({trial.file, trial.lines[first]}, "coordinate '" + mc.name + "'",
                                "the tracked markers and coordinate tasks do not determine it (too few markers on "
                                "segment '" + segment + "' and the segments it carries); it keeps its value from the "
                                "frame before (the default, " +
                                    number(toDisplayUnits(mc.motion, mc.defaultValue)) + " " +
                                    displayUnit(mc.motion) + ", in the first frame)");
        }
    }

    parallelFor(
        count, options.threads,
        [&](size_t begin, size_t endBlock, std::atomic<size_t>& done) {
            FrameSolver solver(model, pb);
            std::vector<double> q = pb.initialPose;
            const size_t blockStart = begin;
            if (begin == 0) {
                q = r.poses[0];
                ++begin;
                ++done;
            }
            for (size_t i = begin; i < endBlock; ++i) {
                // The start: the previous frame's pose carried on at its
                // velocity (the two frames before), inside the ranges.
                if (i >= blockStart + 2 && options.extrapolate)
                    for (size_t j = 0; j < pb.freeCoordinate.size(); ++j) {
                        const int c = pb.freeCoordinate[j];
                        q[c] = std::clamp(2 * r.poses[i - 1][c] - r.poses[i - 2][c], pb.lower[j], pb.upper[j]);
                    }
                r.iterations[i] = solver.solve(trial, first + i, q, options.tolerance, options.maxIterations);
                r.poses[i] = q;
                solver.errors(r.totalSquaredError[i], r.rmsError[i], r.maxError[i], r.worstMarker[i]);
                ++done;
            }
        },
        options.progress);
    return r;
}

std::vector<double> assembleFrameAsOpenSim(const Model& model, const MarkerTrajectories& trial, size_t frame,
                                           const InverseKinematicsOptions& options, double accuracy,
                                           const DiagnosticPolicy& diagnostics) {
    if (frame >= trial.numFrames())
        throw std::invalid_argument("assembleFrameAsOpenSim: frame " + std::to_string(frame) + " of " +
                                    std::to_string(trial.numFrames()));
    const Problem pb = setUp(model, trial, options, diagnostics);
    const Model::Impl& m = model.impl();
    const ModelSpec& spec = model.spec();
    if (!m.followers.empty()) return {};
    for (int mk : pb.modelMarker)
        if (m.segments.at(spec.markers[mk].segment).drivenFrame >= 0) return {};

    SimTK::State s = m.defaultState;
    s.updTime() = trial.time[frame];
    SimTK::Assembler assembler(m.system);
    assembler.setAccuracy(accuracy);
    // AssemblySolver::setupGoals: locked coordinates are locked, clamped ones
    // restricted to their range.
    const auto& coordinates = model.coordinates();
    for (size_t c = 0; c < coordinates.size(); ++c) {
        const SimTK::MobilizerQIndex qx(m.coordinateMobility[c]);
        if (coordinates[c].locked) assembler.lockQ(m.coordinateBody[c], qx);
        else if (coordinates[c].clamped)
            assembler.restrictQ(m.coordinateBody[c], qx, coordinates[c].rangeMin, coordinates[c].rangeMax);
    }
    auto* markers = new SimTK::Markers();
    SimTK::Array_<SimTK::String> order;
    SimTK::Array_<SimTK::Vec3> observations;
    for (size_t k = 0; k < pb.modelMarker.size(); ++k) {
        const MarkerSpec& mk = spec.markers[pb.modelMarker[k]];
        markers->addMarker(mk.name, m.segments.at(mk.segment).body,
                           SimTK::Vec3(mk.location[0], mk.location[1], mk.location[2]), pb.weight[k]);
        order.push_back(mk.name);
        // A missing marker is NaN, which Simbody's Markers goal leaves out.
        const auto& x = trial.position(frame, pb.trialMarker[k]);
        observations.push_back(SimTK::Vec3(x[0], x[1], x[2]));
    }
    assembler.adoptAssemblyGoal(markers);
    markers->defineObservationOrder(order);
    markers->moveAllObservations(observations);
    for (const Problem::Task& task : pb.tasks) {
        const int c = pb.freeCoordinate[task.variable];
        const double value = task.type == IKCoordinateTask::ValueType::FromFile ? task.trajectory->value(trial.time[frame])
                                                                               : task.value;
        assembler.adoptAssemblyGoal(
            new SimTK::QValue(m.coordinateBody[c], SimTK::MobilizerQIndex(m.coordinateMobility[c]), value),
            task.weight);
    }
    assembler.initialize(s);
    assembler.assemble();
    assembler.updateFromInternalState(s);
    std::vector<double> pose(coordinates.size());
    for (size_t c = 0; c < coordinates.size(); ++c) pose[c] = s.getQ()[m.qIndex[c]];
    return pose;
}

Table markerErrorTable(const InverseKinematicsResult& result) {
    Table t;
    t.addNumberColumn("time", "s");
    t.addNumberColumn("total_squared_error", "m^2");
    t.addNumberColumn("marker_error_RMS", "m");
    t.addNumberColumn("marker_error_max", "m");
    t.addTextColumn("worst_marker");
    for (size_t i = 0; i < result.time.size(); ++i) {
        const size_t row = t.appendRows();
        t.set(row, 0, result.time[i]);
        t.set(row, 1, result.totalSquaredError[i]);
        t.set(row, 2, result.rmsError[i]);
        t.set(row, 3, result.maxError[i]);
        t.set(row, 4, result.worstMarker[i] >= 0 ? result.markers[result.worstMarker[i]] : std::string());
    }
    return t;
}

void writeMotionFile(const Model& model, const std::vector<double>& time,
                     const std::vector<std::vector<double>>& poses, const std::string& path) {
    std::vector<std::string> names;
    std::vector<bool> rotational;
    for (const ModelCoordinate& c : model.coordinates()) {
        names.push_back(c.name);
        rotational.push_back(c.motion == MotionType::Rotational);
    }
    writeMotionFile(path, names, rotational, time, poses);
}

}  // namespace sinew
