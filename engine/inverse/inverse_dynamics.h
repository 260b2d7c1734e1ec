// Inverse dynamics: the generalized forces that produce a motion under gravity
// and external loads, as OpenSim's InverseDynamicsTool computes them
// (OpenSim/Tools/InverseDynamicsTool.cpp, OpenSim/Simulation/InverseDynamicsSolver.cpp):
//
// 1. the motion's coordinates, padded by point reflection by half their length
//    and low-pass filtered at the given cutoff (math/signal_filter.h), after
//    resampling at the smallest time step when the samples are not evenly
//    spaced (as Storage::lowpassIIR does, with a quintic spline);
// 2. a quintic interpolating natural spline per coordinate (OpenSim's GCVSpline
//    of degree 5 with zero error variance; math/natural_spline.h) gives q, dq/dt
//    and d2q/dt2 at the (resampled) sample times within the time range;
// 3. at each time, Simbody's SimbodyMatterSubsystem::calcResidualForceIgnoringConstraints
//    gives tau = M(q) q'' + C(q, q') - applied, with gravity and the external
//    loads (model/applied_loads.h) as the applied forces. Muscles and other
//    force elements are not applied (OpenSim's forces_to_exclude = Muscles, and
//    a Sinew model has no other force elements outside forward dynamics).
//
// The generalized forces are reported per independent coordinate: a follower
// (model/skeleton.h, a coupled joint with mass, as a patella body) adds its
// residual to the coordinate it follows (q_follower = q_independent, so by
// virtual work tau = tau_own + tau_follower). OpenSim reports a coupled
// coordinate's own column instead (its CoordinateCouplerConstraint is ignored).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "motion/external_loads.h"
#include "motion/motion_file.h"
#include "table/table.h"

namespace SimTK {
class State;
}

namespace sinew {

class Model;
class BoundExternalLoads;

/// One state's inverse dynamics on a Model (any ModelOptions; its force
/// elements are not used). Holds its own SimTK::State: one per thread.
class InverseDynamicsSolver {
public:
    /// @throws ModelError as BoundExternalLoads (a body the model lacks).
    explicit InverseDynamicsSolver(const Model& model, std::shared_ptr<const ExternalLoads> loads = {});
    ~InverseDynamicsSolver();
    InverseDynamicsSolver(const InverseDynamicsSolver&) = delete;
    InverseDynamicsSolver& operator=(const InverseDynamicsSolver&) = delete;

    /// The generalized forces (N m or N, per Model::coordinates()) at time t
    /// (the external loads' time) for values q, speeds u = dq/dt and
    /// accelerations a = d2q/dt2 of every independent coordinate (SI).
    /// @throws std::invalid_argument for sizes other than the number of coordinates.
    void solve(double t, const std::vector<double>& q, const std::vector<double>& u, const std::vector<double>& a,
               std::vector<double>& tau);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct InverseDynamicsOptions {
    /// Hz; negative: no filtering (OpenSim's default of -1). 0 is refused.
    double lowpassCutoff = -1.0;
    /// The frames reported: the (resampled) sample times from the last one at
    /// or before max(startTime, first time) to the last one at or before
    /// min(endTime, last time) of the motion.
    double startTime = -std::numeric_limits<double>::infinity();
    double endTime = std::numeric_limits<double>::infinity();
    std::shared_ptr<const ExternalLoads> externalLoads;  ///< null: none
};


/// Inverse dynamics of a motion (values in the file's units: degrees when
/// inDegrees). Columns that name no independent coordinate of the model are
/// ignored (OpenSim's coupled coordinates among them); coordinates the motion
/// lacks are held at their defaults. Returns a Table with `time` (s) and one
/// column per independent coordinate, `<name>_moment` (N m) for rotational
/// and `<name>_force` (N) for translational ones, in Model::coordinates() order.
/// @throws ModelError naming the motion file: fewer than 6 frames (a quintic
///         spline needs them), no column naming a coordinate, no frame in the
///         time range, a cutoff of 0 or not finite; naming the loads' file:
///         no load data within the frames' time span.
Table inverseDynamics(const Model& model, const MotionTable& motion, const InverseDynamicsOptions& options = {});

/// OpenSim's InverseDynamicsTool setup (2.x/3.x and 4.x layouts), paths
/// resolved against the setup file's folder (empty when not given).
struct InverseDynamicsSetup {
    std::string file;                       ///< the setup file
    std::string modelFile, coordinatesFile, externalLoadsFile;
    std::string resultsDirectory, outputGenForceFile;  ///< output = resultsDirectory / outputGenForceFile
    double lowpassCutoff = -1.0;            ///< Hz, negative: none
    double startTime = -std::numeric_limits<double>::infinity();
    double endTime = std::numeric_limits<double>::infinity();
    std::vector<std::string> forcesToExclude;
    int line = 0;                           ///< of the InverseDynamicsTool element
};

/// Reads a setup file. Implemented in plugins/osim/setup/inverse_dynamics_setup_reader.cpp
/// (link sinew_osim_setup). @throws ModelError naming file, line and element:
/// no InverseDynamicsTool, a malformed number or time range.
InverseDynamicsSetup readInverseDynamicsSetup(const std::string& path, const DiagnosticPolicy& diagnostics = {});

/// The model spec an inverse dynamics needs: `spec` without its muscles and
/// muscle groups (never applied, and their paths cost most of a model's build).
ModelSpec withoutMuscles(ModelSpec spec);

}  // namespace sinew
