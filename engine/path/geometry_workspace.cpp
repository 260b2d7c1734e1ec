#include "path/geometry_workspace.h"

#include <algorithm>
#include <cmath>

#include "model/model_impl.h"

namespace sinew {

namespace {
using SimTK::Mat33;
using SimTK::Vec3;

// A driven segment's frame S in its host H at the current pose, with the
// derivative along its driving coordinate: s_H = A p_S + b, ds_H/dq = dA p_S + db.
struct DrivenPose {
    Mat33 A, dA;
    Vec3 b, db;
};

// One active path point at the current pose.
struct PointState {
    int body;
    Vec3 p_G;   // location in ground
    Vec3 r_G;   // from the body origin to the point, in ground
    Vec3 ds_G;  // derivative of the point's own location along `coordinate`, in ground
    int coordinate;
};
}  // namespace

struct GeometryWorkspace::Impl {
    const Model& model;
    const Model::Impl& m;
    SimTK::State state;
    std::vector<double> pose;
    // One column of the system Jacobian per coordinate, as a screw: the angular
    // velocity w_c and the velocity v_c of the point at the ground origin per
    // unit dq_c (u = dq/dt for every mobilizer used). A point p on a body that
    // coordinate c moves then has dp/dq_c = v_c + w_c x p. This is the body
    // Jacobian without its rigid shifts, taken from each mobilizer's hinge
    // column H (MobilizedBody::getHCol), so there is no nb x nu matrix to fill.
    std::vector<double> screw;  // [c*6 + k]: k 0-2 w_c, 3-5 v_c, in ground
    std::vector<Mat33> R_GB;
    std::vector<Vec3> p_GB;
    std::vector<DrivenPose> driven;
    mutable std::vector<PointState> points;
    mutable std::vector<double> dLdq;

    Impl(const Model& mdl) : model(mdl), m(mdl.impl()), state(mdl.impl().defaultState) {
        pose = mdl.defaultPose();
        const int nb = m.matter.getNumBodies();
        screw.assign(m.coordinates.size() * 6, 0.0);
        R_GB.resize(nb);
        p_GB.resize(nb);
        driven.resize(m.drivenFrames.size());
        dLdq.assign(m.coordinates.size(), 0.0);
        update();
    }

    void update() {
        SimTK::Vector& q = state.updQ();
        for (size_t c = 0; c < pose.size(); ++c) q[m.qIndex[c]] = pose[c];
        m.system.realize(state, SimTK::Stage::Position);
        const int nb = m.matter.getNumBodies();
        for (int b = 0; b < nb; ++b) {
            const SimTK::Transform& X = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b)).getBodyTransform(state);
            R_GB[b] = X.R().asMat33();
            p_GB[b] = X.p();
        }
        for (size_t c = 0; c < m.coordinates.size(); ++c) {
            const SimTK::MobilizedBodyIndex b = m.coordinateBody[c];
            // H_PB_G: velocity of B in its parent, at B's origin, expressed in ground.
            const SimTK::SpatialVec H =
                m.matter.getMobilizedBody(b).getHCol(state, SimTK::MobilizerUIndex(m.coordinateMobility[c]));
            const Vec3 v0 = H[1] - H[0] % p_GB[b];
            for (int k = 0; k < 3; ++k) {
                screw[c * 6 + k] = H[0][k];
                screw[c * 6 + 3 + k] = v0[k];
            }
        }
        for (size_t f = 0; f < driven.size(); ++f) {
            const DrivenFrame& df = m.drivenFrames[f];
            SimTK::Transform X_FM;
            Mat33 dR;
            Vec3 dt;
            df.motion.transformAndDerivative(pose[df.coordinate], X_FM, dR, dt);
            // s_H = R_HF (R_FM (R_MS p + p_MS) + t) + p_HF, with X_MS = X_SM^-1.
            const SimTK::Transform X_MS = ~df.X_SM;
            const Mat33 R_HF = df.X_HF.R().asMat33();
            const Mat33 R_MS = X_MS.R().asMat33();
            DrivenPose& dp = driven[f];
            dp.A = R_HF * X_FM.R().asMat33() * R_MS;
            dp.b = R_HF * (X_FM.R() * X_MS.p() + X_FM.p()) + df.X_HF.p();
            dp.dA = R_HF * dR * R_MS;
            dp.db = R_HF * (dR * X_MS.p() + dt);
        }
    }

    // Fills `points` with the active points of a muscle.
    void evaluatePoints(int muscle) const {
        points.clear();
        for (const CompiledPathPoint& cp : m.paths[muscle].points) {
            if (cp.activeCoordinate >= 0) {
                const double q = pose[cp.activeCoordinate];
                if (q < cp.activeMin || q > cp.activeMax) continue;
            }
            Vec3 s = cp.station, ds(0);
            if (cp.kind == CompiledPathPoint::Kind::Moving) {
                // OpenSim's MovingPathPoint clamps the coordinate to its range first.
                const double q = pose[cp.locationCoordinate];
                const double qc = std::min(std::max(q, cp.clampMin), cp.clampMax);
                const bool inside = q >= cp.clampMin && q <= cp.clampMax;
                for (int k = 0; k < 3; ++k) {
                    s[k] = cp.moving[k]->value(qc);
                    ds[k] = inside ? cp.moving[k]->derivative(qc, 1) : 0.0;
                }
            } else if (cp.kind == CompiledPathPoint::Kind::Driven) {
                const DrivenPose& dp = driven[cp.drivenFrame];
                s = dp.A * cp.station + dp.b;
                ds = dp.dA * cp.station + dp.db;
            }
            const int b = cp.body;
            PointState ps;
            ps.body = b;
            ps.r_G = R_GB[b] * s;
            ps.p_G = p_GB[b] + ps.r_G;
            ps.ds_G = R_GB[b] * ds;
            ps.coordinate = cp.locationCoordinate;
            points.push_back(ps);
        }
    }
};

GeometryWorkspace::GeometryWorkspace(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
GeometryWorkspace::~GeometryWorkspace() = default;

void GeometryWorkspace::setPose(const std::vector<double>& pose) {
    impl_->pose = pose;
    impl_->update();
}

const std::vector<double>& GeometryWorkspace::pose() const { return impl_->pose; }
const Model& GeometryWorkspace::model() const { return impl_->model; }

double GeometryWorkspace::length(int muscle) const {
    impl_->evaluatePoints(muscle);
    const auto& pts = impl_->points;
    double L = 0.0;
    for (size_t i = 1; i < pts.size(); ++i) L += (pts[i].p_G - pts[i - 1].p_G).norm();
    return L;
}

double GeometryWorkspace::lengthAndMomentArms(int muscle, double* momentArms) const {
    Impl& w = *impl_;
    w.evaluatePoints(muscle);
    const auto& pts = w.points;
    const int nc = static_cast<int>(w.m.coordinates.size());
    const std::vector<int>& spanned = w.m.spanned[muscle];
    std::fill(momentArms, momentArms + nc, 0.0);
    for (int c : spanned) w.dLdq[c] = 0.0;

    // dL/dq_c = sum_i g_i . dp_i/dq_c with g_i = e_{i-1} - e_i, the sum of the unit
    // vectors of the two segments at point i (zero-length segments contribute 0).
    // With dp/dq_c = v_c + w_c x p: g . dp/dq_c = g.v_c + (p x g).w_c.
    const int n = static_cast<int>(pts.size());
    double L = 0.0;
    Vec3 ePrev(0);
    for (int i = 0; i < n; ++i) {
        Vec3 e(0);
        if (i + 1 < n) {
            const Vec3 d = pts[i + 1].p_G - pts[i].p_G;
            const double len = d.norm();
            L += len;
            if (len > 0) e = d / len;
        }
        const Vec3 g = ePrev - e;
        ePrev = e;
        const PointState& p = pts[i];
        const Vec3 moment = p.p_G % g;
        const uint64_t depends = w.m.dependsOn[p.body];
        for (int c : spanned) {
            if (!((depends >> c) & 1)) continue;
            const double* S = &w.screw[c * 6];
            w.dLdq[c] += moment[0] * S[0] + moment[1] * S[1] + moment[2] * S[2] + g[0] * S[3] + g[1] * S[4] +
                         g[2] * S[5];
        }
        if (p.coordinate >= 0) w.dLdq[p.coordinate] += SimTK::dot(g, p.ds_G);
    }
    for (int c : spanned) momentArms[c] = -w.dLdq[c];
    return L;
}

std::vector<std::array<double, 3>> GeometryWorkspace::activePointsInGround(int muscle) const {
    impl_->evaluatePoints(muscle);
    std::vector<std::array<double, 3>> out;
    for (const auto& p : impl_->points) out.push_back({p.p_G[0], p.p_G[1], p.p_G[2]});
    return out;
}

void GeometryWorkspace::segmentPose(const std::string& segment, std::array<double, 9>& R,
                                    std::array<double, 3>& p) const {
    const Impl& w = *impl_;
    Mat33 Rg;
    Vec3 pg;
    if (segment == "ground") {
        Rg = Mat33(1);
        pg = Vec3(0);
    } else {
        const SegmentPlacement& sp = w.m.segments.at(segment);
        Rg = w.R_GB[sp.body];
        pg = w.p_GB[sp.body];
        if (sp.drivenFrame >= 0) {
            const DrivenPose& dp = w.driven[sp.drivenFrame];
            pg = pg + Rg * dp.b;
            Rg = Rg * dp.A;
        }
    }
    for (int i = 0; i < 3; ++i) {
        p[i] = pg[i];
        for (int j = 0; j < 3; ++j) R[i * 3 + j] = Rg(i, j);
    }
}

}  // namespace sinew
