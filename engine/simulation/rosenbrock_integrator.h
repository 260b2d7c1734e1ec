// A linearly implicit integrator for musculoskeletal dynamics: the two-stage
// Rosenbrock-W method ROS2 of Verwer, Spee, Blom and Hundsdorfer (1999, SIAM J
// Sci Comput 20:1456-1480), order 2 with an embedded order-1 error estimate,
// L-stable, stepping the Simbody State itself (set q, u, z; realize
// Acceleration; read the derivatives).
//
// Why. Under many muscles an explicit integrator's step is set by stability,
// not accuracy: the force-velocity damping of the rigid-tendon muscles acting
// on light distal segments (delp1990's toes and foot: eigenvalues of d(udot)/du
// near -4000 /s), and the fiber-tendon decay of compliant fibers. Being a
// W-method, ROS2 keeps its order 2 with any approximation J of the Jacobian,
// so J only has to hold the stiff part and may be cheap:
//
//   d(qdot)/du = N = I                   (u = dq/dt for every Sinew mobilizer)
//   d(udot)/du = -M^-1 D,  D = sum_m c_m r_m r_m^T + joint damping
//                (c_m = dT/dvMT of each rigid-tendon muscle, r_m its moment arms)
//   d(udot)/dq = -M^-1 K,  K = the joint-limit springs' stiffness (diagonal)
//   d(zdot)/dz = diagonal: -1/tau for activations, d(dlM/dt)/dlM for fibers
//
// over the free coordinates (prescribed and locked ones are left explicit, so
// their accelerations stay the prescribed ones). Each stage solves
// (I - gamma h J) k = r through the speeds,
// (M + gamma h D + (gamma h)^2 K) k_u = M r_u - gamma h K r_q, then
// k_q = r_q + gamma h k_u and the diagonal z rows.
//
// Measured on delp1990 (docs/simulation.md) it is stable at any step but takes
// more steps than RK-Merson at the same accuracy: its steps are set by its
// order-1 error estimate. It is the robust choice for stiff models at loose
// accuracy, not the fast one.
//
// Error control is Simbody's: the larger of the RMS norms of the q, u and z
// errors, u and z scaled by the state's unit weights made relative
// (min(w, 1/|y|)), q through N^+ and the u weights; a step is accepted when
// it is <= the accuracy, as RungeKuttaMersonIntegrator's.
//
// Events: the state's event witnesses (the conditional path points' q - q_end)
// are compared over each step; at a sign change the step is cut to end just
// before the crossing (secant on the witnesses), then one step of at most
// 1.5 x the localization window crosses it, the system's event handlers run
// and integration restarts on the new path. Prescribed motion is applied at
// every stage (System::prescribe); constraints are projected after each step.
#pragma once

#include <memory>

#include "model/model_impl.h"

namespace sinew {

class GeometryWorkspace;

class RosenbrockIntegrator {
public:
    /// @param accuracy  relative accuracy, as Simbody's Integrator::setAccuracy.
    /// Throws ModelError when some mobilizer has u != dq/dt (nq != nu).
    RosenbrockIntegrator(const Model& model, double accuracy);
    /// The same, evaluating moment arms in `workspace` (made for `model`, and
    /// outliving the integrator) instead of one of its own.
    RosenbrockIntegrator(const Model& model, GeometryWorkspace& workspace, double accuracy);
    ~RosenbrockIntegrator();

    /// Starts from `state` (prescribed motion applied, constraints projected,
    /// realized to Acceleration).
    void initialize(const SimTK::State& state);
    /// Integrates until time `t` exactly, or until `maxSteps` steps were taken;
    /// returns true at t. Throws std::runtime_error when the step size falls
    /// below its minimum or the state turns non-finite; getState() then holds
    /// the last good state and getTrialState() the failed one.
    bool stepTo(double t, int maxSteps);

    const SimTK::State& getState() const { return *current_; }
    const SimTK::State& getTrialState() const { return *work_; }
    int getNumStepsTaken() const { return steps_; }
    int getNumStepsAttempted() const { return attempts_; }
    int getNumEventsHandled() const { return events_; }

    /// The approximate Jacobian d(ydot)/dy (y = q, u, z) the integrator would
    /// use at getState(), as a dense matrix: for tests against finite differences.
    SimTK::Matrix calcApproximateJacobian();

private:
    RosenbrockIntegrator(const Model& model, GeometryWorkspace* workspace, double accuracy);
    void takeStep(double tMax);
    void buildJacobian();
    void factor(double h);
    void solve(const SimTK::Vector& r, SimTK::Vector& k);
    double errorNorm(const SimTK::Vector& err) const;
    void evaluate(SimTK::State& s, double t, const SimTK::Vector& y) const;
    void finishStep(SimTK::State& s) const;
    // Earliest witness crossing in (t0, t1] by the secant, or +inf.
    double crossingTime(const SimTK::State& s0, const SimTK::State& s1) const;
    void handleEvents(const SimTK::State& before, SimTK::State& s);

    const Model& model_;
    const Model::Impl& m_;
    double accuracy_, window_;
    std::unique_ptr<GeometryWorkspace> ownWorkspace_;  // without a workspace given
    GeometryWorkspace* workspace_ = nullptr;
    SimTK::State a_, b_;
    SimTK::State* current_ = &a_;
    SimTK::State* work_ = &b_;
    int nq_ = 0, nu_ = 0, nz_ = 0;
    bool constrained_ = false;
    std::vector<int> free_;            // u index of each free coordinate
    std::vector<int> freeCoordinate_;  // its coordinate
    std::vector<bool> freeU_, freeQ_;  // Simbody's free (not prescribed) q and u
    // The Jacobian's pieces at the step's start.
    SimTK::Matrix mass_;               // full nu x nu
    std::vector<double> damping_;      // D, free x free (row-major)
    std::vector<double> mjuq_;         // M d(udot)/dq = -K, free x free
    std::vector<double> zSlope_;       // d(zdot_i)/dz_i
    // The factored iteration matrix for the current h, and its h.
    std::vector<double> lu_;
    std::vector<int> pivots_;
    double factoredH_ = -1.0;
    double gammaH_ = 0.0;
    SimTK::Vector y0_, f0_, k1_, k2_, rhs_, y_, err_, uScale_, zScale_;
    std::vector<double> b_free_, arms_;  // scratch of solve() and buildJacobian(), sized once
    double h_ = 0.0;                   // the next step to try
    double pendingCrossing_ = -1.0;    // a crossing just ahead, estimated time
    int steps_ = 0, attempts_ = 0, events_ = 0;
};

}  // namespace sinew
