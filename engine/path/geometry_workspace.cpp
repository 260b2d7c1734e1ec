#include "path/geometry_workspace.h"

#include <algorithm>
#include <cmath>

#include "path/path_points.h"
#include "spec/argument_check.h"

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
    // Scratch of one path evaluation, reused (no allocation once warm).
    std::vector<ActivePoint> points;
    std::vector<Vec3> g;
    std::vector<double> dLdq;
    WrapScratch wraps;
    // Per body: the coordinates whose own mobilizer moves it (its own or an
    // ancestor's), and the followers that do; for the station Jacobians.
    std::vector<std::vector<int>> bodyCoordinates, bodyFollowers;
    // The skeleton's dependsOn and followersMoving (IndexSets) unpacked for the
    // moment-arm loop, which asks them once per (point, spanned coordinate):
    // movedBy[b * nc + c] is 1 when coordinate c's own mobilizer moves body b,
    // and followersMoving[b] lists in increasing order the followers that do
    // (the order of the sums, hence every bit of the moment arms, as before).
    std::vector<unsigned char> movedBy;
    std::vector<std::vector<int>> followersMoving;
    // Per marker (ModelSpec::markers): where it is fixed and what moves it,
    // resolved once so that markerJacobians does no lookups.
    struct MarkerPlacement {
        SimTK::MobilizedBodyIndex body;
        int drivenFrame = -1;
        Vec3 p_S;  // in the segment's frame
        bool known = true;  // its segment is in the model
    };
    std::vector<MarkerPlacement> markers;
    // Each body's mobilized body, looked up once (the handle lookup checks its
    // index on every call).
    std::vector<const SimTK::MobilizedBody*> mobods;
    // No FunctionBased mobilizer: setPose realizes the position kinematics alone (update()).
    bool kinematicsOnly = true;
    size_t numMuscles;  // for the index checks, without a division per call
    uint64_t parameterVersion = 0;  // the model's, when the pose was last realized

    Impl(const Model& mdl)
        : model(mdl), m(mdl.impl()), state(mdl.impl().defaultState), numMuscles(mdl.impl().paths.size()) {
        pose = mdl.defaultPose();
        const int nb = m.matter.getNumBodies();
        screw.assign(m.coordinates.size() * 6, 0.0);
        followerScrew.assign(m.followers.size() * 6, 0.0);
        R_GB.resize(nb);
        p_GB.resize(nb);
        for (int b = 0; b < nb; ++b) mobods.push_back(&m.matter.getMobilizedBody(SimTK::MobilizedBodyIndex(b)));
        for (const auto& [joint, kind] : m.mobilizerKind) kinematicsOnly = kinematicsOnly && kind.find("FunctionBased") == std::string::npos;
        driven.resize(m.drivenFrames.size());
        dLdq.assign(m.coordinates.size(), 0.0);
        bodyCoordinates.resize(nb);
        bodyFollowers.resize(nb);
        for (int b = 1; b < nb; ++b)
            for (SimTK::MobilizedBodyIndex a(b); a != SimTK::GroundIndex;
                 a = m.matter.getMobilizedBody(a).getParentMobilizedBody().getMobilizedBodyIndex()) {
                for (size_t c = 0; c < m.coordinates.size(); ++c)
                    if (m.coordinateBody[c] == a) bodyCoordinates[b].push_back(static_cast<int>(c));
                for (size_t f = 0; f < m.followers.size(); ++f)
                    if (m.followers[f].body == a) bodyFollowers[b].push_back(static_cast<int>(f));
            }
        const size_t nc = m.coordinates.size();
        movedBy.assign(static_cast<size_t>(nb) * nc, 0);
        followersMoving.resize(nb);
        for (int b = 0; b < nb && b < static_cast<int>(m.dependsOn.size()); ++b) {
            for (int c : m.dependsOn[b]) movedBy[b * nc + c] = 1;
            for (int f : m.followersMoving[b]) followersMoving[b].push_back(f);
        }
        for (const MarkerSpec& mk : m.spec.markers) {
            MarkerPlacement mp;
            if (mk.segment == "ground") {
                mp.body = SimTK::GroundIndex;
            } else {
                // A marker on an unknown segment (validation's to refuse) is
                // refused when asked for, not here: the rest of the workspace works.
                const auto it = m.segments.find(mk.segment);
                if (it == m.segments.end()) {
                    mp.known = false;
                } else {
                    mp.body = it->second.body;
                    mp.drivenFrame = it->second.drivenFrame;
                }
            }
            mp.p_S = Vec3(mk.location[0], mk.location[1], mk.location[2]);
            markers.push_back(mp);
        }
        update();
    }

    // Position in ground of a marker at the realized pose, and (with J) its
    // Jacobian rows: dp/dq_c = v_c + w_c x p for each screw that moves the
    // body, plus a driven frame's own motion along its coordinate (as
    // stationJacobian). J points at the marker's 3 rows of nc values, zeroed.
    Vec3 markerPoint(int marker, double* J) const {
        const MarkerPlacement& mp = markers[marker];
        if (!mp.known)
            throw std::invalid_argument("marker '" + m.spec.markers[marker].name + "': no segment '" +
                                        m.spec.markers[marker].segment + "' in the model");
        Mat33 R = R_GB[mp.body];
        Vec3 p_GS = p_GB[mp.body];
        const DrivenPose* dp = nullptr;
        if (mp.drivenFrame >= 0) {
            dp = &driven[mp.drivenFrame];
            p_GS = p_GS + R * dp->b;
            R = R * dp->A;
        }
        const Vec3 p = p_GS + R * mp.p_S;
        if (!J) return p;
        const size_t nc = m.coordinates.size();
        const auto addScrew = [&](const double* S, int c) {
            J[c] += S[3] + S[1] * p[2] - S[2] * p[1];
            J[nc + c] += S[4] + S[2] * p[0] - S[0] * p[2];
            J[2 * nc + c] += S[5] + S[0] * p[1] - S[1] * p[0];
        };
        for (int c : bodyCoordinates[mp.body]) addScrew(&screw[c * 6], c);
        for (int f : bodyFollowers[mp.body]) addScrew(&followerScrew[f * 6], m.followers[f].coordinate);
        if (dp) {
            const Vec3 d = R_GB[mp.body] * (dp->dA * mp.p_S + dp->db);
            const int c = m.drivenFrames[mp.drivenFrame].coordinate;
            for (int i = 0; i < 3; ++i) J[i * nc + c] += d[i];
        }
        return p;
    }

    // A parameter changed in place since the pose was realized (joint_function_parameters.h).
    void refresh() {
        if (m.parameterVersion != parameterVersion) update();  // a load, not a call
    }

    void update() {
        parameterVersion = m.parameterVersion;
        m.setCoordinateValues(state, pose);
        // Only the position kinematics (body poses and hinge columns H): the
        // rest of Stage::Position (constraint errors, the force subsystems'
        // position stage, the system's bookkeeping) is a quarter of the
        // realization on delp1990 and geometry needs none of it; updState()
        // and getState() complete the stage for callers of the state. Not with
        // a FunctionBased mobilizer: Simbody 3.7 keeps its H in a cache entry
        // that only its Stage::Position hook marks stale (MobilizedBodyImpl.h,
        // FunctionBasedImpl::realizePosition), so kinematics alone would reuse
        // the previous pose's H: then the matter subsystem's whole Position
        // stage (its hooks and constraints too), still not the force
        // subsystems' nor the system's (a later System::realize skips a
        // subsystem already at the stage).
        if (kinematicsOnly)
            m.matter.realizePositionKinematics(state);
        else
        {
            const SimTK::Subsystem::Guts& matter = m.matter.getSubsystemGuts();
            matter.realizeSubsystemTime(state);  // a no-op when already at Time
            matter.realizeSubsystemPosition(state);
        }
        const int nb = m.matter.getNumBodies();
        for (int b = 0; b < nb; ++b) {
            const SimTK::Transform& X = mobods[b]->getBodyTransform(state);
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
        const SimTK::SpatialVec H = mobods[b]->getHCol(state, SimTK::MobilizerUIndex(mobility));
        const Vec3 v0 = H[1] - H[0] % p_GB[b];
        for (int k = 0; k < 3; ++k) {
            S[k] = H[0][k];
            S[3 + k] = v0[k];
        }
    }

    void evaluatePoints(int muscle) {
        checkArgumentIndex("muscle", muscle, numMuscles);
        collectActivePoints(m.paths[muscle], PoseView{pose.data(), R_GB.data(), p_GB.data(), driven.data()}, points,
                            wraps);
    }

    // The segment's host body and the pose of its frame in ground.
    SimTK::MobilizedBodyIndex segmentFrame(const std::string& segment, Mat33& R, Vec3& p, int& drivenFrame) const {
        drivenFrame = -1;
        if (segment == "ground") {
            R = Mat33(1);
            p = Vec3(0);
            return SimTK::GroundIndex;
        }
        const auto it = m.segments.find(segment);
        if (it == m.segments.end()) throw std::invalid_argument("no segment '" + segment + "' in the model");
        const SegmentPlacement& sp = it->second;
        R = R_GB[sp.body];
        p = p_GB[sp.body];
        if (sp.drivenFrame >= 0) {
            const DrivenPose& dp = driven[sp.drivenFrame];
            p = p + R * dp.b;
            R = R * dp.A;
            drivenFrame = sp.drivenFrame;
        }
        return sp.body;
    }
};
GeometryWorkspace::GeometryWorkspace(const Model& model) : impl_(std::make_unique<Impl>(model)) {}
GeometryWorkspace::~GeometryWorkspace() = default;

void GeometryWorkspace::setPose(const std::vector<double>& pose) { setPose(pose.data(), pose.size()); }

void GeometryWorkspace::setPose(const double* pose, size_t size) {
    checkArgumentSize("pose", size, impl_->m.coordinates.size(), "one per independent coordinate");
    std::copy(pose, pose + size, impl_->pose.begin());
    impl_->update();
}

// setPose realizes only the position kinematics: the state is realized to
// Stage::Position (the cache, which Simbody realizes through a const State)
// when it is asked for.
SimTK::State& GeometryWorkspace::updState() {
    if (impl_->state.getSystemStage() < SimTK::Stage::Position) impl_->m.system.realize(impl_->state, SimTK::Stage::Position);
    return impl_->state;
}
const SimTK::State& GeometryWorkspace::getState() const {
    if (impl_->state.getSystemStage() < SimTK::Stage::Position) impl_->m.system.realize(impl_->state, SimTK::Stage::Position);
    return impl_->state;
}

const std::vector<double>& GeometryWorkspace::pose() const { return impl_->pose; }
const Model& GeometryWorkspace::model() const { return impl_->model; }

double GeometryWorkspace::length(int muscle) {
    impl_->refresh();
    impl_->evaluatePoints(muscle);
    return pathLength(impl_->points);
}

double GeometryWorkspace::lengthAndMomentArms(int muscle, std::vector<double>& momentArms) {
    momentArms.resize(impl_->m.coordinates.size());
    return lengthAndMomentArms(muscle, momentArms.data());
}

double GeometryWorkspace::lengthAndMomentArms(int muscle, double* momentArms, size_t size) {
    checkArgumentSize("moment arms", size, impl_->m.coordinates.size(), "one per independent coordinate");
    return lengthAndMomentArms(muscle, momentArms);
}

double GeometryWorkspace::lengthAndMomentArms(int muscle, double* momentArms) {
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
    const bool anyFollowers = !w.m.followers.empty();  // most models have none: skip the walk
    for (size_t i = 0; i < pts.size(); ++i) {
        const Vec3& g = w.g[i];
        const ActivePoint& p = pts[i];
        const Vec3 moment = p.p_G % g;
        const unsigned char* moved = &w.movedBy[static_cast<size_t>(p.body) * nc];
        for (int c : spanned) {
            if (!moved[c]) continue;
            const double* S = &w.screw[c * 6];
            w.dLdq[c] += moment[0] * S[0] + moment[1] * S[1] + moment[2] * S[2] + g[0] * S[3] + g[1] * S[4] +
                         g[2] * S[5];
        }
        if (anyFollowers) {
            for (const int i : w.followersMoving[p.body]) {
                const double* S = &w.followerScrew[i * 6];
                w.dLdq[w.m.followers[i].coordinate] += moment[0] * S[0] + moment[1] * S[1] + moment[2] * S[2] +
                                                       g[0] * S[3] + g[1] * S[4] + g[2] * S[5];
            }
        }
        if (p.coordinate >= 0) w.dLdq[p.coordinate] += SimTK::dot(g, p.ds_G);
    }
    for (int c : spanned) momentArms[c] = -w.dLdq[c];
    return L;
}

std::vector<std::array<double, 3>> GeometryWorkspace::activePointsInGround(int muscle,
                                                                          std::vector<int>* pathIndices) {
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
                                    std::array<double, 3>& p) {
    impl_->refresh();
    Mat33 Rg;
    Vec3 pg;
    int drivenFrame;
    impl_->segmentFrame(segment, Rg, pg, drivenFrame);
    for (int i = 0; i < 3; ++i) {
        p[i] = pg[i];
        for (int j = 0; j < 3; ++j) R[i * 3 + j] = Rg(i, j);
    }
}

void GeometryWorkspace::stationJacobian(const std::string& segment, const std::array<double, 3>& station,
                                        std::array<double, 3>& p_G, double* J, size_t size) {
    impl_->refresh();
    const Impl& w = *impl_;
    const size_t nc = w.m.coordinates.size();
    checkArgumentSize("station Jacobian", size, 3 * nc, "3 x the number of independent coordinates");
    Mat33 R_GS;
    Vec3 p_GS;
    int drivenFrame;
    const SimTK::MobilizedBodyIndex body = w.segmentFrame(segment, R_GS, p_GS, drivenFrame);
    const Vec3 p_S(station[0], station[1], station[2]);
    const Vec3 p = p_GS + R_GS * p_S;
    for (int i = 0; i < 3; ++i) p_G[i] = p[i];
    std::fill(J, J + 3 * nc, 0.0);
    // dp/dq_c = v_c + w_c x p for each screw that moves the body (its
    // coordinates' own mobilizers and its followers', whose H already holds
    // the coupling's derivative), plus the driven frame's own motion
    // R_GH (dA p_S + db) along its coordinate.
    const auto addScrew = [&](const double* S, int c) {
        const Vec3 w_c(S[0], S[1], S[2]), v_c(S[3], S[4], S[5]);
        const Vec3 d = v_c + w_c % p;
        for (int i = 0; i < 3; ++i) J[i * nc + c] += d[i];
    };
    for (int c : w.bodyCoordinates[body]) addScrew(&w.screw[c * 6], c);
    for (int f : w.bodyFollowers[body]) addScrew(&w.followerScrew[f * 6], w.m.followers[f].coordinate);
    if (drivenFrame >= 0) {
        const DrivenPose& dp = w.driven[drivenFrame];
        const Vec3 d = w.R_GB[body] * (dp.dA * p_S + dp.db);
        const int c = w.m.drivenFrames[drivenFrame].coordinate;
        for (int i = 0; i < 3; ++i) J[i * nc + c] += d[i];
    }
}

int GeometryWorkspace::findLandmark(const std::string& name) const {
    const auto& landmarks = impl_->m.spec.landmarks;
    for (size_t i = 0; i < landmarks.size(); ++i)
        if (landmarks[i].name == name) return static_cast<int>(i);
    return -1;
}

void GeometryWorkspace::landmarkJacobian(const std::string& name, std::array<double, 3>& p_G, double* J,
                                         size_t size) {
    const int i = findLandmark(name);
    if (i < 0) throw std::invalid_argument("no landmark '" + name + "' in the model");
    const LandmarkSpec& l = impl_->m.spec.landmarks[i];
    stationJacobian(l.segment, {l.location[0], l.location[1], l.location[2]}, p_G, J, size);
}

size_t GeometryWorkspace::numMarkers() const { return impl_->markers.size(); }

int GeometryWorkspace::findMarker(const std::string& name) const {
    const auto& markers = impl_->m.spec.markers;
    for (size_t i = 0; i < markers.size(); ++i)
        if (markers[i].name == name) return static_cast<int>(i);
    return -1;
}

void GeometryWorkspace::markerPositions(const int* markers, size_t count, double* p_G) {
    Impl& w = *impl_;
    w.refresh();
    for (size_t k = 0; k < count; ++k) {
        checkArgumentIndex("marker", markers[k], w.markers.size());
        const Vec3 p = w.markerPoint(markers[k], nullptr);
        for (int i = 0; i < 3; ++i) p_G[3 * k + i] = p[i];
    }
}

void GeometryWorkspace::markerJacobians(const int* markers, size_t count, double* p_G, double* J) {
    Impl& w = *impl_;
    w.refresh();
    const size_t nc = w.m.coordinates.size();
    std::fill(J, J + 3 * count * nc, 0.0);
    for (size_t k = 0; k < count; ++k) {
        checkArgumentIndex("marker", markers[k], w.markers.size());
        const Vec3 p = w.markerPoint(markers[k], J + 3 * k * nc);
        for (int i = 0; i < 3; ++i) p_G[3 * k + i] = p[i];
    }
}

std::vector<int> GeometryWorkspace::markerCoordinates(int marker) const {
    const Impl& w = *impl_;
    checkArgumentIndex("marker", marker, w.markers.size());
    const Impl::MarkerPlacement& mp = w.markers[marker];
    std::vector<int> out = w.bodyCoordinates[mp.body];
    for (int f : w.bodyFollowers[mp.body]) out.push_back(w.m.followers[f].coordinate);
    if (mp.drivenFrame >= 0) out.push_back(w.m.drivenFrames[mp.drivenFrame].coordinate);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

}  // namespace sinew
