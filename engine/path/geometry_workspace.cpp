#include "path/geometry_workspace.h"

#include <algorithm>
#include <cmath>

#include "path/path_points.h"

namespace sinew {

using SimTK::Mat33;
using SimTK::Vec3;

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
    // The same for each follower (model_impl.h), which moves with its
    // coordinate at unit rate: the chain rule, with the coupling's derivative
    // already inside the follower's H.
    std::vector<double> followerScrew;
    std::vector<Mat33> R_GB;
    std::vector<Vec3> p_GB;
    std::vector<DrivenPose> driven;
    mutable std::vector<ActivePoint> points;
    mutable std::vector<Vec3> g;
    mutable std::vector<double> dLdq;
    uint64_t parameterVersion = 0;  // the model's, when the pose was last realized

    Impl(const Model& mdl) : model(mdl), m(mdl.impl()), state(mdl.impl().defaultState) {
        pose = mdl.defaultPose();
        const int nb = m.matter.getNumBodies();
        screw.assign(m.coordinates.size() * 6, 0.0);
        followerScrew.assign(m.followers.size() * 6, 0.0);
        R_GB.resize(nb);
        p_GB.resize(nb);
        driven.resize(m.drivenFrames.size());
        dLdq.assign(m.coordinates.size(), 0.0);
        update();
    }

    // A parameter changed in place since the pose was realized (joint_function_parameters.h).
    void refresh() {
        if (model.parameterVersion() != parameterVersion) update();
    }

    void update() {
        parameterVersion = model.parameterVersion();
        m.setCoordinateValues(state, pose);
        m.system.realize(state, SimTK::Stage::Position);
        const int nb = m.matter.getNumBodies();
        for (int b = 0; b < nb; ++b) {
            const SimTK::Transform& X = m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b)).getBodyTransform(state);
            R_GB[b] = X.R().asMat33();
            p_GB[b] = X.p();
        }
        for (size_t c = 0; c < m.coordinates.size(); ++c)
            storeHingeColumn(&screw[c * 6], m.coordinateBody[c], m.coordinateMobility[c]);
        for (size_t f = 0; f < m.followers.size(); ++f) storeHingeColumn(&followerScrew[f * 6], m.followers[f].body, 0);
        for (size_t f = 0; f < driven.size(); ++f)
            driven[f] = calcDrivenPose(m.drivenFrames[f], pose[m.drivenFrames[f].coordinate]);
    }

    void storeHingeColumn(double* S, SimTK::MobilizedBodyIndex b, int mobility) {
        // H_PB_G: velocity of B in its parent, at B's origin, expressed in ground.
        const SimTK::SpatialVec H = m.matter.getMobilizedBody(b).getHCol(state, SimTK::MobilizerUIndex(mobility));
        const Vec3 v0 = H[1] - H[0] % p_GB[b];
        for (int k = 0; k < 3; ++k) {
            S[k] = H[0][k];
            S[3 + k] = v0[k];
        }
    }

    void evaluatePoints(int muscle) const {
        collectActivePoints(m.paths[muscle], PoseView{pose.data(), R_GB.data(), p_GB.data(), driven.data()}, points);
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
    impl_->refresh();
    impl_->evaluatePoints(muscle);
    return pathLength(impl_->points);
}

double GeometryWorkspace::lengthAndMomentArms(int muscle, double* momentArms) const {
    Impl& w = *impl_;
    w.refresh();
    w.evaluatePoints(muscle);
    const auto& pts = w.points;
    const int nc = static_cast<int>(w.m.coordinates.size());
    const std::vector<int>& spanned = w.m.spanned[muscle];
    std::fill(momentArms, momentArms + nc, 0.0);
    for (int c : spanned) w.dLdq[c] = 0.0;
    for (const auto& fm : w.m.followers) w.dLdq[fm.coordinate] = 0.0;

    // dL/dq_c = sum_i g_i . dp_i/dq_c (g_i from pathLengthAndDirections). With
    // dp/dq_c = v_c + w_c x p for a point moved by c: g . dp/dq_c = g.v_c + (p x g).w_c;
    // plus g . ds/dq_c for a point whose own location depends on c.
    const double L = pathLengthAndDirections(pts, w.g);
    for (size_t i = 0; i < pts.size(); ++i) {
        const Vec3& g = w.g[i];
        const ActivePoint& p = pts[i];
        const Vec3 moment = p.p_G % g;
        const IndexSet& depends = w.m.dependsOn[p.body];
        for (int c : spanned) {
            if (!depends.contains(c)) continue;
            const double* S = &w.screw[c * 6];
            w.dLdq[c] += moment[0] * S[0] + moment[1] * S[1] + moment[2] * S[2] + g[0] * S[3] + g[1] * S[4] +
                         g[2] * S[5];
        }
        for (const int i : w.m.followersMoving[p.body]) {
            const double* S = &w.followerScrew[i * 6];
            w.dLdq[w.m.followers[i].coordinate] += moment[0] * S[0] + moment[1] * S[1] + moment[2] * S[2] +
                                                   g[0] * S[3] + g[1] * S[4] + g[2] * S[5];
        }
        if (p.coordinate >= 0) w.dLdq[p.coordinate] += SimTK::dot(g, p.ds_G);
    }
    for (int c : spanned) momentArms[c] = -w.dLdq[c];
    return L;
}

std::vector<std::array<double, 3>> GeometryWorkspace::activePointsInGround(int muscle,
                                                                          std::vector<int>* pathIndices) const {
    impl_->refresh();
    impl_->evaluatePoints(muscle);
    std::vector<std::array<double, 3>> out;
    if (pathIndices) pathIndices->clear();
    for (const auto& p : impl_->points) {
        out.push_back({p.p_G[0], p.p_G[1], p.p_G[2]});
        if (pathIndices) pathIndices->push_back(p.wrap >= 0 ? -1 : p.pathIndex);
    }
    return out;
}

void GeometryWorkspace::segmentPose(const std::string& segment, std::array<double, 9>& R,
                                    std::array<double, 3>& p) const {
    impl_->refresh();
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
