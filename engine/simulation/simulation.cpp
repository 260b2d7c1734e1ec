#include "simulation/simulation.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "model/dynamics_elements.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "path/geometry_workspace.h"
#include "simulation/rosenbrock_integrator.h"
#include "spec/model_error.h"

namespace sinew {

namespace {

struct IntegratorName {
    const char* name;
    IntegratorKind kind;
};
const IntegratorName kIntegrators[] = {
    {"rk-merson", IntegratorKind::RungeKuttaMerson},
    {"rk3", IntegratorKind::RungeKutta3},
    {"rk-feldberg", IntegratorKind::RungeKuttaFeldberg},
    {"cpodes", IntegratorKind::CPodes},
    {"semi-explicit-euler2", IntegratorKind::SemiExplicitEuler2},
    {"verlet", IntegratorKind::Verlet},
    {"rosenbrock", IntegratorKind::Rosenbrock},
};

std::unique_ptr<SimTK::Integrator> makeIntegrator(IntegratorKind kind, const SimTK::System& system) {
    switch (kind) {
        case IntegratorKind::RungeKuttaMerson: return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
        case IntegratorKind::RungeKutta3: return std::make_unique<SimTK::RungeKutta3Integrator>(system);
        case IntegratorKind::RungeKuttaFeldberg: return std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
        case IntegratorKind::CPodes:
            // Backward differentiation with Newton iterations: stable for the
            // stiff fiber dynamics of short, stiff tendons.
            return std::make_unique<SimTK::CPodesIntegrator>(system, SimTK::CPodes::BDF, SimTK::CPodes::Newton);
        case IntegratorKind::SemiExplicitEuler2: return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
        case IntegratorKind::Verlet: return std::make_unique<SimTK::VerletIntegrator>(system);
        case IntegratorKind::Rosenbrock: break;  // not a Simbody integrator: RosenbrockStepper
    }
    throw std::invalid_argument("unknown integrator");
}

// The line of a Simbody exception message that says what went wrong (its
// messages nest "thrown at FILE:LINE" headers), or the whole text on one line.
std::string simbodyReason(const std::string& what) {
    std::istringstream in(what);
    std::string line, reason, all;
    while (std::getline(in, line)) {
        const size_t start = line.find_first_not_of(" \t");
        if (start == std::string::npos) continue;
        line = line.substr(start);
        all += (all.empty() ? "" : " ") + line;
        if (line.rfind("Error detected by", 0) == 0) reason = line;
    }
    return reason.empty() ? all : reason;
}

std::string numberText(double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
}

std::string timeText(double t) { return "t = " + numberText(t) + " s"; }

// Builds the output tables' columns and fills one row per report.
class Recorder {
public:
    Recorder(const Model& model, SimulationResult& r) : model_(model), m_(model.impl()), r_(r), workspace_(model) {
        r.states.addNumberColumn("time");
        for (const auto& c : m_.coordinates) r.states.addNumberColumn(c.name);
        for (const auto& c : m_.coordinates) r.states.addNumberColumn(c.name + "_u");
        for (int i = 0; i < model.numMuscles(); ++i) {
            r.states.addNumberColumn(model.muscleName(i) + ".activation");
            if (m_.muscleForces[i]->hasFiberState()) r.states.addNumberColumn(model.muscleName(i) + ".fiber_length");
        }
        r.muscles.addNumberColumn("time");
        for (int i = 0; i < model.numMuscles(); ++i)
            for (const char* q : {".tendon_force", ".fiber_length", ".fiber_velocity", ".activation", ".excitation"})
                r.muscles.addNumberColumn(model.muscleName(i) + q);
        r.moments.addNumberColumn("time");
        for (const auto& c : m_.coordinates) r.moments.addNumberColumn("moment:" + c.name);
        for (const auto& c : m_.coordinates) r.moments.addNumberColumn("passive_moment:" + c.name);
        r.prescribedForces.addNumberColumn("time");
        for (const auto& p : m_.prescribed) {
            const ModelCoordinate& c = m_.coordinates[p.coordinate];
            r.prescribedForces.addNumberColumn(c.name + (c.motion == MotionType::Rotational ? "_moment" : "_force"));
        }
    }

    void record(const SimTK::State& s) {
        m_.system.realize(s, SimTK::Stage::Acceleration);
        const size_t nc = m_.coordinates.size();
        const int nm = model_.numMuscles();
        double* st = r_.states.numbersOfRow(r_.states.appendRows());
        *st++ = s.getTime();
        std::vector<double> pose(nc);
        for (size_t c = 0; c < nc; ++c) *st++ = pose[c] = s.getQ()[m_.qIndex[c]];
        for (size_t c = 0; c < nc; ++c) *st++ = s.getU()[m_.uIndex[c]];
        double* mu = r_.muscles.numbersOfRow(r_.muscles.appendRows());
        *mu++ = s.getTime();
        double* mo = r_.moments.numbersOfRow(r_.moments.appendRows());
        *mo++ = s.getTime();
        std::vector<double> moment(nc, 0.0), arms(nc);
        workspace_.setPose(pose);
        poses_.update(m_, s, true);  // once for every muscle of the row
        for (int i = 0; i < nm; ++i) {
            const MusculotendonForce& f = *m_.muscleForces[i];
            *st++ = f.getActivation(s);
            if (f.hasFiberState()) *st++ = f.getFiberLength(s);
            const MuscleDynamics d = f.calcDynamics(s, poses_);
            for (double v : {d.tendonForce, d.fiberLength, d.fiberVelocity, f.getActivation(s), f.getExcitation(s)})
                *mu++ = v;
            workspace_.lengthAndMomentArms(i, arms.data());
            for (size_t c = 0; c < nc; ++c) moment[c] += d.tendonForce * arms[c];
        }
        for (size_t c = 0; c < nc; ++c) *mo++ = moment[c];
        for (double v : passiveJointMoments(m_, s)) *mo++ = v;
        double* pf = r_.prescribedForces.numbersOfRow(r_.prescribedForces.appendRows());
        *pf++ = s.getTime();
        for (double v : prescribedForces(m_, s)) *pf++ = v;
    }

    // The first quantity of the state that is not finite, or "".
    std::string firstNonFinite(const SimTK::State& s) const {
        for (size_t c = 0; c < m_.coordinates.size(); ++c) {
            if (!std::isfinite(s.getQ()[m_.qIndex[c]])) return "coordinate " + m_.coordinates[c].name;
            if (!std::isfinite(s.getU()[m_.uIndex[c]])) return "speed of " + m_.coordinates[c].name;
        }
        for (int i = 0; i < model_.numMuscles(); ++i) {
            const MusculotendonForce& f = *m_.muscleForces[i];
            if (!std::isfinite(f.getActivation(s))) return "activation of " + model_.muscleName(i);
            if (f.hasFiberState() && !std::isfinite(f.getFiberLength(s)))
                return "fiber length of " + model_.muscleName(i);
        }
        for (int i = 0; i < s.getNQ(); ++i)
            if (!std::isfinite(s.getQ()[i])) return "q[" + std::to_string(i) + "]";
        for (int i = 0; i < s.getNU(); ++i)
            if (!std::isfinite(s.getU()[i])) return "u[" + std::to_string(i) + "]";
        return "";
    }

    // After the integrator gave up at `last` (its last good state) with the
    // failed trial step in `trial`: the first quantity that is not finite in the
    // trial, or whose value or rate is not finite at or just after `last`
    // ("t = ... s: <what>"), or "".
    std::string firstNonFiniteAfter(const SimTK::State& last, const SimTK::State& trial) const {
        if (trial.getNQ() == last.getNQ() && trial.getNU() == last.getNU() && trial.getNZ() == last.getNZ()) {
            const std::string bad = firstNonFinite(trial);
            if (!bad.empty()) return timeText(trial.getTime()) + ": " + bad;
        }
        const double t0 = last.getTime();
        for (double dt : {0.0, 1e-12, 1e-9, 1e-6}) {
            SimTK::State s = last;
            s.setTime(t0 + dt * std::max(1.0, t0));
            const std::string at = timeText(s.getTime()) + ": ";
            for (int i = 0; i < model_.numMuscles(); ++i)
                if (!std::isfinite(m_.muscleForces[i]->getExcitation(s)))
                    return at + "excitation of " + model_.muscleName(i);
            try {
                m_.system.realize(s, SimTK::Stage::Acceleration);
            } catch (const std::exception&) {
                continue;
            }
            for (int i = 0; i < model_.numMuscles(); ++i) {
                const MuscleDynamics d = m_.muscleForces[i]->calcDynamics(s);
                if (!std::isfinite(d.tendonForce)) return at + "tendon force of " + model_.muscleName(i);
                if (!std::isfinite(d.fiberVelocity)) return at + "fiber velocity of " + model_.muscleName(i);
            }
            for (size_t c = 0; c < m_.coordinates.size(); ++c)
                if (!std::isfinite(s.getUDot()[m_.uIndex[c]])) return at + "acceleration of " + m_.coordinates[c].name;
            for (int i = 0; i < s.getNZ(); ++i)
                if (!std::isfinite(s.getZDot()[i])) return at + "rate of muscle state z[" + std::to_string(i) + "]";
        }
        return "";
    }

private:
    const Model& model_;
    const Model::Impl& m_;
    SimulationResult& r_;
    GeometryWorkspace workspace_;
    PathPoses poses_;
};

// What the report loop needs from an integrator: advance towards a report
// time in bounded chunks, the state reached, and the failed trial on an error.
class Stepper {
public:
    virtual ~Stepper() = default;
    virtual void initialize(const SimTK::State& s) = 0;
    /// Advances towards t, returning after at most `maxSteps` internal steps; throws on failure.
    virtual void stepTo(double t, int maxSteps) = 0;
    virtual const SimTK::State& getState() const = 0;
    virtual const SimTK::State& getTrialState() const = 0;
    virtual double getTrialTime() const = 0;
    virtual int getNumStepsTaken() const = 0;
};

// A Simbody integrator driven by a TimeStepper (events handled by Simbody).
class SimbodyStepper final : public Stepper {
public:
    SimbodyStepper(IntegratorKind kind, const SimTK::System& system, double accuracy)
        : integrator_(makeIntegrator(kind, system)), stepper_(system, *integrator_) {
        integrator_->setAccuracy(accuracy);
    }
    void initialize(const SimTK::State& s) override {
        stepper_.initialize(s);
        stepper_.setReportAllSignificantStates(true);
    }
    void stepTo(double t, int maxSteps) override {
        integrator_->setInternalStepLimit(maxSteps);
        stepper_.stepTo(t);
    }
    const SimTK::State& getState() const override { return stepper_.getState(); }
    const SimTK::State& getTrialState() const override { return integrator_->getAdvancedState(); }
    double getTrialTime() const override { return integrator_->getTime(); }
    int getNumStepsTaken() const override { return integrator_->getNumStepsTaken(); }

private:
    std::unique_ptr<SimTK::Integrator> integrator_;
    SimTK::TimeStepper stepper_;
};

class RosenbrockStepper final : public Stepper {
public:
    RosenbrockStepper(const Model& model, double accuracy) : integrator_(model, accuracy) {}
    void initialize(const SimTK::State& s) override { integrator_.initialize(s); }
    void stepTo(double t, int maxSteps) override { integrator_.stepTo(t, maxSteps); }
    const SimTK::State& getState() const override { return integrator_.getState(); }
    const SimTK::State& getTrialState() const override { return integrator_.getTrialState(); }
    double getTrialTime() const override { return integrator_.getTrialState().getTime(); }
    int getNumStepsTaken() const override { return integrator_.getNumStepsTaken(); }

private:
    RosenbrockIntegrator integrator_;
};

}  // namespace

IntegratorKind parseIntegrator(const std::string& name) {
    for (const auto& i : kIntegrators)
        if (name == i.name) return i.kind;
    throw std::invalid_argument("unknown integrator '" + name + "' (expected one of: " + integratorNames() + ")");
}

const char* integratorNames() {
    return "rk-merson, rk3, rk-feldberg, cpodes, semi-explicit-euler2, verlet, rosenbrock";
}

SimulationResult simulate(const ModelSpec& spec, const SimulationOptions& o) {
    const SourceLocation file{spec.sourceFile, 0};
    if (!(o.duration > 0) || !std::isfinite(o.duration))
        throw std::invalid_argument("duration must be finite and > 0 s");
    if (!(o.reportInterval > 0) || !std::isfinite(o.reportInterval))
        throw std::invalid_argument("report interval must be finite and > 0 s");
    if (!(o.accuracy > 0 && o.accuracy < 1)) throw std::invalid_argument("accuracy must be in (0, 1)");

    ModelOptions mo;
    mo.muscleForces = true;
    mo.dynamics = true;
    mo.rigidTendon = o.rigidTendon;
    mo.rigidTendonBelowRatio = o.rigidTendonBelowRatio;
    mo.excitations.resize(spec.muscles.size());
    for (const auto& [name, f] : o.excitations) {
        size_t i = 0;
        while (i < spec.muscles.size() && spec.muscles[i].name != name) ++i;
        if (i == spec.muscles.size()) throw ModelError(file, "muscle '" + name + "'", "no such muscle to excite");
        mo.excitations[i] = f;
    }
    mo.prescribed = o.prescribed;
    const Model model(spec, mo);
    const Model::Impl& m = model.impl();

    // Initial state: pose and speeds, prescribed coordinates at their t = 0
    // values, constraints (mimic joints, partial prescriptions) satisfied.
    SimTK::State s = m.defaultState;
    s.setTime(0.0);
    std::vector<double> pose = model.defaultPose();
    const auto unlocked = [&](const std::string& name, const char* what) {
        const int c = model.coordinateIndex(name);
        if (model.coordinates()[c].locked && !o.prescribed.count(name))
            throw ModelError(file, "coordinate '" + name + "'",
                             std::string("is locked at its default value; it takes no initial ") + what);
        return c;
    };
    for (const auto& [name, v] : o.initialValues) pose[unlocked(name, "value")] = v;
    // A range limits free motion (it is where the limit springs start); a
    // prescribed coordinate goes where its motion says (gait1018's walking
    // extends the hip to -29 deg, beyond delp1990's -11), so only the free
    // coordinates are checked.
    std::vector<double> free = pose;
    for (const auto& [name, f] : o.prescribed) {
        const int c = model.coordinateIndex(name);
        pose[c] = f->value(0.0);
        if (!std::isfinite(pose[c]))
            throw ModelError(file, "coordinate '" + name + "'", "the prescribed value at t = 0 is not finite");
        free[c] = model.coordinates()[c].defaultValue;
    }
    model.checkPose(free);
    m.setCoordinateValues(s, pose);
    s.updU() = 0.0;
    for (const auto& [name, v] : o.initialSpeeds) {
        if (!std::isfinite(v)) throw ModelError(file, "coordinate '" + name + "'", "initial speed must be finite");
        s.updU()[m.uIndex[unlocked(name, "speed")]] = v;
    }
    for (const auto& [name, f] : o.prescribed) s.updU()[m.uIndex[model.coordinateIndex(name)]] = f->derivative(0.0, 1);
    m.system.realize(s, SimTK::Stage::Time);
    m.system.prescribe(s);
    if (m.matter.getNumConstraints() > 0) m.system.project(s, 1e-10);

    // Muscles: activation = excitation at t = 0, fibers in isometric equilibrium there.
    m.system.realize(s, SimTK::Stage::Position);
    for (int i = 0; i < model.numMuscles(); ++i) {
        const MusculotendonForce& f = *m.muscleForces[i];
        const double a0 = f.getExcitation(s);
        f.setActivation(s, a0);
        if (f.hasFiberState()) {
            const double lM = model.muscleModel(i).equilibrium(f.calcLength(s), a0).fiberLength;
            f.setFiberLength(s, std::max(lM, model.muscleModel(i).minimumFiberLength()));
        }
    }

    SimulationResult r;
    Recorder recorder(model, r);
    std::unique_ptr<Stepper> stepper;
    if (o.integrator == IntegratorKind::Rosenbrock) stepper = std::make_unique<RosenbrockStepper>(model, o.accuracy);
    else stepper = std::make_unique<SimbodyStepper>(o.integrator, m.system, o.accuracy);
    const auto start = std::chrono::steady_clock::now();
    const auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    try {
        stepper->initialize(s);
    } catch (const std::exception& e) {
        throw std::runtime_error("the initial state cannot be integrated: " + std::string(e.what()));
    }
    recorder.record(stepper->getState());
    // The integrator returns after at most kStepsPerCheck internal steps (and
    // at each event), so that a run whose step size collapses, or that turns
    // non-finite between reports, is stopped by the wall-time and finiteness
    // checks instead of stalling inside one stepTo().
    constexpr int kStepsPerCheck = 200;
    const long reports = static_cast<long>(std::ceil(o.duration / o.reportInterval - 1e-9));
    for (long k = 1; k <= reports && r.failure.empty(); ++k) {
        const double t = std::min(o.duration, k * o.reportInterval);
        while (r.failure.empty() && stepper->getState().getTime() < t) {
            try {
                stepper->stepTo(t, kStepsPerCheck);
            } catch (const std::exception& e) {
                // Say what turned non-finite if that is why, else the integrator's own words.
                const std::string bad = recorder.firstNonFiniteAfter(stepper->getState(), stepper->getTrialState());
                const std::string why = simbodyReason(e.what());
                r.failure = bad.empty() ? "the integrator failed at " + timeText(stepper->getTrialTime()) + ": " + why
                                        : "the simulation diverged at " + bad + " is not finite";
                break;
            }
            const SimTK::State& now = stepper->getState();
            const std::string bad = recorder.firstNonFinite(now);
            if (!bad.empty())
                r.failure = "the simulation diverged at " + timeText(now.getTime()) + ": " + bad + " is not finite";
            else if (wall() > o.maxWallTime)
                r.failure = "stopped at " + timeText(now.getTime()) + ": over the wall-time limit of " +
                            numberText(o.maxWallTime) + " s";
        }
        if (!r.failure.empty()) break;
        recorder.record(stepper->getState());
        r.simulatedTime = stepper->getState().getTime();
        if (o.progress) o.progress(r.simulatedTime, o.duration);
    }
    r.wallTime = wall();
    r.steps = stepper->getNumStepsTaken();
    r.completed = r.failure.empty();
    return r;
}

}  // namespace sinew
