#include "simulation/rosenbrock_integrator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "model/dynamics_elements.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/geometry_workspace.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

// ROS2 (Verwer, Spee, Blom & Hundsdorfer 1999, SIAM J Sci Comput 20:1456,
// eq. 2.3): gamma = 1 + 1/sqrt(2) makes it L-stable;
//   (I - gamma h J) k1 = f(t, y)
//   (I - gamma h J) k2 = f(t + h, y + h k1) - 2 k1
//   y1 = y + 3/2 h k1 + 1/2 h k2,
// of order 2 for any J (a W-method). The embedded y + h k1 is of order 1, so
// the error estimate is y1 - (y + h k1) = h/2 (k1 + k2), O(h^2).
const double kGamma = 1.0 + 1.0 / std::sqrt(2.0);

// Step-size control for an O(h^2) error estimate (Hairer & Wanner, Solving ODEs
// II, IV.8): h_new = h min(5, max(0.2, 0.9 (accuracy / error)^(1/2))).
constexpr double kSafety = 0.9, kMaxGrowth = 5.0, kMaxShrink = 0.2, kExponent = 0.5;

std::string timeText(double t) {
    std::ostringstream s;
    s.precision(6);
    s << "t = " << t << " s";
    return s.str();
}

// In-place LU with partial pivoting (row-major n x n).
bool luFactor(std::vector<double>& a, int n, std::vector<int>& piv) {
    piv.resize(n);
    for (int k = 0; k < n; ++k) {
        int p = k;
        for (int i = k + 1; i < n; ++i)
            if (std::abs(a[i * n + k]) > std::abs(a[p * n + k])) p = i;
        piv[k] = p;
        if (a[p * n + k] == 0.0) return false;
        if (p != k)
            for (int j = 0; j < n; ++j) std::swap(a[k * n + j], a[p * n + j]);
        for (int i = k + 1; i < n; ++i) {
            const double l = a[i * n + k] /= a[k * n + k];
            for (int j = k + 1; j < n; ++j) a[i * n + j] -= l * a[k * n + j];
        }
    }
    return true;
}

void luSolve(const std::vector<double>& a, int n, const std::vector<int>& piv, double* x) {
    for (int k = 0; k < n; ++k) {
        std::swap(x[k], x[piv[k]]);
        for (int i = k + 1; i < n; ++i) x[i] -= a[i * n + k] * x[k];
    }
    for (int i = n - 1; i >= 0; --i) {
        double s = x[i];
        for (int j = i + 1; j < n; ++j) s -= a[i * n + j] * x[j];
        x[i] = s / a[i * n + i];
    }
}

// Simbody's relative scaling of u and z errors (IntegratorRep::calcRelativeScaling):
// 1/|y| when the value is larger than its unit, else the unit weight.
void relativeScaling(const SimTK::Vector& v, const SimTK::Vector& w, SimTK::Vector& scale) {
    scale.resize(v.size());
    for (int i = 0; i < v.size(); ++i) {
        const double vi = std::abs(v[i]);
        scale[i] = vi * w[i] > 1 ? 1 / vi : w[i];
    }
}

bool allFinite(const SimTK::Vector& v) {
    for (int i = 0; i < v.size(); ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

}  // namespace

RosenbrockIntegrator::RosenbrockIntegrator(const Model& model, double accuracy)
    : RosenbrockIntegrator(model, nullptr, accuracy) {}

RosenbrockIntegrator::RosenbrockIntegrator(const Model& model, GeometryWorkspace& workspace, double accuracy)
    : RosenbrockIntegrator(model, &workspace, accuracy) {}

RosenbrockIntegrator::RosenbrockIntegrator(const Model& model, GeometryWorkspace* workspace, double accuracy)
    : model_(model), m_(model.impl()), accuracy_(accuracy), workspace_(workspace) {
    // Where a crossing must be located: a crossing step this short is taken
    // without error test; its error is bounded by its length times the jump.
    window_ = 1e-3 * accuracy;
    nq_ = m_.defaultState.getNQ();
    nu_ = m_.defaultState.getNU();
    nz_ = m_.defaultState.getNZ();
    if (nq_ != nu_)
        // The user's choice of integrator for this model: bad input, not a defect.
        throw ModelError(SourceLocation{}, "",
                         "the rosenbrock integrator needs u = dq/dt for every mobilizer (nq = nu); use rk-merson");
    constrained_ = m_.matter.getNumConstraints() > 0;
    std::vector<bool> prescribed(m_.coordinates.size(), false);
    for (const auto& p : m_.prescribed) prescribed[p.coordinate] = true;
    for (size_t c = 0; c < m_.coordinates.size(); ++c)
        if (!m_.coordinates[c].locked && !prescribed[c]) {
            free_.push_back(m_.uIndex[c]);
            freeCoordinate_.push_back(static_cast<int>(c));
        }
    if (!workspace_ && !m_.muscleForces.empty()) {
        ownWorkspace_ = std::make_unique<GeometryWorkspace>(model);
        workspace_ = ownWorkspace_.get();
    }
    const size_t nf = free_.size();
    damping_.assign(nf * nf, 0.0);
    lu_.assign(nf * nf, 0.0);
    mjuq_.assign(nf * nf, 0.0);
    b_free_.resize(nf);
    arms_.resize(m_.coordinates.size());
    zSlope_.assign(nz_, 0.0);
}

RosenbrockIntegrator::~RosenbrockIntegrator() = default;

void RosenbrockIntegrator::finishStep(SimTK::State& s) const {
    m_.system.realize(s, SimTK::Stage::Time);
    m_.system.prescribe(s);
    if (constrained_) m_.system.project(s, accuracy_);
    m_.system.realize(s, SimTK::Stage::Acceleration);
}

void RosenbrockIntegrator::initialize(const SimTK::State& state) {
    a_ = state;
    b_ = state;
    current_ = &a_;
    work_ = &b_;
    finishStep(a_);
    SimTK::Array_<SimTK::SystemQIndex> fq;
    SimTK::Array_<SimTK::SystemUIndex> fu;
    m_.system.getFreeQIndex(a_, fq);
    m_.system.getFreeUIndex(a_, fu);
    freeQ_.assign(nq_, false);
    freeU_.assign(nu_, false);
    for (auto i : fq) freeQ_[i] = true;
    for (auto i : fu) freeU_[i] = true;
    // A first step small against any time scale of the problem; the
    // controller grows it by up to 5x a step.
    h_ = 1e-2 * std::sqrt(accuracy_);
    pendingCrossing_ = -1.0;
    steps_ = attempts_ = events_ = 0;
}

void RosenbrockIntegrator::buildJacobian() {
    const SimTK::State& s = *current_;
    const int nf = static_cast<int>(free_.size());
    m_.matter.calcM(s, mass_);
    std::fill(damping_.begin(), damping_.end(), 0.0);
    std::vector<double> limitStiffness, jointDamping;
    passiveJointSlopes(m_, s, limitStiffness, jointDamping);
    for (int i = 0; i < nf; ++i) damping_[i * nf + i] = jointDamping[freeCoordinate_[i]];
    // Each rigid-tendon muscle damps the speeds along its moment arms:
    // d(generalized force)/du = -c r r^T, since dvMT/du = -r.
    bool posed = false;
    for (size_t i = 0; i < m_.muscleForces.size(); ++i) {
        const MusculotendonForce& f = *m_.muscleForces[i];
        const double c = f.rigidTendon() ? f.getDynamics(s).tendonForcePerPathSpeed : 0.0;
        if (!(c > 0)) continue;
        if (!posed) {
            std::vector<double> pose(m_.coordinates.size());
            for (size_t k = 0; k < pose.size(); ++k) pose[k] = s.getQ()[m_.qIndex[k]];
            workspace_->setPose(pose);
            posed = true;
        }
        workspace_->lengthAndMomentArms(static_cast<int>(i), arms_.data());
        for (int a = 0; a < nf; ++a) {
            const double ra = c * arms_[freeCoordinate_[a]];
            if (ra == 0.0) continue;
            for (int b = 0; b < nf; ++b) damping_[a * nf + b] += ra * arms_[freeCoordinate_[b]];
        }
    }
    // The joint-limit springs: M J_uq = -K (diagonal).
    std::fill(mjuq_.begin(), mjuq_.end(), 0.0);
    for (int i = 0; i < nf; ++i) mjuq_[i * nf + i] = -limitStiffness[freeCoordinate_[i]];
    std::fill(zSlope_.begin(), zSlope_.end(), 0.0);
    for (const MusculotendonForce* f : m_.muscleForces) {
        zSlope_[f->activationZ()] = f->calcActivationRateSlope(s);
        if (f->hasFiberState()) zSlope_[f->fiberLengthZ()] = f->getDynamics(s).fiberVelocityPerFiberLength;
    }
    factoredH_ = -1.0;
}

SimTK::Matrix RosenbrockIntegrator::calcApproximateJacobian() {
    buildJacobian();
    const int ny = nq_ + nu_ + nz_, nf = static_cast<int>(free_.size());
    SimTK::Matrix J(ny, ny, 0.0), Mff(nf, nf), MinvD(nf, nf);
    for (int a = 0; a < nf; ++a)
        for (int b = 0; b < nf; ++b) Mff(a, b) = mass_(free_[a], free_[b]);
    SimTK::FactorLU lu(Mff);
    SimTK::Matrix inverse;
    lu.inverse(inverse);
    for (int a = 0; a < nf; ++a) {
        const int qa = m_.qIndex[freeCoordinate_[a]], ua = nq_ + free_[a];
        J(qa, ua) = 1.0;
        for (int b = 0; b < nf; ++b) {
            double d = 0.0;
            for (int c = 0; c < nf; ++c) d += inverse(a, c) * damping_[c * nf + b];
            J(ua, nq_ + free_[b]) = -d;
            double k = 0.0;
            for (int c = 0; c < nf; ++c) k += inverse(a, c) * mjuq_[c * nf + b];
            J(ua, m_.qIndex[freeCoordinate_[b]]) = k;
        }
    }
    for (int i = 0; i < nz_; ++i) J(nq_ + nu_ + i, nq_ + nu_ + i) = zSlope_[i];
    return J;
}

void RosenbrockIntegrator::factor(double h) {
    if (h == factoredH_) return;
    const int nf = static_cast<int>(free_.size());
    gammaH_ = kGamma * h;
    // M (I - gh J_uu - (gh)^2 J_uq) with J_uu = -M^-1 D: M + gh D - (gh)^2 M J_uq.
    for (int a = 0; a < nf; ++a)
        for (int b = 0; b < nf; ++b)
            lu_[a * nf + b] = mass_(free_[a], free_[b]) + gammaH_ * damping_[a * nf + b] -
                              gammaH_ * gammaH_ * mjuq_[a * nf + b];
    if (!luFactor(lu_, nf, pivots_))
        throw std::runtime_error("the rosenbrock integrator's iteration matrix is singular at " +
                                 timeText(current_->getTime()));
    factoredH_ = h;
}

// (I - gamma h J) k = r with J as in the header: the free coordinates' q and u
// rows through the speeds (k_q = r_q + gh k_u), the other q and u explicit
// (k = r), the z rows diagonal.
void RosenbrockIntegrator::solve(const SimTK::Vector& r, SimTK::Vector& k) {
    const int nf = static_cast<int>(free_.size());
    k = r;
    const double* rq = r.getContiguousScalarData();
    const double* ru = rq + nq_;
    double* kq = k.updContiguousScalarData();
    double* ku = kq + nq_;
    for (int a = 0; a < nf; ++a) {
        // M r_u + gh M J_uq r_q over the free block.
        double s = 0.0;
        for (int b = 0; b < nf; ++b)
            s += mass_(free_[a], free_[b]) * ru[free_[b]] + gammaH_ * mjuq_[a * nf + b] * rq[m_.qIndex[freeCoordinate_[b]]];
        b_free_[a] = s;
    }
    luSolve(lu_, nf, pivots_, b_free_.data());
    for (int a = 0; a < nf; ++a) {
        ku[free_[a]] = b_free_[a];
        const int qa = m_.qIndex[freeCoordinate_[a]];
        kq[qa] = rq[qa] + gammaH_ * b_free_[a];
    }
    double* kz = kq + nq_ + nu_;
    const double* rz = rq + nq_ + nu_;
    for (int i = 0; i < nz_; ++i) kz[i] = rz[i] / (1.0 - gammaH_ * zSlope_[i]);
}

void RosenbrockIntegrator::evaluate(SimTK::State& s, double t, const SimTK::Vector& y) const {
    s.updTime() = t;
    s.updY() = y;
    m_.system.realize(s, SimTK::Stage::Time);
    m_.system.prescribe(s);
    m_.system.realize(s, SimTK::Stage::Acceleration);
}

double RosenbrockIntegrator::errorNorm(const SimTK::Vector& err) const {
    const SimTK::State& s = *current_;
    double q = 0.0, u = 0.0, z = 0.0;
    // q: through N^+ (= I here) and the unit weights of u, as Simbody's scaleDQ.
    const SimTK::Vector& wu = s.getUWeights();
    for (int i = 0; i < nq_; ++i)
        if (freeQ_[i]) q += SimTK::square(err[i] * wu[i]);
    for (int i = 0; i < nu_; ++i)
        if (freeU_[i]) u += SimTK::square(err[nq_ + i] * uScale_[i]);
    for (int i = 0; i < nz_; ++i) z += SimTK::square(err[nq_ + nu_ + i] * zScale_[i]);
    double norm = 0.0;
    if (nq_) norm = std::max(norm, std::sqrt(q / nq_));
    if (nu_) norm = std::max(norm, std::sqrt(u / nu_));
    if (nz_) norm = std::max(norm, std::sqrt(z / nz_));
    return norm;
}

double RosenbrockIntegrator::crossingTime(const SimTK::State& s0, const SimTK::State& s1) const {
    const SimTK::Vector& e0 = s0.getEventTriggers();
    const SimTK::Vector& e1 = s1.getEventTriggers();
    const double t0 = s0.getTime(), t1 = s1.getTime();
    double earliest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < e0.size(); ++i) {
        if (e0[i] == 0.0 || SimTK::sign(e0[i]) == SimTK::sign(e1[i])) continue;
        const double x = e0[i] / (e0[i] - e1[i]);  // in (0, 1]
        earliest = std::min(earliest, t0 + x * (t1 - t0));
    }
    return earliest;
}

void RosenbrockIntegrator::handleEvents(const SimTK::State& before, SimTK::State& s) {
    SimTK::Array_<SimTK::EventTriggerInfo> info;
    m_.system.calcEventTriggerInfo(s, info);
    const SimTK::Vector& e0 = before.getEventTriggers();
    const SimTK::Vector& e1 = s.getEventTriggers();
    SimTK::Array_<SimTK::EventId> ids;
    for (int i = 0; i < e0.size() && i < static_cast<int>(info.size()); ++i)
        if (e0[i] != 0.0 && SimTK::sign(e0[i]) != SimTK::sign(e1[i])) ids.push_back(info[i].getEventId());
    if (ids.empty()) return;
    SimTK::HandleEventsOptions options(accuracy_);
    SimTK::HandleEventsResults results;
    m_.system.handleEvents(s, SimTK::Event::Cause::Triggered, ids, options, results);
    if (results.getExitStatus() == SimTK::HandleEventsResults::Failed)
        throw std::runtime_error("an event handler failed at " + timeText(s.getTime()));
    finishStep(s);
    ++events_;
}

bool RosenbrockIntegrator::stepTo(double t, int maxSteps) {
    for (int n = 0; n < maxSteps && current_->getTime() < t; ++n) takeStep(t);
    return current_->getTime() >= t;
}

void RosenbrockIntegrator::takeStep(double tMax) {
    const SimTK::State& s0 = *current_;
    const double t0 = s0.getTime();
    y0_ = s0.getY();
    f0_ = s0.getYDot();
    relativeScaling(s0.getU(), s0.getUWeights(), uScale_);
    relativeScaling(s0.getZ(), s0.getZWeights(), zScale_);
    buildJacobian();
    const double hMin = 1e-14 * std::max(1.0, std::abs(t0));
    double hControl = h_;   // the error controller's step
    double hLand = -1.0;    // > 0: end the step there, just before a crossing
    bool rejected = false;
    for (;;) {
        // A crossing known to lie within the window ahead is crossed by a
        // sliver; else the controller's step, cut to land before a crossing,
        // never past tMax and leaving no sliver before it.
        const bool crossing = pendingCrossing_ > t0 && pendingCrossing_ - t0 <= window_;
        double h = crossing ? pendingCrossing_ - t0 + 0.5 * window_ : hControl;
        const bool landing = !crossing && hLand > 0 && hLand < h;
        if (landing) h = hLand;
        if (landing ? t0 + h > tMax : t0 + 1.1 * h > tMax) h = tMax - t0;
        const double t1 = t0 + h > tMax || h == tMax - t0 ? tMax : t0 + h;
        if (!(h > hMin))
            throw std::runtime_error("the rosenbrock integrator's step fell below " + std::to_string(hMin) +
                                     " s at " + timeText(t0));
        ++attempts_;
        factor(h);
        solve(f0_, k1_);
        y_ = y0_ + h * k1_;
        evaluate(*work_, t1, y_);
        rhs_ = work_->getYDot() - 2.0 * k1_;
        solve(rhs_, k2_);
        y_ = y0_ + (1.5 * h) * k1_ + (0.5 * h) * k2_;
        err_ = (0.5 * h) * (k1_ + k2_);
        const double norm = errorNorm(err_);
        if (!crossing && !(norm <= accuracy_)) {
            // Rejected (a non-finite error too): shrink and retry from y0.
            const double f =
                std::isfinite(norm) ? std::max(kMaxShrink, kSafety * std::pow(accuracy_ / norm, kExponent)) : 0.25;
            hControl = h * std::min(f, 0.9);
            rejected = true;
            continue;
        }
        work_->updTime() = t1;
        work_->updY() = y_;
        finishStep(*work_);
        if (!allFinite(work_->getY()) || !allFinite(work_->getYDot())) {
            if (crossing) throw std::runtime_error("the state is not finite after " + timeText(t1));
            hControl = h * 0.25;
            rejected = true;
            continue;
        }
        if (!crossing) {
            const double tc = crossingTime(s0, *work_);
            if (tc <= t1) {
                // A witness changed sign inside the step: end just before it
                // (the next step crosses it in a sliver), never across it.
                pendingCrossing_ = std::max(tc, t0 + 0.25 * window_);
                if (tc - t0 > window_) {
                    hLand = tc - t0 - 0.5 * window_;
                    continue;
                }
                continue;  // within the window: the sliver, from here
            }
        }
        // Accepted.
        ++steps_;
        std::swap(current_, work_);
        if (crossing) {
            pendingCrossing_ = -1.0;
            handleEvents(*work_, *current_);
            return;  // h_ unchanged: resume with the step that worked before the crossing
        }
        const double grow = norm > 0 ? kSafety * std::pow(accuracy_ / norm, kExponent) : kMaxGrowth;
        const double next = h * std::clamp(grow, kMaxShrink, rejected ? 1.0 : kMaxGrowth);
        // A step shortened to land on tMax or before a crossing does not shrink the next one.
        h_ = h < hControl ? std::max(next, hControl) : next;
        if (pendingCrossing_ > 0 && pendingCrossing_ <= t1) pendingCrossing_ = -1.0;
        return;
    }
}

}  // namespace sinew
