// The motion X_FM(q) of a joint given by six spatial functions (OpenSim's
// CustomJoint / SpatialTransform), evaluated outside Simbody.
//
// Used for segments whose pose is a known function of another joint's
// coordinate (the patella), and by tests as an independent check.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "math/scalar_function.h"
#include "model/simbody.h"

namespace sinew {

/// Six functions of one independent coordinate (argument) or constants.
struct JointKinematics {
    std::array<std::shared_ptr<const ScalarFunction>, 6> functions;  ///< rotation1..3, translation1..3
    std::array<SimTK::UnitVec3, 6> axes;
    std::array<bool, 6> usesArgument{};  ///< false: evaluated at 0 (constant)

    /// X_FM at argument value q.
    SimTK::Transform transform(double q) const;
    /// X_FM and its derivative with respect to q: dR/dq and dp/dq.
    void transformAndDerivative(double q, SimTK::Transform& X, SimTK::Mat33& dR, SimTK::Vec3& dp) const;
    /// The hinge column in F per unit dq/dt: angular velocity w of M in F and
    /// velocity v of M's origin; and, if asked, their derivatives by q.
    void velocityColumn(double q, SimTK::Vec3& w, SimTK::Vec3& v, SimTK::Vec3* dw, SimTK::Vec3* dv) const;
};

/// Rotation by a body-fixed X-Y-Z Euler sequence (OpenSim's frame orientation).
SimTK::Rotation bodyFixedXYZ(const Vec3d& angles);
SimTK::Transform toTransform(const FrameSpec& frame);
SimTK::Vec3 toVec3(const Vec3d& v);

}  // namespace sinew
