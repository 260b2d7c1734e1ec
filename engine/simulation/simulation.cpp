#include "simulation/simulation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <set>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

#include "actuator/actuator_forces.h"
#include "model/dynamics_elements.h"
#include "model/model_impl.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "muscle/workspace.h"
#include "path/geometry_workspace.h"
#include "spec/argument_check.h"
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
    Recorder(const Model& model, SimulationResult& r, bool keepRows, GeometryWorkspace& workspace,
             MuscleScratch& scratch)
        : model_(model), m_(model.impl()), r_(r), workspace_(workspace), scratch_(scratch), keepRows_(keepRows),
          pose_(model.coordinates().size()), moment_(model.coordinates().size()), arms_(model.coordinates().size()) {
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
        r.actuators.addNumberColumn("time");
        for (int i = 0; i < numActuators(); ++i)
            for (const char* q : {".control", ".actuation"})
                r.actuators.addNumberColumn(m_.actuatorForces->spec(i).name + q);
        r.prescribedForces.addNumberColumn("time");
        for (const auto& p : m_.prescribed) {
            const ModelCoordinate& c = m_.coordinates[p.coordinate];
            r.prescribedForces.addNumberColumn(c.name + (c.motion == MotionType::Rotational ? "_moment" : "_force"));
        }
    }

    // Appends a row to every table (or, without keepRows, overwrites the only
    // one) and returns its index.
    size_t record(const SimTK::State& s) {
        m_.system.realize(s, SimTK::Stage::Acceleration);
        const size_t nc = m_.coordinates.size();
        const int nm = model_.numMuscles();
        const size_t row = keepRows_ || r_.states.numRows() == 0 ? r_.states.numRows() : 0;
        const auto rowOf = [&](Table& t) { return t.numbersOfRow(row < t.numRows() ? row : t.appendRows()); };
        ++r_.numRows;
        double* st = rowOf(r_.states);
        *st++ = s.getTime();
        std::vector<double>& pose = pose_;
        for (size_t c = 0; c < nc; ++c) *st++ = pose[c] = s.getQ()[m_.qIndex[c]];
        for (size_t c = 0; c < nc; ++c) *st++ = s.getU()[m_.uIndex[c]];
        double* mu = rowOf(r_.muscles);
        *mu++ = s.getTime();
        double* mo = rowOf(r_.moments);
        *mo++ = s.getTime();
        std::vector<double>&moment = moment_, &arms = arms_;
        std::fill(moment.begin(), moment.end(), 0.0);
        workspace_.setPose(pose);
        scratch_.poses.update(m_, s, true);  // once for every muscle of the row
        for (int i = 0; i < nm; ++i) {
            const MusculotendonForce& f = *m_.muscleForces[i];
            *st++ = f.getActivation(s);
            if (f.hasFiberState()) *st++ = f.getFiberLength(s);
            const MuscleDynamics d = f.calcDynamics(s, scratch_.poses, scratch_.path);
            for (double v : {d.tendonForce, d.fiberLength, d.fiberVelocity, f.getActivation(s), f.getExcitation(s)})
                *mu++ = v;
            workspace_.lengthAndMomentArms(i, arms.data());
            for (size_t c = 0; c < nc; ++c) moment[c] += d.tendonForce * arms[c];
        }
        for (size_t c = 0; c < nc; ++c) *mo++ = moment[c];
        for (double v : passiveJointMoments(m_, s)) *mo++ = v;
        double* pf = rowOf(r_.prescribedForces);
        *pf++ = s.getTime();
        for (double v : prescribedForces(m_, s)) *pf++ = v;
        double* ac = rowOf(r_.actuators);
        *ac++ = s.getTime();
        for (int i = 0; i < numActuators(); ++i) {
            *ac++ = m_.actuatorForces->getControl(s, i);
            *ac++ = m_.actuatorForces->getActuation(s, i);
        }
        return row;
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

    // After the integrator gave up at `last` (its last good state, reached at
    // `lastGoodTime`) with the failed trial step in `trial`: the first quantity that is not finite in the
    // trial, or whose value or rate is not finite at or just after `last`
    // ("t = ... s: <what>"), or "".
    std::string firstNonFiniteAfter(const SimTK::State& last, const SimTK::State& trial, double lastGoodTime) const {
        if (trial.getNQ() == last.getNQ() && trial.getNU() == last.getNU() && trial.getNZ() == last.getNZ()) {
            const std::string bad = firstNonFinite(trial);
            // A failed CPODES run leaves no meaningful time in its states
            // (4.9e-324): then the time reached before the failing call is when.
            const double t = std::isfinite(trial.getTime()) && trial.getTime() >= lastGoodTime ? trial.getTime()
                                                                                               : lastGoodTime;
            if (!bad.empty()) return timeText(t) + ": " + bad;
        }
        const double t0 = last.getTime();
        for (double dt : {0.0, 1e-12, 1e-9, 1e-6}) {
            SimTK::State s = last;
            s.setTime(t0 + dt * std::max(1.0, t0));
            const std::string at = timeText(s.getTime()) + ": ";
            for (int i = 0; i < model_.numMuscles(); ++i)
                if (!std::isfinite(m_.muscleForces[i]->getExcitation(s)))
                    return at + "excitation of " + model_.muscleName(i);
            for (int i = 0; i < numActuators(); ++i)
                if (!std::isfinite(m_.actuatorForces->getControl(s, i)))
                    return at + "control of actuator " + m_.actuatorForces->spec(i).name;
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
    int numActuators() const { return m_.actuatorForces ? m_.actuatorForces->size() : 0; }

    const Model& model_;
    const Model::Impl& m_;
    SimulationResult& r_;
    GeometryWorkspace& workspace_;
    MuscleScratch& scratch_;
    bool keepRows_;
    std::vector<double> pose_, moment_, arms_;  // one row's, sized once
};

// CPODES (SUNDIALS C code inside SimTKmath) prints a message block on stderr
// at every failed attempt, 121 of them before a diverging run gives up, and
// SimTK::CPodesIntegrator does not expose its error handler. So stdout and
// stderr are pointed at a temporary file around each call into the
// integrator, and the last message is kept for the one-line report.
class CapturedOutput {
public:
    CapturedOutput() : file_(std::tmpfile()) {}
    ~CapturedOutput() {
        if (file_) std::fclose(file_);
    }
    CapturedOutput(const CapturedOutput&) = delete;
    CapturedOutput& operator=(const CapturedOutput&) = delete;

    // Runs `call` with file descriptors 1 and 2 on the file; keeps its last message.
    template <class Call>
    void around(Call call) {
        if (!file_) return call();
        std::fflush(stdout);
        std::fflush(stderr);
        const int saved[2] = {::dup(1), ::dup(2)};
        // An assertion inside SimTKmath aborts the process (Debian's Simbody
        // keeps its asserts): the handler gives the captured text back first.
        gSaved[0] = saved[0];
        gSaved[1] = saved[1];
        gCapture = ::fileno(file_);
        struct sigaction abortAction {}, previous {};
        abortAction.sa_handler = onAbort;
        sigemptyset(&abortAction.sa_mask);
        ::sigaction(SIGABRT, &abortAction, &previous);
        ::dup2(::fileno(file_), 1);
        ::dup2(::fileno(file_), 2);
        const auto restore = [&] {
            std::fflush(stdout);
            std::fflush(stderr);
            for (int fd : {1, 2}) {
                ::dup2(saved[fd - 1], fd);
                ::close(saved[fd - 1]);
            }
            ::sigaction(SIGABRT, &previous, nullptr);
            gCapture = -1;
            collect();
        };
        try {
            call();
        } catch (...) {
            restore();
            throw;
        }
        restore();
    }

    /// The last message printed, on one line ("" if none), and how many there were.
    const std::string& lastMessage() const { return last_; }
    int numMessages() const { return count_; }

private:
    // Async-signal-safe: descriptors back, the captured text to stderr, then
    // the default action.
    static void onAbort(int) {
        if (gCapture >= 0) {
            ::dup2(gSaved[0], 1);
            ::dup2(gSaved[1], 2);
            char buf[4096];
            off_t at = 0;
            ssize_t n;
            while ((n = ::pread(gCapture, buf, sizeof buf, at)) > 0) {
                if (::write(2, buf, static_cast<size_t>(n)) < 0) break;
                at += n;
            }
        }
        ::signal(SIGABRT, SIG_DFL);
        ::raise(SIGABRT);
    }
    static inline volatile int gCapture = -1;
    static inline volatile int gSaved[2] = {-1, -1};

    void collect() {
        // Through the descriptor, not the FILE (whose cached offset does not
        // see what was written through the dup'ed descriptors).
        const int fd = ::fileno(file_);
        struct stat st;
        if (::fstat(fd, &st) != 0 || st.st_size <= 0) return;
        std::string text(static_cast<size_t>(st.st_size), '\0');
        const ssize_t got = ::pread(fd, &text[0], text.size(), 0);
        text.resize(got > 0 ? static_cast<size_t>(got) : 0);
        if (::ftruncate(fd, 0) != 0 || ::lseek(fd, 0, SEEK_SET) != 0) return;
        // SUNDIALS starts each message with "[CPODES ERROR]" (or WARNING); a
        // block runs to the next one. Other text counts as one message.
        std::vector<std::string> blocks;
        size_t at = text.find('[');
        if (at == std::string::npos || text.compare(at, 7, "[CPODES") != 0) at = 0;
        while (at < text.size()) {
            const size_t next = text.find("[CPODES", at + 1);
            blocks.push_back(text.substr(at, next == std::string::npos ? std::string::npos : next - at));
            at = next;
        }
        for (const auto& b : blocks) {
            std::string line;
            for (char c : b) {
                const bool space = c == '\n' || c == '\r' || c == '\t' || c == ' ';
                if (space && (line.empty() || line.back() == ' ')) continue;
                line += space ? ' ' : c;
            }
            while (!line.empty() && line.back() == ' ') line.pop_back();
            if (line.empty()) continue;
            last_ = line;
            ++count_;
        }
    }

    std::FILE* file_;
    std::string last_;
    int count_ = 0;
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
    RosenbrockStepper(const Model& model, GeometryWorkspace& workspace, double accuracy)
        : integrator_(model, workspace, accuracy) {}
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
    throw ModelError(SourceLocation{}, "", "unknown integrator '" + name + "' (expected one of: " + integratorNames() + ")");
}

const char* integratorNames() {
    return "rk-merson, rk3, rk-feldberg, cpodes, semi-explicit-euler2, verlet, rosenbrock";
}

namespace {

void checkOptions(const SimulationOptions& o) {
    if (!(o.duration > 0) || !std::isfinite(o.duration))
        throw ModelError(SourceLocation{}, "", "duration must be finite and > 0 s");
    if (!(o.reportInterval > 0) || !std::isfinite(o.reportInterval))
        throw ModelError(SourceLocation{}, "", "report interval must be finite and > 0 s");
    if (!(o.accuracy > 0 && o.accuracy < 1)) throw ModelError(SourceLocation{}, "", "accuracy must be in (0, 1)");
    if (o.duration / o.reportInterval + 1 > kMaxReportRows)
        throw ModelError(SourceLocation{}, "",
                         "a report interval of " + numberText(o.reportInterval) + " s over " + numberText(o.duration) +
                             " s gives more than " + std::to_string(kMaxReportRows) + " rows; give a longer interval");
    if (!(o.maxWallTime > 0)) throw ModelError(SourceLocation{}, "", "the wall-time limit must be > 0 s");
}

// A prescribed control clamped to [lo, hi] (a muscle's excitation to [0, 1]:
// an OpenSim control function may overshoot it).
class ClampedControl final : public ScalarFunction {
public:
    ClampedControl(std::shared_ptr<const ScalarFunction> f, double lo, double hi) : f_(std::move(f)), lo_(lo), hi_(hi) {}
    double value(double t) const override {
        const double u = f_->value(t);
        return std::isnan(u) ? u : std::min(std::max(u, lo_), hi_);
    }
    double derivative(double t, int order) const override {
        const double u = f_->value(t);
        return u < lo_ || u > hi_ ? 0.0 : f_->derivative(t, order);
    }

private:
    std::shared_ptr<const ScalarFunction> f_;
    double lo_, hi_;
};

// Each run's inputs: u(t) per muscle (spec order) and per actuator.
struct Excitations {
    std::vector<std::shared_ptr<const ScalarFunction>> muscles, actuators;
};

// The options' excitations by muscle and actuator index, the model's
// prescribed controls (ModelSpec::controls) for those the options leave out;
// ModelError for a name that is neither.
Excitations excitationsOf(const ModelSpec& spec, const SimulationOptions& o) {
    const SourceLocation file{spec.sourceFile, 0};
    Excitations u;
    u.muscles.resize(spec.muscles.size());
    u.actuators.resize(spec.actuators.size());
    const auto slot = [&](const std::string& name) -> std::shared_ptr<const ScalarFunction>* {
        for (size_t i = 0; i < spec.muscles.size(); ++i)
            if (spec.muscles[i].name == name) return &u.muscles[i];
        for (size_t i = 0; i < spec.actuators.size(); ++i)
            if (spec.actuators[i].name == name) return &u.actuators[i];
        return nullptr;
    };
    for (const ControlSpec& c : spec.controls) {
        auto* f = slot(c.target);
        if (!f) continue;  // validation refuses it; a spec changed since is not run with it
        std::shared_ptr<const ScalarFunction> g = makeFunction(c.function);
        if (f >= u.muscles.data() && f < u.muscles.data() + u.muscles.size())
            g = std::make_shared<ClampedControl>(std::move(g), 0.0, 1.0);
        *f = std::move(g);
    }
    for (const auto& [name, f] : o.excitations) {
        auto* s = slot(name);
        if (!s)
            throw ModelError(file, "excitation of '" + name + "'",
                             "no muscle or actuator of the model has this name");
        *s = f;
    }
    return u;
}

// What of `o` a Model must have been built with (simulationModelOptions), as
// far as the built system shows it.
void checkBuiltFor(const Model& model, const SimulationOptions& o) {
    const Model::Impl& m = model.impl();
    const ModelSpec& spec = model.spec();
    const char* hint = "; build the Model with simulationModelOptions(options)";
    // A dynamics Model has gravity and the passive joints as forces besides
    // its muscles, whose elements are then dynamic (model/dynamics_elements.h).
    const bool dynamic = m.muscleForces.empty() ? model.numMuscles() == 0 && m.forces.getNumForces() >= 2
                                                : m.muscleForces[0]->isDynamic();
    if (!dynamic) throw std::invalid_argument(std::string("the Model was not built for dynamics") + hint);
    for (int i = 0; i < model.numMuscles(); ++i) {
        const MuscleSpec& ms = spec.muscles[i];
        const bool forced = o.rigidTendon || ms.rigidTendon ||
                            ms.parameter("tendon_slack_length", 0.0) <
                                o.rigidTendonBelowRatio * ms.parameter("optimal_fiber_length", 0.0);
        if (forced && !m.muscleForces[i]->rigidTendon())
            throw std::invalid_argument("muscle '" + ms.name +
                                        "' has a compliant tendon in the Model but the options make it rigid" + hint);
    }
    std::set<int> asked, built;
    for (const auto& [name, f] : o.prescribed) asked.insert(model.coordinateIndex(name));
    for (const auto& p : m.prescribed) built.insert(p.coordinate);
    if (asked != built) {
        std::string names;
        for (int c : built) names += (names.empty() ? "" : ", ") + model.coordinates()[c].name;
        throw std::invalid_argument("the options prescribe other coordinates than the Model was built to prescribe (" +
                                    (names.empty() ? std::string("none") : names) + ")" + hint);
    }
}

}  // namespace

ModelOptions simulationModelOptions(const SimulationOptions& o) {
    ModelOptions mo;
    mo.muscleForces = true;
    mo.dynamics = true;
    mo.rigidTendon = o.rigidTendon;
    mo.rigidTendonBelowRatio = o.rigidTendonBelowRatio;
    mo.prescribed = o.prescribed;
    mo.externalLoads = o.externalLoads;
    return mo;
}

SimulationResult simulate(const ModelSpec& spec, const SimulationOptions& o) {
    checkOptions(o);
    excitationsOf(spec, o);  // bad names before the (longer) build, as always
    const Model model(spec, simulationModelOptions(o));
    Workspace workspace(model);
    return simulate(model, workspace, o);
}

SimulationResult simulate(const Model& model, Workspace& workspace, const SimulationOptions& o) {
    checkOptions(o);
    if (&workspace.model() != &model) throw std::invalid_argument("the workspace was made for another Model");
    const ModelSpec& spec = model.spec();
    const SourceLocation file{spec.sourceFile, 0};
    const Model::Impl& m = model.impl();
    Excitations excitations = excitationsOf(spec, o);
    checkBuiltFor(model, o);

    // Initial state: pose and speeds, prescribed coordinates at their t = 0
    // values, constraints (mimic joints, partial prescriptions) satisfied.
    // The run starts from the Model's default state, whatever the workspace
    // held before: two runs on one workspace are two fresh runs.
    SimTK::State& s = workspace.updState();
    s = m.defaultState;
    s.setTime(0.0);
    for (int i = 0; i < model.numMuscles(); ++i) m.muscleForces[i]->setExcitation(s, excitations.muscles[i]);
    if (m.actuatorForces) m.actuatorForces->setControls(s, std::move(excitations.actuators));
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
    // The motions are the Model's (build-time); the options' must be the same
    // functions, checked where they start.
    for (const auto& [name, f] : o.prescribed) {
        const int c = model.coordinateIndex(name);
        const double q = s.getQ()[m.qIndex[c]], q0 = pose[c];
        if (!(std::fabs(q - q0) <= 1e-8 * (1 + std::fabs(q0))))
            throw std::invalid_argument("the prescribed motion of '" + name +
                                        "' is not the one the Model was built with (build-time: see "
                                        "simulationModelOptions)");
    }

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
    Recorder recorder(model, r, o.keepRows, workspace.geometry(), workspace.muscleScratch());
    std::unique_ptr<Stepper> stepper;
    if (o.integrator == IntegratorKind::Rosenbrock)
        stepper = std::make_unique<RosenbrockStepper>(model, workspace.geometry(), o.accuracy);
    else stepper = std::make_unique<SimbodyStepper>(o.integrator, m.system, o.accuracy);
    CapturedOutput integratorOutput;
    const bool capture = o.integrator == IntegratorKind::CPodes;
    const auto intoIntegrator = [&](auto call) {
        if (capture) integratorOutput.around(call);
        else call();
    };
    // CPODES's own last words, for a failure message.
    const auto integratorSaid = [&]() -> std::string {
        if (integratorOutput.numMessages() == 0) return "";
        return " (CPODES said, " + std::string(integratorOutput.numMessages() > 1 ? "last of " +
                                                   std::to_string(integratorOutput.numMessages()) + " times" : "once") +
               ": " + integratorOutput.lastMessage() + ")";
    };
    const auto start = std::chrono::steady_clock::now();
    const auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    try {
        intoIntegrator([&] { stepper->initialize(s); });
    } catch (const std::exception& e) {
        throw std::runtime_error("the initial state cannot be integrated: " + simbodyReason(e.what()) + integratorSaid());
    }
    const auto recordRow = [&] {
        const size_t row = recorder.record(stepper->getState());
        if (o.onRow) o.onRow(r, row);
    };
    recordRow();
    // The integrator returns after at most `stepsPerCheck` internal steps (and
    // at each event), so that a run whose step size collapses, or that turns
    // non-finite between reports, is stopped by the wall-time and finiteness
    // checks instead of stalling inside one stepTo(). The chunk is sized from
    // the steps' measured cost to take about 1/100 of the wall-time limit, so
    // that a slow model overruns the limit by about 1%, not by 200 steps.
    constexpr int kMaxStepsPerCheck = 200;
    int stepsPerCheck = kMaxStepsPerCheck;
    const long reports = static_cast<long>(std::ceil(o.duration / o.reportInterval - 1e-9));
    for (long k = 1; k <= reports && r.failure.empty(); ++k) {
        const double t = std::min(o.duration, k * o.reportInterval);
        while (r.failure.empty() && stepper->getState().getTime() < t) {
            const double before = wall(), timeBefore = stepper->getState().getTime();
            const int stepsBefore = stepper->getNumStepsTaken();
            try {
                intoIntegrator([&] { stepper->stepTo(t, stepsPerCheck); });
            } catch (const std::exception& e) {
                // Say what turned non-finite if that is why, else the integrator's own words.
                const std::string bad = recorder.firstNonFiniteAfter(stepper->getState(), stepper->getTrialState(), timeBefore);
                const std::string why = simbodyReason(e.what());
                const double trialTime = stepper->getTrialTime();
                const double failedAt = std::isfinite(trialTime) && trialTime >= timeBefore ? trialTime : timeBefore;
                r.failure = bad.empty() ? "the integrator failed at " + timeText(failedAt) + ": " + why
                                        : "the simulation diverged at " + bad + " is not finite";
                break;
            }
            const int taken = stepper->getNumStepsTaken() - stepsBefore;
            const double perStep = taken > 0 ? (wall() - before) / taken : 0.0;
            if (perStep > 0)
                stepsPerCheck = static_cast<int>(
                    std::clamp(0.01 * o.maxWallTime / perStep, 1.0, static_cast<double>(kMaxStepsPerCheck)));
            const SimTK::State& now = stepper->getState();
            const std::string bad = recorder.firstNonFinite(now);
            if (!bad.empty())
                r.failure = "the simulation diverged at " + timeText(now.getTime()) + ": " + bad + " is not finite";
            else if (wall() > o.maxWallTime)
                r.failure = "stopped at " + timeText(now.getTime()) + ": over the wall-time limit of " +
                            numberText(o.maxWallTime) + " s";
        }
        if (!r.failure.empty()) break;
        recordRow();
        r.simulatedTime = stepper->getState().getTime();
        if (o.progress) o.progress(r.simulatedTime, o.duration);
    }
    r.wallTime = wall();
    if (!r.failure.empty()) r.failure += integratorSaid();
    r.steps = stepper->getNumStepsTaken();
    r.completed = r.failure.empty();
    return r;
}

}  // namespace sinew
