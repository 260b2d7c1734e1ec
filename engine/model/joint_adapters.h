// Each joint becomes one Simbody mobilizer through a small adapter:
//   no coordinates, constant functions          -> Weld
//   one rotation = identity(q), rest constant    -> Pin on an aligned frame (exact)
//   one translation = identity(q), rest constant -> Slider on an aligned frame (exact)
//   six identity functions, translations along the rotation axes (in any
//   order: OpenSim's pelvis turns about z, x, y and moves along x, y, z) -> Bushing (free joint)
//   rotation + two translations in its plane     -> Planar on an aligned frame (exact)
//   three identity rotations, orthonormal axes   -> Gimbal on an aligned frame (exact)
//   any other one-coordinate joint               -> SpatialFunctionMobilizer (the knee)
//   anything else                                -> FunctionBased (six functions)
// Every one of them has u = dq/dt, which the moment-arm code relies on.
#pragma once

#include "model/joint_kinematics.h"

namespace sinew {

/// A joint ready to be mobilized: frames, six functions of the joint's local
/// independent coordinates (argument index -1 for constants).
struct JointPlan {
    std::string name;
    SimTK::Transform X_PF, X_BM;
    std::array<std::shared_ptr<const ScalarFunction>, 6> functions;
    std::array<int, 6> argument{-1, -1, -1, -1, -1, -1};  ///< local coordinate index or -1
    std::array<bool, 6> identity{};                      ///< function is exactly f(q) = q
    std::array<SimTK::UnitVec3, 6> axes;
    int numCoordinates = 0;
    bool specialize = true;  ///< false: always FunctionBased (tests compare the two)
};

class SpatialFunctionMobilizer;

struct AddedMobilizer {
    SimTK::MobilizedBody mobod;
    std::string kind;                            ///< "Weld", "Pin", "Slider", "Bushing", "Planar", "Gimbal", "SpatialFunction", "FunctionBased"
    SpatialFunctionMobilizer* custom = nullptr;  ///< owned by Simbody; bind its state indices after topology
    /// The mobility (index among the mobilizer's q and u) of each of the
    /// joint's local coordinates: the identity but for a Bushing whose
    /// translations come in another order than its rotation axes.
    std::array<int, 6> mobility{0, 1, 2, 3, 4, 5};
};

/// Adds the mobilizer for `plan` between `parent` and a new body.
AddedMobilizer addMobilizer(SimTK::MobilizedBody& parent, const SimTK::Body& body, const JointPlan& plan);

}  // namespace sinew
