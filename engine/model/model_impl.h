// Model internals: the Simbody system and the name maps. Include only from
// engine/model, engine/path and engine/muscle (it pulls in Simbody).
#pragma once

#include <cstdint>
#include <map>

#include "model/joint_kinematics.h"
#include "model/model.h"
#include "path/musculotendon_path.h"

namespace sinew {

class MuscleModel;
class MusculotendonForce;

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

struct Model::Impl {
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
    /// Bit c of dependsOn[b]: coordinate c's own mobilizer is body b's or an ancestor's.
    std::vector<uint64_t> dependsOn;
    /// Bit f of followersMoving[b]: follower f's mobilizer is body b's or an ancestor's.
    std::vector<uint64_t> followersMoving;

    std::vector<MusculotendonPath> paths;     ///< one per muscle, in spec order
    std::vector<std::vector<int>> spanned;    ///< per muscle
    std::map<std::string, int> muscleByName;
    std::map<std::string, std::string> mobilizerKind;  ///< per joint

    std::vector<std::unique_ptr<MuscleModel>> muscleModels;  ///< per muscle, with ModelOptions::muscleForces
    std::vector<const MusculotendonForce*> muscleForces;     ///< owned by the force subsystem (or its MusculotendonForceSet)
    std::vector<SimTK::ForceIndex> muscleForceIndex;

    /// With ModelOptions::dynamics: the prescribed coordinates, each driven by
    /// a Motion of its whole mobilizer (constraint invalid) or by a constraint.
    struct PrescribedCoordinate {
        int coordinate;
        SimTK::ConstraintIndex constraint;
    };
    std::vector<PrescribedCoordinate> prescribed;

    /// Resolves the host body and the location in it of a point on `segment`
    /// (for tests and drawing); `ds` is its derivative along the driving coordinate.
    SimTK::MobilizedBodyIndex placement(const std::string& segment) const;
    /// Writes a pose (independent coordinates) into `state`'s q, followers included.
    void setCoordinateValues(SimTK::State& state, const std::vector<double>& pose) const;
    std::vector<double> defaultPose() const;
};

/// Binds every muscle's path points to bodies and computes which coordinates
/// each muscle spans (engine/path/musculotendon_path.cpp).
void compileMusculotendonPaths(Model::Impl& model);

}  // namespace sinew
