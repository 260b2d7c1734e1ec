// Inverse kinematics: the pose of a model in each frame of a marker trial.
//
// Per frame, the weighted least-squares fit of OpenSim's InverseKinematicsSolver
// (OpenSim/Simulation/InverseKinematicsSolver.cpp on Simbody's Assembler): it
// minimizes
//     f(q) = sum_i w_i |p_i(q) - x_i|^2 / (2 sum_i w_i)  +  sum_k w_k (q_k - v_k)^2 / 2
// over the free coordinates, where p_i is model marker i (ModelSpec::markers)
// and x_i its experimental position in that frame (markers missing from the
// frame are left out of both sums, as the Assembler's Markers goal skips NaN
// observations), and the second sum holds the coordinate tasks (OpenSim's
// IKCoordinateTask as Simbody's QValue goal). Clamped coordinates stay in
// their ranges (the Assembler's restrictQ); locked ones are held at their
// default values. Each frame starts from the previous frame's solution
// (carried on at the velocity of the two before: extrapolate).
//
// The solver is a bounded Levenberg-Marquardt (Gauss-Newton with damping, an
// active set for the ranges and NL2SOL's secant estimate of the second-order
// term, for residuals of centimetres) on Simbody's kinematics: marker positions and
// Jacobians from the GeometryWorkspace (system hinge columns), so couplings
// (followers, driven frames such as delp1990's patella, gait2354's spline knee
// translations) are exact. Why not the Assembler: see docs/ik.md (it is an
// order of magnitude slower per frame, measured in tools/benchmarks/ik_bench.cpp).
//
// Frames are solved in contiguous blocks on `threads` threads; each block's
// first frame starts from the model's default pose (as OpenSim's first frame
// does), the rest from the frame before. Blocks converge to the same minimum
// to what the objective resolves (1e-8 rad on a real walk, where f is flat to
// rounding over that distance along its least determined direction), not bit for bit.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "spec/diagnostics.h"

namespace sinew {

class Model;
class ScalarFunction;
struct MarkerTrajectories;
class Table;

/// A marker to track and its weight (OpenSim's IKMarkerTask with apply=true).
struct IKMarkerWeight {
    std::string marker;
    double weight = 1.0;
    SourceLocation where;  ///< where the task was given (setup file line), for messages
};

/// A coordinate to hold near a value (OpenSim's IKCoordinateTask with apply=true).
struct IKCoordinateTask {
    enum class ValueType { DefaultValue, ManualValue, FromFile };
    std::string coordinate;
    double weight = 0.0;
    ValueType valueType = ValueType::DefaultValue;
    double value = 0.0;                            ///< rad or m, for ManualValue
    std::shared_ptr<const ScalarFunction> trajectory;  ///< value (rad or m) of time (s), for FromFile
    SourceLocation where;
};

struct InverseKinematicsOptions {
    /// The markers to track and their weights. Empty: every model marker that
    /// the trial has, with weight 1 (OpenSim's MarkersReference default); else
    /// only these (OpenSim tracks only markers with an applied task). A name
    /// the model or the trial lacks is a warning naming `where` (OpenSim
    /// ignores it silently).
    std::vector<IKMarkerWeight> markerWeights;
    std::vector<IKCoordinateTask> coordinateTasks;
    /// Frames solved: OpenSim's rule (InverseKinematicsTool::run): the range
    /// is clipped to the trial's, then the frames nearest its ends and all
    /// between. A range that misses the trial is a ModelError at `timeRangeWhere`.
    double startTime = -std::numeric_limits<double>::infinity();
    double endTime = std::numeric_limits<double>::infinity();
    SourceLocation timeRangeWhere;
    /// Convergence: a frame is solved when no coordinate moves by more than
    /// this in an iteration (rad or m). OpenSim's `accuracy` (1e-5 there, on
    /// its objective) is looser; the default here is a tight exact minimum.
    double tolerance = 1e-9;
    int maxIterations = 200;
    /// Start each frame from the previous one carried on at its velocity
    /// (2 q[i-1] - q[i-2]); false: from the previous frame, as OpenSim.
    bool extrapolate = true;
    /// Threads for the blocks of frames (<= 0: all cores).
    int threads = 1;
    /// Called about ten times a second with frames done and total.
    std::function<void(size_t done, size_t total)> progress;
};

struct InverseKinematicsResult {
    std::vector<double> time;                  ///< s, the frames solved
    std::vector<std::vector<double>> poses;    ///< per frame, every independent coordinate (rad or m, Model order)
    std::vector<std::string> markers;          ///< the markers in use (model and trial, weight > 0)
    /// Per frame, over the markers in use present in it (unweighted, as
    /// InverseKinematicsTool's marker errors): sum of squared distances (m^2),
    /// their RMS and maximum (m), and the worst marker (index into `markers`,
    /// -1 when none is present).
    std::vector<double> totalSquaredError, rmsError, maxError;
    std::vector<int> worstMarker;
    std::vector<int> iterations;               ///< per frame
};

/// Solves every frame of `trial` in the time range.
/// @throws ModelError: a time range without frames (at options.timeRangeWhere),
/// a coordinate task naming an unknown or coupled coordinate, no marker in use.
/// Warnings (to `diagnostics`): a weighted marker the model or the trial lacks;
/// a coordinate that neither markers nor tasks determine (too few markers on its
/// segment), named with its segment, which then keeps its starting value.
InverseKinematicsResult solveInverseKinematics(const Model& model, const MarkerTrajectories& trial,
                                               const InverseKinematicsOptions& options = {},
                                               const DiagnosticPolicy& diagnostics = {});

/// One frame solved as OpenSim's AssemblySolver solves it (OpenSim's
/// MarkerPlacer: InverseKinematicsSolver::assemble on the static pose):
/// Simbody's Assembler with its Markers goal at the tasks' weights, a QValue
/// goal per coordinate task, clamped ranges as restrictQ and locked
/// coordinates locked, started from the model's default pose and stopped when
/// Simbody's optimizer meets `accuracy` (AssemblySolver's default 1e-4). It
/// does not go on to the exact minimum that solveInverseKinematics finds: it
/// is the pose OpenSim reports, for results that must match OpenSim's (the
/// markers `sinew scale` places). Returns a pose in Model coordinate order,
/// or an empty vector for a model this mapping does not cover (coupled
/// coordinates, or a tracked marker on a driven frame): the caller then uses
/// solveInverseKinematics. Checks and warnings as solveInverseKinematics.
std::vector<double> assembleFrameAsOpenSim(const Model& model, const MarkerTrajectories& trial, size_t frame,
                                           const InverseKinematicsOptions& options, double accuracy,
                                           const DiagnosticPolicy& diagnostics = {});

/// The marker errors as OpenSim's `_ik_marker_errors.sto`: time,
/// total_squared_error, marker_error_RMS, marker_error_max, then a text column
/// worst_marker.
Table markerErrorTable(const InverseKinematicsResult& result);

/// Writes a motion of the model (OpenSim .mot, degrees for rotations, metres)
/// atomically: its independent coordinates, with table/storage_file.h's
/// writeMotionFile (which takes names and values without a Model).
void writeMotionFile(const Model& model, const std::vector<double>& time,
                     const std::vector<std::vector<double>>& poses, const std::string& path);

}  // namespace sinew
