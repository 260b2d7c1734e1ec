// Musculotendon lengths and moment arms at a pose.
//
// A GeometryWorkspace owns a SimTK::State for one Model and all the scratch its
// evaluations need (allocated at construction: nothing thread_local, nothing
// mutable behind a const method); make one per thread. It is the path part of
// a Workspace (muscle/workspace.h). setPose() realizes the position kinematics and the system
// Jacobian once; then each muscle's length and moment arms cost only a pass
// over its points (Jacobian computed once per pose, not once per muscle).
//
// Every entry checks its arguments (spec/argument_check.h): a pose or output of
// the wrong size, a muscle index out of range, an unknown segment or landmark
// throw std::invalid_argument naming what was expected and what was got.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace SimTK {
class State;
}

namespace sinew {

class Model;

class GeometryWorkspace {
public:
    explicit GeometryWorkspace(const Model& model);
    ~GeometryWorkspace();
    GeometryWorkspace(const GeometryWorkspace&) = delete;
    GeometryWorkspace& operator=(const GeometryWorkspace&) = delete;

    /// Sets every independent coordinate (rad or m, in Model::coordinates()
    /// order) and realizes kinematics. Does not check ranges (Model::checkPose);
    /// throws std::invalid_argument unless there is one value per coordinate.
    void setPose(const std::vector<double>& pose);
    void setPose(const double* pose, size_t size);
    const std::vector<double>& pose() const;

    /// Musculotendon length (m): the sum of the straight segments between the
    /// active path points, in ground.
    double length(int muscle);

    /// Length (returned) and the moment arm about every independent coordinate,
    /// r_c = -dL/dq_c (m per rad, or dimensionless for translations), written to
    /// momentArms[0 .. numCoordinates). Exact: from the system Jacobian, the
    /// derivative of moving points, and the coupling derivative of driven frames.
    /// Coordinates the muscle does not span get exactly 0. The caller sizes
    /// `momentArms` (unchecked: prefer the overloads below).
    double lengthAndMomentArms(int muscle, double* momentArms);
    /// The same, with `momentArms` resized to the number of coordinates.
    double lengthAndMomentArms(int muscle, std::vector<double>& momentArms);
    /// The same into momentArms[0 .. size); throws std::invalid_argument unless
    /// size is the number of coordinates.
    double lengthAndMomentArms(int muscle, double* momentArms, size_t size);

    /// The active path points in ground (m), for drawing and tests.
    /// With `pathIndices`, also which path point each one is (an index into the
    /// muscle's MuscleSpec::path), -1 for a wrap's tangent points.
    std::vector<std::array<double, 3>> activePointsInGround(int muscle, std::vector<int>* pathIndices = nullptr);

    /// Pose of a segment's frame in ground: rotation (row-major 3x3) and origin (m).
    /// Like every reader of the pose here it is non-const: after an in-place
    /// parameter change (Model::parameterVersion) it realizes the pose again.
    void segmentPose(const std::string& segment, std::array<double, 9>& R_GS, std::array<double, 3>& p_GS);

    /// Position in ground (m) of the point `p_S` (m, in the segment's frame) and
    /// its Jacobian d p_G / d q over the independent coordinates, row-major
    /// 3 x n (jacobian[i * n + c]; m per rad, or dimensionless for a
    /// translation). A coordinate moves the point through its own mobilizer and
    /// through every follower and driven frame coupled to it (the chain rule,
    /// as in the moment arms). `jacobian` holds `size` = 3 n values.
    void stationJacobian(const std::string& segment, const std::array<double, 3>& p_S, std::array<double, 3>& p_G,
                         double* jacobian, size_t size);
    /// The same for a landmark (ModelSpec::landmarks) by name.
    void landmarkJacobian(const std::string& landmark, std::array<double, 3>& p_G, double* jacobian,
                          size_t size);
    /// Index of a landmark in ModelSpec::landmarks, or -1.
    int findLandmark(const std::string& name) const;

    /// Motion-capture markers (ModelSpec::markers) by index: what inverse
    /// kinematics evaluates in its inner loop, so no names are looked up and
    /// nothing is allocated. Each marker's body, its location on the body and
    /// the screws that move it are resolved at construction.
    size_t numMarkers() const;
    /// Index of a marker in ModelSpec::markers, or -1.
    int findMarker(const std::string& name) const;
    /// Positions in ground (m) of markers[0 .. count): p_G[3k + i] is
    /// coordinate i of markers[k]. Throws std::invalid_argument for an index
    /// out of range.
    void markerPositions(const int* markers, size_t count, double* p_G);
    /// The same and their Jacobians d p_G / d q over the n independent
    /// coordinates: jacobian is row-major 3 count x n, row 3k + i for
    /// coordinate i of markers[k] (m per rad, or dimensionless), couplings
    /// included as in stationJacobian (the same numbers). `jacobian` holds
    /// 3 count n values.
    void markerJacobians(const int* markers, size_t count, double* p_G, double* jacobian);
    /// The independent coordinates that can move a marker (its body's own
    /// and its ancestors' mobilizers, followers, a driven frame's coordinate),
    /// increasing: the only columns of its Jacobian that can be non-zero.
    std::vector<int> markerCoordinates(int marker) const;

    /// The state, realized to Position at pose() (setPose realizes only the
    /// position kinematics; these complete the stage). A caller that changes its q
    /// (simulate() does) calls setPose() again before asking for geometry.
    SimTK::State& updState();
    const SimTK::State& getState() const;

    const Model& model() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sinew
