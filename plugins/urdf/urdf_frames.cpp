#include "urdf_frames.h"

#include <cmath>

namespace sinew::urdf {

Mat3 rotationFromQuaternion(double x, double y, double z, double w) {
    // Normalized first: urdfdom builds it from rpy, so it is unit to rounding.
    const double n = std::sqrt(x * x + y * y + z * z + w * w);
    x /= n, y /= n, z /= n, w /= n;
    return {{{1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)},
             {2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)},
             {2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)}}};
}

Vec3d bodyFixedXYZ(const Mat3& R) {
    // Rx(a) Ry(b) Rz(c) = [[cb cc, -cb sc, sb], [., ., -sa cb], [., ., ca cb]].
    // Near b = +-90 deg (cb -> 0, e.g. rpy written with 1.57079632679) a is
    // ill-conditioned, so c is not read from R but from what remains after a
    // and b, Rz(c) = Ry(b)^T Rx(a)^T R: an error in a is then absorbed by c,
    // and the product reproduces R to rounding.
    const double b = std::atan2(R[0][2], std::hypot(R[0][0], R[0][1]));
    const double a = std::atan2(-R[1][2], R[2][2]);
    const double ca = std::cos(a), sa = std::sin(a), cb = std::cos(b), sb = std::sin(b);
    const double m10 = ca * R[1][0] + sa * R[2][0], m20 = -sa * R[1][0] + ca * R[2][0];
    return {a, b, std::atan2(m10, cb * R[0][0] - sb * m20)};
}

std::array<double, 6> rotateInertia(const Mat3& R, const std::array<double, 6>& I) {
    const double M[3][3] = {{I[0], I[3], I[4]}, {I[3], I[1], I[5]}, {I[4], I[5], I[2]}};
    double out[3][3] = {};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k)
                for (int l = 0; l < 3; ++l) out[i][j] += R[i][k] * M[k][l] * R[j][l];
    return {out[0][0], out[1][1], out[2][2], out[0][1], out[0][2], out[1][2]};
}

std::array<Vec3d, 3> frameAlong(const Vec3d& axis) {
    const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const Vec3d a{axis[0] / n, axis[1] / n, axis[2] / n};
    // The coordinate axis least aligned with a, made orthogonal to it.
    int k = 0;
    for (int i = 1; i < 3; ++i)
        if (std::abs(a[i]) < std::abs(a[k])) k = i;
    Vec3d e{0, 0, 0};
    e[k] = 1;
    const double d = a[k];
    Vec3d b{e[0] - d * a[0], e[1] - d * a[1], e[2] - d * a[2]};
    const double nb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]);
    for (double& x : b) x /= nb;
    const Vec3d c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return {a, b, c};
}

}  // namespace sinew::urdf
