// The skeleton of a built model: the Simbody system of segments and joints,
// the independent coordinates and where they live in the state, couplings
// (driven frames and followers) and the locked or prescribed coordinates.
// It is what the floor `model` builds; paths and muscles attach above it
// (engine/assembly) into the same system before its topology is closed.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "model/index_set.h"
#include "model/joint_kinematics.h"
#include "model/model.h"

namespace sinew {

class SpatialFunctionMobilizer;

/// A segment without a Simbody body of its own: its pose on a host body is a
/// known function of one independent coordinate (the patella, whose four
/// tibiopatellar coordinates follow the knee angle through coupler splines).
struct DrivenFrame {
    std::string segment;
    SimTK::MobilizedBodyIndex host;
    int coordinate = -1;            ///< independent coordinate that drives it
    SimTK::Transform X_HF;          ///< joint frame F in the host body
    SimTK::Transform X_SM;          ///< joint frame M in the driven segment
    JointKinematics motion;         ///< X_FM as a function of the coordinate
};

/// A mobilizer whose single q copies an independent coordinate of another
/// joint: a coupled joint whose segment has mass or children (URDF mimic
/// joints, a patella with mass). Its functions already hold the coupling
/// f(g(q_independent)), so q_follower = q_independent; poses set it explicitly
/// and a CoordinateCoupler constraint keeps the two equal in dynamics. Its
/// hinge column adds to the independent coordinate's (the chain rule with f').
struct FollowerMobility {
    SimTK::MobilizedBodyIndex body;
    int coordinate = -1;            ///< the independent coordinate it copies
    SimTK::QIndex q;
    SimTK::UIndex u;
    std::string joint;
};

/// Where a segment lives in the Simbody system.
struct SegmentPlacement {
    SimTK::MobilizedBodyIndex body; ///< its own body, or the host of its driven frame
    int drivenFrame = -1;           ///< index into drivenFrames, or -1
};

struct Skeleton {
    Skeleton() = default;
    Skeleton(const Skeleton&) = delete;  // the subsystems refer to `system`
    Skeleton& operator=(const Skeleton&) = delete;

    ModelSpec spec;
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    SimTK::State defaultState;      ///< realized to Position at the default pose

    std::vector<ModelCoordinate> coordinates;
    std::vector<SimTK::QIndex> qIndex;        ///< per coordinate
    std::vector<SimTK::UIndex> uIndex;        ///< per coordinate (u = dq/dt for every mobilizer used)
    std::vector<SimTK::MobilizedBodyIndex> coordinateBody;  ///< the body whose mobilizer owns it
    std::vector<int> coordinateMobility;      ///< its index among that mobilizer's u
    std::map<std::string, int> coordinateByName;
    std::map<std::string, SegmentPlacement> segments;
    std::vector<DrivenFrame> drivenFrames;
    std::vector<FollowerMobility> followers;
    /// dependsOn[b] holds coordinate c when c's own mobilizer is body b's or an ancestor's.
    std::vector<IndexSet> dependsOn;
    /// followersMoving[b] holds follower f when f's mobilizer is body b's or an ancestor's.
    std::vector<IndexSet> followersMoving;
    std::map<std::string, std::string> mobilizerKind;  ///< per joint

    /// Counts in-place parameter changes (engine/muscle/muscle_parameters.h,
    /// engine/path/path_parameters.h, engine/model/joint_function_parameters.h):
    /// a workspace that realized its pose before the latest one realizes it again.
    uint64_t parameterVersion = 0;
    /// The function built for each joint's six axes (null where the builder
    /// folded a constant into the mobilizer) and for each coupling (null if
    /// constant), by name: shared by every composed function, mobilizer and
    /// driven frame that evaluates it, and refit in place (ScalarFunction::refit).
    std::map<std::string, std::array<std::shared_ptr<ScalarFunction>, 6>> jointFunctions;
    std::map<std::string, std::shared_ptr<ScalarFunction>> couplingFunctions;

    /// With ModelOptions::dynamics: the prescribed coordinates, each driven by
    /// a Motion of its whole mobilizer (constraint invalid) or by a constraint.
    struct PrescribedCoordinate {
        int coordinate;
        SimTK::ConstraintIndex constraint;
    };
    std::vector<PrescribedCoordinate> prescribed;

    /// Custom mobilizers (owned by Simbody) whose state indices are bound
    /// once the topology is closed.
    std::vector<std::pair<SpatialFunctionMobilizer*, SimTK::MobilizedBodyIndex>> customMobilizers;

    /// The Simbody body a segment's points are fixed to (a driven frame's host).
    SimTK::MobilizedBodyIndex placement(const std::string& segment) const;
    /// Writes a pose (independent coordinates) into `state`'s q, followers included.
    void setCoordinateValues(SimTK::State& state, const std::vector<double>& pose) const;
    std::vector<double> defaultPose() const;
};

/// Builds the skeleton of `skeleton.spec` (validated) into its system, in
/// named steps: bodies and joints from ground outwards, followers and driven
/// frames bound to their independent coordinates, and which coordinates move
/// each body. `dynamics`: an unphysical inertia is refused (forward dynamics
/// needs one; otherwise the body is a point mass). The topology stays open for
/// the force elements of the floors above; close it with closeTopology.
/// Throws ModelError naming the element on anything it cannot represent.
void buildSkeleton(Skeleton& skeleton, bool dynamics);

/// Realizes the topology, maps each coordinate to its Simbody q and u, and
/// realizes the default state at the default pose (Stage::Position).
void closeTopology(Skeleton& skeleton);

}  // namespace sinew
