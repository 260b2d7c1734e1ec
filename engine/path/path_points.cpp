#include "path/path_points.h"

#include <algorithm>

namespace sinew {

DrivenPose calcDrivenPose(const DrivenFrame& df, double q) {
    SimTK::Transform X_FM;
    SimTK::Mat33 dR;
    SimTK::Vec3 dt;
    df.motion.transformAndDerivative(q, X_FM, dR, dt);
    // s_H = R_HF (R_FM (R_MS p + p_MS) + t) + p_HF, with X_MS = X_SM^-1.
    const SimTK::Transform X_MS = ~df.X_SM;
    const SimTK::Mat33 R_HF = df.X_HF.R().asMat33();
    const SimTK::Mat33 R_MS = X_MS.R().asMat33();
    DrivenPose dp;
    dp.A = R_HF * X_FM.R().asMat33() * R_MS;
    dp.b = R_HF * (X_FM.R() * X_MS.p() + X_FM.p()) + df.X_HF.p();
    dp.dA = R_HF * dR * R_MS;
    dp.db = R_HF * (dR * X_MS.p() + dt);
    return dp;
}

void collectActivePoints(const MusculotendonPath& path, const PoseView& v, std::vector<ActivePoint>& out) {
    out.clear();
    for (const CompiledPathPoint& cp : path.points) {
        if (cp.activeCoordinate >= 0) {
            const double q = v.q[cp.activeCoordinate];
            if (q < cp.activeMin || q > cp.activeMax) continue;
        }
        SimTK::Vec3 s = cp.station, ds(0);
        if (cp.kind == CompiledPathPoint::Kind::Moving) {
            // OpenSim's MovingPathPoint clamps the coordinate to its range first.
            const double q = v.q[cp.locationCoordinate];
            const double qc = std::min(std::max(q, cp.clampMin), cp.clampMax);
            const bool inside = q >= cp.clampMin && q <= cp.clampMax;
            for (int k = 0; k < 3; ++k) {
                s[k] = cp.moving[k]->value(qc);
                ds[k] = inside ? cp.moving[k]->derivative(qc, 1) : 0.0;
            }
        } else if (cp.kind == CompiledPathPoint::Kind::Driven) {
            const DrivenPose& dp = v.driven[cp.drivenFrame];
            s = dp.A * cp.station + dp.b;
            ds = dp.dA * cp.station + dp.db;
        }
        const int b = cp.body;
        ActivePoint p;
        p.body = b;
        p.station = s;
        p.p_G = v.p_GB[b] + v.R_GB[b] * s;
        p.ds_G = cp.kind == CompiledPathPoint::Kind::Fixed ? SimTK::Vec3(0) : v.R_GB[b] * ds;
        p.coordinate = cp.locationCoordinate;
        out.push_back(p);
    }
}

double pathLengthAndDirections(const std::vector<ActivePoint>& pts, std::vector<SimTK::Vec3>& g) {
    const size_t n = pts.size();
    g.resize(n);
    double L = 0.0;
    SimTK::Vec3 ePrev(0);
    for (size_t i = 0; i < n; ++i) {
        SimTK::Vec3 e(0);
        if (i + 1 < n) {
            const SimTK::Vec3 d = pts[i + 1].p_G - pts[i].p_G;
            const double len = d.norm();
            L += len;
            if (len > 0) e = d / len;
        }
        g[i] = ePrev - e;
        ePrev = e;
    }
    return L;
}

}  // namespace sinew
