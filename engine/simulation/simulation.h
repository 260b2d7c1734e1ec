// Forward dynamic simulation of driven motion (the 1990 paper's closing plan):
// muscles excited over time, chosen coordinates prescribed, the rest moving
// under muscle, passive-joint and gravity forces, integrated by Simbody.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "math/scalar_function.h"
#include "motion/external_loads.h"
#include "model/model.h"
#include "spec/model_spec.h"
#include "table/table.h"

namespace sinew {

class Workspace;

enum class IntegratorKind {
    RungeKuttaMerson,
    RungeKutta3,
    RungeKuttaFeldberg,
    CPodes,
    SemiExplicitEuler2,
    Verlet,
    Rosenbrock
};
/// "rk-merson", "rk3", "rk-feldberg", "cpodes" (BDF, for stiff systems),
/// "semi-explicit-euler2", "verlet", "rosenbrock" (ROS2, linearly implicit in
/// the muscles' damping: rosenbrock_integrator.h); throws ModelError naming them.
IntegratorKind parseIntegrator(const std::string& name);
const char* integratorNames();

struct SimulationResult;

/// The most output rows a run may ask for (duration / report interval + 1).
/// About 3 kB per row for delp1990's 43 muscles in memory, 7 kB as text.
constexpr long kMaxReportRows = 100000;

struct SimulationOptions {
    double duration = 1.0;              ///< s
    IntegratorKind integrator = IntegratorKind::RungeKuttaMerson;
    double accuracy = 1e-4;             ///< the integrator's relative accuracy
    double reportInterval = 0.01;       ///< s between output rows
    bool rigidTendon = false;           ///< every muscle's rigid-tendon variant (no fiber state)
    /// Muscles with tendon slack length < this x optimal fiber length use the
    /// rigid tendon (ModelOptions::rigidTendonBelowRatio); 0: all compliant.
    double rigidTendonBelowRatio = 1.0;
    /// Excitation u(t) per muscle name, or control u(t) per actuator name
    /// (spec/actuator_spec.h: clamped to its [min_control, max_control]); those
    /// not named follow the model's prescribed control (ModelSpec::controls,
    /// muscles' clamped to [0, 1]) or are at 0. A name that is neither muscle
    /// nor actuator is a ModelError before the run.
    std::map<std::string, std::shared_ptr<const ScalarFunction>> excitations;
    /// q(t) (rad or m) per independent coordinate name. A prescribed
    /// coordinate may leave its range (even at t = 0); a locked one that is
    /// prescribed follows the prescription.
    std::map<std::string, std::shared_ptr<const ScalarFunction>> prescribed;
    /// Initial values (rad or m) and speeds (rad/s or m/s) by coordinate name;
    /// others at their defaults and at rest. Locked coordinates stay at their
    /// default value and take neither (ModelError).
    std::map<std::string, double> initialValues, initialSpeeds;
    /// External loads applied over time at the simulated time (OpenSim's
    /// ExternalLoads: motion/external_loads.h); null: none. Build-time, as
    /// the prescriptions (simulationModelOptions).
    std::shared_ptr<const ExternalLoads> externalLoads;
    /// s; the run stops (as a failure) beyond it. Checked after every chunk of
    /// integrator steps, chunks sized to take about 1/100 of it (at most 200
    /// steps), and the rows are recorded inside the limit: a run overruns it
    /// by one chunk and one row.
    double maxWallTime = 600.0;
    /// Called on the calling thread after each report: simulated time, duration.
    std::function<void(double, double)> progress;
    /// Called on the calling thread after each output row is recorded, with
    /// the result and that row's index in its tables (to stream rows to disk).
    /// May throw; the exception propagates out of simulate().
    std::function<void(const SimulationResult&, size_t row)> onRow;
    /// With false, the tables hold only the newest row (index 0, overwritten
    /// by the next): memory stays bounded however many rows onRow takes away.
    bool keepRows = true;
};

/// Outputs in SI, one row per report time, the first column "time".
struct SimulationResult {
    /// Coordinates (q), speeds (<coord>_u), activations (<muscle>.activation),
    /// fiber lengths (<muscle>.fiber_length, compliant tendons only).
    Table states;
    /// Per muscle: .tendon_force, .fiber_length, .fiber_velocity, .activation, .excitation.
    Table muscles;
    /// Per independent coordinate: moment:<coord> (sum of muscle tendon force x
    /// moment arm) and passive_moment:<coord> (limit springs and damping).
    Table moments;
    /// Per prescribed coordinate: <coord>_moment (rotational) or <coord>_force:
    /// the generalized force the prescription applied (inverse dynamics).
    Table prescribedForces;
    /// Per non-muscle actuator: <name>.control (clamped) and <name>.actuation
    /// (optimal_force x control: N m or N). Only "time" without actuators.
    Table actuators;
    bool completed = false;
    /// Why it stopped early: time and the first non-finite quantity, or the
    /// integrator's reason (with CPODES, its last own message, which it
    /// would otherwise print on stderr at every failed attempt).
    std::string failure;
    size_t numRows = 0;                 ///< rows recorded (also when keepRows is false)
    double simulatedTime = 0.0, wallTime = 0.0;
    int steps = 0;
    double realTimeFactor() const { return wallTime > 0 ? simulatedTime / wallTime : 0.0; }
};

/// Builds the model for dynamics (muscle-model plugins must be loaded) and
/// integrates it from the initial pose, with every muscle's fiber in isometric
/// equilibrium at its initial activation (= its excitation at t = 0). Throws
/// ModelError for bad names, an unreachable initial pose or options out of range
/// (more than kMaxReportRows rows); a run that diverges
/// or overruns maxWallTime returns completed = false with the rows before it.
/// The same as building Model(spec, simulationModelOptions(options)) and a
/// Workspace on it, and calling the overload below.
SimulationResult simulate(const ModelSpec& spec, const SimulationOptions& options);

/// The ModelOptions of a Model that simulate(model, workspace, options) can
/// run: built for dynamics, with the options' tendon choices (rigidTendon,
/// rigidTendonBelowRatio) and prescribed motions. These stay build-time: which
/// muscles have a fiber-length state and which mobilizers are driven by a
/// Motion or a constraint is the system's topology, and Simbody's
/// PrescribedMotion constraint takes its function when it is built (it cannot
/// read one from the State). Excitations are not among them: they are per run.
ModelOptions simulationModelOptions(const SimulationOptions& options);

/// Runs on an existing Model (built once with simulationModelOptions() of
/// options with the same tendon choices and prescribed motions) and a
/// Workspace made for it: the excitations, initial values and speeds,
/// integrator, duration and outputs of `options` are per run, held in the
/// workspace's State, so that one Model and Workspace run any number of
/// different simulations, each the same as on a fresh build. The run starts
/// from the Model's default state whatever the workspace held; afterwards the
/// workspace's pose is the last row's. Throws as the overload above, and
/// std::invalid_argument when the workspace is another Model's, or the Model
/// was not built for dynamics, has a compliant tendon that `options` make rigid,
/// or prescribes other coordinates or (checked at t = 0) other motions than
/// `options`. (A tendon the Model made rigid, where `options` would leave it
/// compliant, cannot be told from a muscle model that is always rigid: not checked.)
SimulationResult simulate(const Model& model, Workspace& workspace, const SimulationOptions& options);

}  // namespace sinew
