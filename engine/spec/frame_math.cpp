#include "spec/frame_math.h"

#include <cmath>

namespace sinew {

Mat3 multiply(const Mat3& a, const Mat3& b) {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[k][j];
    return r;
}

Mat3 transpose(const Mat3& a) {
    Mat3 r{};
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) r[i][j] = a[j][i];
    return r;
}

Vec3d times(const Mat3& a, const Vec3d& v) {
    Vec3d r{0, 0, 0};
    for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) r[i] += a[i][k] * v[k];
    return r;
}

// Rodrigues' formula; `axis` need not be unit length.
Mat3 axisRotation(const Vec3d& axis, double angle) {
    const double n = std::sqrt(axis[0] * axis[0] + axis[1] * axis[1] + axis[2] * axis[2]);
    const double x = axis[0] / n, y = axis[1] / n, z = axis[2] / n;
    const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
    return {{{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
             {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
             {t * x * z - s * y, t * y * z + s * x, t * z * z + c}}};
}

// The model's frame orientation: body-fixed X-Y-Z, R = Rx(o0) Ry(o1) Rz(o2) (model_spec.h).
Mat3 frameRotation(const Vec3d& o) {
    return multiply(multiply(axisRotation({1, 0, 0}, o[0]), axisRotation({0, 1, 0}, o[1])),
                    axisRotation({0, 0, 1}, o[2]));
}

// Inverse of frameRotation. With R = Rx(a) Ry(b) Rz(c): R02 = sin b, R12 = -sin a cos b,
// R22 = cos a cos b, R01 = -cos b sin c, R00 = cos b cos c.
Vec3d frameOrientation(const Mat3& r) {
    const double cb = std::sqrt(r[0][0] * r[0][0] + r[0][1] * r[0][1]);
    Vec3d o;
    o[1] = std::atan2(r[0][2], cb);
    if (cb > 1e-12) {
        o[0] = std::atan2(-r[1][2], r[2][2]);
        o[2] = std::atan2(-r[0][1], r[0][0]);
    } else {  // gimbal lock: only a + c (or a - c) is defined; put it all in a
        o[0] = std::atan2(r[2][1], r[1][1]);
        o[2] = 0;
    }
    for (double& v : o)
        if (v == 0) v = 0.0;  // no "-0" in saved files
    return o;
}

}  // namespace sinew
