// Workspace: everything that changes when one Model is evaluated, as MuJoCo's
// mjData and Pinocchio's Data are to their models. The Model is immutable and
// shared; each thread makes its own Workspace and passes it to every
// evaluation: set the pose, compute paths (lengths, moment arms, active
// points), evaluate muscles (isometric equilibrium at the pose), landmark and
// station positions with their Jacobians, and step a simulation
// (simulation/simulation.h). It holds the SimTK::State and all the scratch
// those evaluations need, allocated at construction; nothing is kept in
// thread_local globals or in mutable members of const objects.
//
// It lives on the muscle floor (it needs paths and muscle models); its path
// part is the GeometryWorkspace (path/geometry_workspace.h), which code below
// this floor and existing callers keep using directly.
//
// Every entry checks its arguments: a pose or an output of the wrong size, a
// muscle index out of range or an unknown landmark throws
// std::invalid_argument naming what was expected and what was got
// (spec/argument_check.h).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "muscle/muscle_model.h"
#include "path/geometry_workspace.h"

namespace SimTK {
class State;
}

namespace sinew {

class Model;
struct MuscleScratch;

class Workspace {
public:
    explicit Workspace(const Model& model);
    ~Workspace();
    Workspace(const Workspace&) = delete;
    Workspace& operator=(const Workspace&) = delete;

    const Model& model() const;

    /// Sets every independent coordinate (rad or m, Model::coordinates() order)
    /// and realizes kinematics. Throws std::invalid_argument for a wrong size;
    /// does not check ranges (Model::checkPose).
    void setPose(const std::vector<double>& pose);
    void setPose(const double* pose, size_t size);
    const std::vector<double>& pose() const;

    /// Musculotendon length (m) at the pose.
    double length(int muscle);
    /// Length (returned) and moment arms r_c = -dL/dq_c over every independent
    /// coordinate; `momentArms` is resized to their number.
    double lengthAndMomentArms(int muscle, std::vector<double>& momentArms);
    /// The same into momentArms[0 .. size); size must be the number of coordinates.
    double lengthAndMomentArms(int muscle, double* momentArms, size_t size);
    /// The active path points in ground (m); see GeometryWorkspace.
    std::vector<std::array<double, 3>> activePointsInGround(int muscle, std::vector<int>* pathIndices = nullptr);

    /// The muscle's isometric equilibrium at the pose and activation `a` in
    /// [0, 1] (fiber length, pennation, forces). Needs a Model built with
    /// ModelOptions::muscleForces (std::logic_error otherwise).
    MuscleEquilibrium muscleEquilibrium(int muscle, double activation);

    /// Landmark (ModelSpec::landmarks) by name: its index, or -1.
    int findLandmark(const std::string& name) const;
    /// Position in ground (m) of a landmark at the pose; throws
    /// std::invalid_argument for an unknown name.
    std::array<double, 3> landmarkPosition(const std::string& name);
    /// Position in ground and Jacobian d p_G / d q (3 x n, row-major: J[i * n + c],
    /// m per rad or dimensionless) over the n independent coordinates, couplings
    /// (followers, driven frames) included by the chain rule. `jacobian` is resized.
    void landmarkJacobian(const std::string& name, std::array<double, 3>& p_G, std::vector<double>& jacobian);
    /// The same for a point fixed on a segment, at `p_S` (m) in its frame.
    void stationJacobian(const std::string& segment, const std::array<double, 3>& p_S, std::array<double, 3>& p_G,
                         std::vector<double>& jacobian);

    /// Motion-capture markers (ModelSpec::markers) by index, for inverse
    /// kinematics: see GeometryWorkspace::markerJacobians. `p_G` is resized to
    /// 3 markers.size(), `jacobian` to 3 markers.size() x n (row-major).
    int findMarker(const std::string& name) const;
    void markerPositions(const std::vector<int>& markers, std::vector<double>& p_G);
    void markerJacobians(const std::vector<int>& markers, std::vector<double>& p_G, std::vector<double>& jacobian);

    /// The path part (what analyses and the server use).
    GeometryWorkspace& geometry();
    /// The workspace's Simbody state (realized to Position at pose()).
    /// simulate() starts each run from it.
    SimTK::State& updState();
    const SimTK::State& getState() const;
    /// The scratch of muscle evaluations outside Simbody's realize loop (body
    /// poses and one path's points: muscle/musculotendon_force.h), for simulate().
    MuscleScratch& muscleScratch();

private:
    const Model& model_;
    GeometryWorkspace geometry_;
    std::vector<double> jacobianScratch_;  ///< landmarkPosition's Jacobian, sized at construction
    std::unique_ptr<MuscleScratch> muscleScratch_;
};

}  // namespace sinew
