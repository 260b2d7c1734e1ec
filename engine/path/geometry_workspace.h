// Musculotendon lengths and moment arms at a pose.
//
// A GeometryWorkspace owns a SimTK::State for one Model; make one per thread.
// setPose() realizes positions and the system Jacobian once; then each muscle's
// length and moment arms cost only a pass over its points (Jacobian computed once
// per pose, not once per muscle).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace sinew {

class Model;

class GeometryWorkspace {
public:
    explicit GeometryWorkspace(const Model& model);
    ~GeometryWorkspace();
    GeometryWorkspace(const GeometryWorkspace&) = delete;
    GeometryWorkspace& operator=(const GeometryWorkspace&) = delete;

    /// Sets every independent coordinate (rad or m, in Model::coordinates()
    /// order) and realizes kinematics. Does not check ranges (Model::checkPose).
    void setPose(const std::vector<double>& pose);
    const std::vector<double>& pose() const;

    /// Musculotendon length (m): the sum of the straight segments between the
    /// active path points, in ground.
    double length(int muscle) const;

    /// Length (returned) and the moment arm about every independent coordinate,
    /// r_c = -dL/dq_c (m per rad, or dimensionless for translations), written to
    /// momentArms[0 .. numCoordinates). Exact: from the system Jacobian, the
    /// derivative of moving points, and the coupling derivative of driven frames.
    /// Coordinates the muscle does not span get exactly 0.
    double lengthAndMomentArms(int muscle, double* momentArms) const;

    /// The active path points in ground (m), for drawing and tests.
    /// With `pathIndices`, also which path point each one is (an index into the
    /// muscle's MuscleSpec::path), -1 for a wrap's tangent points.
    std::vector<std::array<double, 3>> activePointsInGround(int muscle, std::vector<int>* pathIndices = nullptr) const;

    /// Pose of a segment's frame in ground: rotation (row-major 3x3) and origin (m).
    void segmentPose(const std::string& segment, std::array<double, 9>& R_GS, std::array<double, 3>& p_GS) const;

    const Model& model() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sinew
