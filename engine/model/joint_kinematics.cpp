#include "model/joint_kinematics.h"

namespace sinew {

SimTK::Rotation bodyFixedXYZ(const Vec3d& a) {
    return SimTK::Rotation(SimTK::BodyRotationSequence, a[0], SimTK::XAxis, a[1], SimTK::YAxis, a[2], SimTK::ZAxis);
}

SimTK::Transform toTransform(const FrameSpec& f) {
    return SimTK::Transform(bodyFixedXYZ(f.orientation), toVec3(f.translation));
}

SimTK::Vec3 toVec3(const Vec3d& v) { return SimTK::Vec3(v[0], v[1], v[2]); }

SimTK::Transform JointKinematics::transform(double q) const {
    SimTK::Transform X;
    SimTK::Mat33 dR;
    SimTK::Vec3 dp;
    transformAndDerivative(q, X, dR, dp);
    return X;
}

void JointKinematics::transformAndDerivative(double q, SimTK::Transform& X, SimTK::Mat33& dR,
                                             SimTK::Vec3& dp) const {
    // R = R1 R2 R3 with R_k = exp([a_k]x v_k): successive body-fixed rotations.
    // dR/dq = sum_k R1..R_{k-1} [a_k]x R_k..R3 * dv_k/dq.
    SimTK::Rotation R[3];
    double dv[3];
    for (int k = 0; k < 3; ++k) {
        const double x = usesArgument[k] ? q : 0.0;
        R[k] = SimTK::Rotation(functions[k]->value(x), axes[k]);
        dv[k] = usesArgument[k] ? functions[k]->derivative(x, 1) : 0.0;
    }
    const SimTK::Mat33 R12 = R[0].asMat33() * R[1].asMat33();
    const SimTK::Mat33 R23 = R[1].asMat33() * R[2].asMat33();
    const SimTK::Mat33 Rall = R12 * R[2].asMat33();
    dR = SimTK::Mat33(0);
    if (dv[0] != 0) dR += SimTK::crossMat(SimTK::Vec3(axes[0])) * Rall * dv[0];
    if (dv[1] != 0) dR += R[0].asMat33() * SimTK::crossMat(SimTK::Vec3(axes[1])) * R23 * dv[1];
    if (dv[2] != 0) dR += R12 * SimTK::crossMat(SimTK::Vec3(axes[2])) * R[2].asMat33() * dv[2];

    SimTK::Vec3 p(0);
    dp = SimTK::Vec3(0);
    for (int k = 3; k < 6; ++k) {
        const double x = usesArgument[k] ? q : 0.0;
        p += functions[k]->value(x) * SimTK::Vec3(axes[k]);
        if (usesArgument[k]) dp += functions[k]->derivative(x, 1) * SimTK::Vec3(axes[k]);
    }
    X = SimTK::Transform(SimTK::Rotation(Rall, true), p);
}

void JointKinematics::velocityColumn(double q, SimTK::Vec3& w, SimTK::Vec3& v, SimTK::Vec3* dw,
                                     SimTK::Vec3* dv) const {
    // w = sum_k P_{k-1} a_k f_k' with P_{k-1} = R1..R_{k-1}. Since dP_{k-1}/dt
    // = [w_{<k}]x P_{k-1}, dw/dq = sum_k (w_{<k} x P_{k-1} a_k f_k' + P_{k-1} a_k f_k'').
    SimTK::Mat33 P(1);
    w = SimTK::Vec3(0);
    SimTK::Vec3 dwSum(0);
    for (int k = 0; k < 3; ++k) {
        const double x = usesArgument[k] ? q : 0.0;
        const SimTK::Vec3 Pa = P * SimTK::Vec3(axes[k]);
        if (usesArgument[k]) {
            const double f1 = functions[k]->derivative(x, 1);
            if (dw) dwSum += (w % Pa) * f1 + Pa * functions[k]->derivative(x, 2);
            w += Pa * f1;
        }
        P = P * SimTK::Rotation(functions[k]->value(x), axes[k]).asMat33();
    }
    v = SimTK::Vec3(0);
    SimTK::Vec3 dvSum(0);
    for (int k = 3; k < 6; ++k) {
        if (!usesArgument[k]) continue;
        v += functions[k]->derivative(q, 1) * SimTK::Vec3(axes[k]);
        if (dv) dvSum += functions[k]->derivative(q, 2) * SimTK::Vec3(axes[k]);
    }
    if (dw) *dw = dwSum;
    if (dv) *dv = dvSum;
}

}  // namespace sinew
