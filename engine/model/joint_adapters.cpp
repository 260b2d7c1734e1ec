#include "model/joint_adapters.h"

#include <stdexcept>

#include "model/function_adapter.h"
#include "model/spatial_function_mobilizer.h"

namespace sinew {
namespace {

// Constant part of the joint motion: rotations k1..k2-1 and all translations.
SimTK::Rotation constantRotations(const JointPlan& p, int from, int to) {
    SimTK::Rotation R;  // identity
    for (int k = from; k < to; ++k) R = R * SimTK::Rotation(p.functions[k]->value(0.0), p.axes[k]);
    return R;
}

SimTK::Vec3 constantTranslation(const JointPlan& p) {
    SimTK::Vec3 t(0);
    for (int k = 3; k < 6; ++k) t += p.functions[k]->value(0.0) * SimTK::Vec3(p.axes[k]);
    return t;
}

// The function index k in [from, to) if the joint has one coordinate and is a
// pure revolute (rotations 0..2) or slider (translations 3..5): function k =
// identity(q), the other five constant.
int soleIdentityAxis(const JointPlan& p, int from, int to) {
    if (p.numCoordinates != 1) return -1;
    int axis = -1;
    for (int k = 0; k < 6; ++k) {
        if (p.argument[k] < 0 || p.functions[k]->isConstant()) continue;
        if (k < from || k >= to || !p.identity[k] || axis >= 0) return -1;
        axis = k;
    }
    return axis;
}

// C = [a1 a2 a3] when its columns are orthonormal and right-handed.
bool orthonormalFrame(const SimTK::UnitVec3& a1, const SimTK::UnitVec3& a2, const SimTK::UnitVec3& a3,
                      SimTK::Rotation& C) {
    SimTK::Mat33 m;
    m.col(0) = SimTK::Vec3(a1);
    m.col(1) = SimTK::Vec3(a2);
    m.col(2) = SimTK::Vec3(a3);
    if ((~m * m - SimTK::Mat33(1)).norm() > 1e-12 || SimTK::det(m) < 0) return false;
    C = SimTK::Rotation(m, true);
    return true;
}

// The rotation C = [a1 a2 a3] if the joint is three identity rotations about
// orthonormal, right-handed axes in coordinate order with constant
// translations: then R1 R2 R3 = C Rx(q0) Ry(q1) Rz(q2) C^T, a Gimbal (body-fixed
// 1-2-3, u = dq/dt) on frames turned by C. The hip of gait2392 and Delp 1990
// (axes z, x, y) is one.
bool gimbalFrame(const JointPlan& p, SimTK::Rotation& C) {
    if (p.numCoordinates != 3) return false;
    for (int k = 0; k < 3; ++k)
        if (p.argument[k] != k || !p.identity[k]) return false;
    for (int k = 3; k < 6; ++k)
        if (p.argument[k] >= 0 && !p.functions[k]->isConstant()) return false;
    return orthonormalFrame(p.axes[0], p.axes[1], p.axes[2], C);
}

bool isZero(const JointPlan& p, int k) { return p.argument[k] < 0 && p.functions[k]->value(0.0) == 0.0; }

// Six identity functions, the rotations' coordinates in order, each
// translation along one of the rotation axes C = [a1 a2 a3]: X_FM = T(C t)
// C Rx Ry Rz C^T, which is Simbody's Bushing (translate in F, then body-fixed
// 1-2-3; u = dq/dt) on frames turned by C, its translation t_j along a_j. URDF
// floating joints and floating bases are this with t in coordinate order;
// OpenSim's pelvis (rotations about z, x, y, translations along x, y, z) with
// t = (tz, tx, ty): `mobility` maps each coordinate to its Bushing q.
bool bushingFrame(const JointPlan& p, SimTK::Rotation& C, std::array<int, 6>& mobility) {
    if (p.numCoordinates != 6) return false;
    for (int k = 0; k < 6; ++k)
        if (p.argument[k] < 0 || !p.identity[k] || (k < 3 && p.argument[k] != k)) return false;
    std::array<int, 6> m{0, 1, 2, -1, -1, -1};
    for (int k = 3; k < 6; ++k) {
        int along = -1;
        for (int j = 0; j < 3; ++j)
            if ((SimTK::Vec3(p.axes[k]) - SimTK::Vec3(p.axes[j])).norm() <= 1e-12) along = j;
        const int c = p.argument[k];
        if (along < 0 || c < 3 || m[c] >= 0) return false;
        m[c] = 3 + along;
    }
    for (int k = 3; k < 6; ++k)
        for (int l = 3; l < k; ++l)
            if (m[k] == m[l]) return false;  // two translations along one axis
    if (!orthonormalFrame(p.axes[0], p.axes[1], p.axes[2], C)) return false;
    mobility = m;
    return true;
}

// rotation1 = identity(q0) about n, translation1 = identity(q1) along e1,
// translation2 = identity(q2) along e2, translation3 constant 0, rotations 2
// and 3 constant, with C = [e1 e2 n] orthonormal: X_FM = T(q1 e1 + q2 e2)
// R_n(q0) C_t, Simbody's Planar (z rotation, x-y translation in F; q = angle,
// x, y) on frames turned by C, the trailing constant rotations C_t (the
// pelvis of leg6dof9musc turns 0.8 deg about y after its tilt) moved into M.
bool planarFrame(const JointPlan& p, SimTK::Rotation& C) {
    if (p.numCoordinates != 3) return false;
    if (p.argument[0] != 0 || !p.identity[0] || p.argument[3] != 1 || !p.identity[3] || p.argument[4] != 2 ||
        !p.identity[4])
        return false;
    if (p.argument[1] >= 0 || p.argument[2] >= 0 || !isZero(p, 5)) return false;
    return orthonormalFrame(p.axes[3], p.axes[4], p.axes[0], C);
}

}  // namespace

AddedMobilizer addMobilizer(SimTK::MobilizedBody& parent, const SimTK::Body& body, const JointPlan& p) {
    if (p.numCoordinates == 0 && p.specialize) {
        const SimTK::Transform X_FM(constantRotations(p, 0, 3), constantTranslation(p));
        return {SimTK::MobilizedBody::Weld(parent, p.X_PF * X_FM, body, p.X_BM), "Weld"};
    }
    const int k = p.specialize ? soleIdentityAxis(p, 0, 3) : -1;
    if (k >= 0) {
        // X_FM = T(t) C_b R_axis(q) C_a with R_axis(q) = A Rz(q) A^T, A taking z to
        // the axis; Simbody's Pin turns about z, so the constant parts move into
        // the two frames: X_PF' = X_PF T(t) C_b A,  X_BM' = X_BM C_a^T A.
        const SimTK::Rotation A(p.axes[k], SimTK::ZAxis);
        const SimTK::Transform X_PFpin =
            p.X_PF * SimTK::Transform(constantRotations(p, 0, k), constantTranslation(p)) * SimTK::Transform(A);
        const SimTK::Transform X_BMpin = p.X_BM * SimTK::Transform(~constantRotations(p, k + 1, 3) * A);
        return {SimTK::MobilizedBody::Pin(parent, X_PFpin, body, X_BMpin), "Pin"};
    }
    const int t = p.specialize ? soleIdentityAxis(p, 3, 6) : -1;
    if (t >= 0) {
        // As for the pin, with Simbody's Slider translating along x:
        // X_FM = T(t0 + q a) C with C the constant rotations, so
        // X_PF' = X_PF T(t0) A and X_BM' = X_BM C^T A, A taking x to a.
        const SimTK::Rotation A(p.axes[t], SimTK::XAxis);
        const SimTK::Transform X_PFslide = p.X_PF * SimTK::Transform(A, constantTranslation(p));
        const SimTK::Transform X_BMslide = p.X_BM * SimTK::Transform(~constantRotations(p, 0, 3) * A);
        return {SimTK::MobilizedBody::Slider(parent, X_PFslide, body, X_BMslide), "Slider"};
    }
    SimTK::Rotation C;
    std::array<int, 6> mobility;
    if (p.specialize && bushingFrame(p, C, mobility)) {
        AddedMobilizer added{
            SimTK::MobilizedBody::Bushing(parent, p.X_PF * SimTK::Transform(C), body, p.X_BM * SimTK::Transform(C)),
            "Bushing"};
        added.mobility = mobility;
        return added;
    }
    if (p.specialize && planarFrame(p, C)) {
        // X_FM = C Planar C^T C_t, so X_BM' = X_BM C_t^T C (C_t = identity exactly when both are 0).
        return {SimTK::MobilizedBody::Planar(parent, p.X_PF * SimTK::Transform(C), body,
                                             p.X_BM * SimTK::Transform(~constantRotations(p, 1, 3) * C)),
                "Planar"};
    }
    if (p.specialize && gimbalFrame(p, C)) {
        return {SimTK::MobilizedBody::Gimbal(parent, p.X_PF * SimTK::Transform(C, constantTranslation(p)), body,
                                             p.X_BM * SimTK::Transform(C)),
                "Gimbal"};
    }
    if (p.specialize && p.numCoordinates == 1) {
        JointKinematics motion;
        for (int i = 0; i < 6; ++i) {
            motion.functions[i] = p.functions[i];
            motion.axes[i] = p.axes[i];
            motion.usesArgument[i] = p.argument[i] == 0;
        }
        auto* custom = new SpatialFunctionMobilizer(parent.updMatterSubsystem(), std::move(motion));
        return {SimTK::MobilizedBody::Custom(parent, custom, p.X_PF, body, p.X_BM), "SpatialFunction", custom};
    }
    // Simbody 3.7's FunctionBased leaves constant rotations out of its hinge
    // matrix H: with a constant non-zero rotation before a varying one, its
    // angular velocity uses the unturned axis and disagrees with its own X_FM
    // (tests/engine/mobilizer_test.cpp shows it). Leading constant rotations C
    // are therefore moved into F: X_FM = T(p) C0 R' = C0 T(C0^T p) R', so F' = F C0
    // and the translation axes turn by C0^T. Trailing constants do not enter H; one
    // between varying rotations is refused.
    int lead = 0;
    SimTK::Rotation C0;
    while (lead < 3 && p.argument[lead] < 0) C0 = C0 * SimTK::Rotation(p.functions[lead]->value(0.0), p.axes[lead]), ++lead;
    int lastVarying = lead;
    for (int k = lead; k < 3; ++k)
        if (p.argument[k] >= 0) lastVarying = k;
    for (int k = lead; k < lastVarying; ++k)
        if (p.argument[k] < 0 && p.functions[k]->value(0.0) != 0.0)
            throw std::invalid_argument("a constant non-zero rotation between varying rotations is not supported "
                                        "for joints of several coordinates; fold it into the joint frames");
    std::vector<const SimTK::Function*> functions;
    std::vector<std::vector<int>> coordIndices;
    std::vector<SimTK::Vec3> axes;
    for (int i = 0; i < 6; ++i) {
        const bool constant = p.argument[i] < 0;
        const bool folded = i < lead;
        functions.push_back(new FunctionAdapter(folded ? std::shared_ptr<const ScalarFunction>(makeConstant(0.0))
                                                       : p.functions[i],
                                                constant ? 0 : 1));
        coordIndices.push_back(constant ? std::vector<int>{} : std::vector<int>{p.argument[i]});
        axes.push_back(i >= 3 ? ~C0 * SimTK::Vec3(p.axes[i]) : SimTK::Vec3(p.axes[i]));
    }
    return {SimTK::MobilizedBody::FunctionBased(parent, p.X_PF * SimTK::Transform(C0), body, p.X_BM, p.numCoordinates,
                                                functions, coordIndices, axes),
            "FunctionBased"};
}

}  // namespace sinew
