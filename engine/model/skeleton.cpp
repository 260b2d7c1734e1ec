#include "model/skeleton.h"

#include <array>
#include <set>

#include "model/joint_adapters.h"
#include "model/spatial_function_mobilizer.h"
#include "spec/argument_check.h"
#include "spec/model_error.h"

namespace sinew {

SimTK::MobilizedBodyIndex Skeleton::placement(const std::string& segment) const {
    if (segment == "ground") return SimTK::GroundIndex;
    return segments.at(segment).body;
}

void Skeleton::setCoordinateValues(SimTK::State& state, const std::vector<double>& pose) const {
    checkArgumentSize("pose", pose.size(), coordinates.size(), "one per independent coordinate");
    SimTK::Vector& q = state.updQ();
    for (size_t c = 0; c < pose.size(); ++c) q[qIndex[c]] = pose[c];
    for (const auto& fm : followers) q[fm.q] = pose[fm.coordinate];
}

std::vector<double> Skeleton::defaultPose() const {
    std::vector<double> q;
    for (const auto& c : coordinates) q.push_back(c.defaultValue);
    return q;
}

namespace {

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

struct Coupling {
    std::string independent;
    std::shared_ptr<const ScalarFunction> function;
    bool identity = false;  // dependent = independent exactly
};
using Couplings = std::map<std::string, Coupling>;  // by dependent coordinate

// A joint function after folding couplings: a dependent coordinate d = g(c) is
// replaced by its independent c, and f(d) by f(g(c)) (chain rule in compose()).
// This keeps moment arms exact: r = -dL/dc includes dd/dc.
struct Resolved {
    std::string coordinate;  // independent coordinate, "" for a constant
    std::shared_ptr<const ScalarFunction> function;
    bool identity = false;
    std::shared_ptr<ScalarFunction> own;  // the axis's own function before composing, null for a constant
};

Resolved resolve(const TransformAxisSpec& a, const Couplings& couplings) {
    Resolved r;
    std::shared_ptr<ScalarFunction> f = makeFunction(a.function);
    if (a.coordinate.empty() || f->isConstant()) {
        r.function = makeConstant(f->value(0.0));
        return r;
    }
    r.own = f;
    auto it = couplings.find(a.coordinate);
    if (it == couplings.end()) {
        r.coordinate = a.coordinate;
        r.function = f;
        r.identity = isIdentity(a.function);
        return r;
    }
    r.coordinate = it->second.independent;
    r.function = compose(f, it->second.function);
    r.identity = isIdentity(a.function) && it->second.identity;
    return r;
}

// Rotation axes that are constant need an axis only to satisfy the mobilizer;
// a zero-length one would not normalize.
SimTK::UnitVec3 unitAxis(const Vec3d& a, int k) {
    const SimTK::Vec3 v = toVec3(a);
    if (v.norm() > 0) return SimTK::UnitVec3(v);
    return SimTK::UnitVec3(SimTK::CoordinateAxis(k % 3));
}

// The file gives inertia about the mass center; Simbody wants it about the body
// origin. An unphysical inertia cannot be integrated: refused for dynamics.
// Kinematic and static analyses never use inertia, so there the body becomes a
// point mass (the importers have warned, naming the line).
SimTK::Body::Rigid makeBody(const SegmentSpec& s, bool dynamics) {
    const SimTK::Vec3 com = toVec3(s.massCenter);
    const auto& I = s.inertia;
    const std::string problem = inertiaProblem(s);
    if (!problem.empty()) {
        if (dynamics)
            throw ModelError(s.where, quoted("segment", s.name),
                             "inertia is not physical: " + problem + "; forward dynamics needs a physical inertia");
        return SimTK::Body::Rigid(SimTK::MassProperties(s.mass, com, SimTK::Inertia(0).shiftFromMassCenter(com, s.mass)));
    }
    const SimTK::Inertia aboutCom(SimTK::Vec3(I[0], I[1], I[2]), SimTK::Vec3(I[3], I[4], I[5]));
    return SimTK::Body::Rigid(SimTK::MassProperties(s.mass, com, aboutCom.shiftFromMassCenter(com, s.mass)));
}

// The joints from ground outwards, in file order where the tree allows.
std::vector<const JointSpec*> jointOrder(const ModelSpec& spec) {
    std::vector<const JointSpec*> order;
    std::set<std::string> placed{"ground"};
    std::vector<bool> done(spec.joints.size(), false);
    bool progress = true;
    while (progress) {
        progress = false;
        for (size_t i = 0; i < spec.joints.size(); ++i) {
            if (done[i] || !placed.count(spec.joints[i].parent)) continue;
            done[i] = true;
            placed.insert(spec.joints[i].child);
            order.push_back(&spec.joints[i]);
            progress = true;
        }
    }
    return order;
}

// A joint's coordinates: the independent ones, and whether they all follow one
// coordinate of another joint (`driver`).
struct JointCoordinates {
    std::vector<const CoordinateSpec*> independents;
    bool coupledToOther = false;
    std::string driver;
};

JointCoordinates classifyCoordinates(const JointSpec& j, const Couplings& couplings) {
    JointCoordinates jc;
    std::set<std::string> drivers;
    bool anyDependent = false;
    for (const auto& c : j.coordinates) {
        auto it = couplings.find(c.name);
        if (it == couplings.end()) {
            jc.independents.push_back(&c);
        } else {
            anyDependent = true;
            drivers.insert(it->second.independent);
        }
    }
    std::set<std::string> own;
    for (const auto* c : jc.independents) own.insert(c->name);
    bool external = false;
    for (const auto& d : drivers) external |= !own.count(d);
    jc.coupledToOther = anyDependent && external;
    if (jc.coupledToOther && (!jc.independents.empty() || drivers.size() != 1))
        throw ModelError(j.where, quoted("joint", j.name),
                         "its coordinates follow other joints' coordinates; Sinew supports this only when "
                         "every coordinate of the joint follows one and the same coordinate");
    if (jc.coupledToOther) jc.driver = *drivers.begin();
    return jc;
}

// The steps of buildSkeleton, sharing the couplings and what the joints left
// to bind.
class SkeletonBuilder {
public:
    SkeletonBuilder(Skeleton& m, bool dynamics) : m_(m), spec_(m.spec), dynamics_(dynamics) {
        for (const auto& c : spec_.couplings) {
            std::shared_ptr<ScalarFunction> g = makeFunction(c.function);
            if (!g->isConstant()) m.couplingFunctions[c.name] = g;
            couplings_[c.dependent] = {c.independent, g, isIdentity(c.function)};
        }
        for (const auto& j : spec_.joints) parents_.insert(j.parent);
    }

    void addBodiesAndJoints() {
        for (const JointSpec* j : jointOrder(spec_)) addJoint(*j);
    }

    // Followers: bind each to its independent coordinate, and keep the two
    // equal in dynamics with q_follower - q_independent = 0 (a holonomic
    // CoordinateCoupler; the coupling function itself is in the mobilizer).
    void bindFollowers() {
        for (size_t i = 0; i < m_.followers.size(); ++i) {
            FollowerMobility& fm = m_.followers[i];
            const JointSpec* joint = nullptr;
            for (const auto& j : spec_.joints)
                if (j.name == fm.joint) joint = &j;
            fm.coordinate = independentCoordinate(*joint, followerDrivers_[i]);
            SimTK::Vector difference(3);
            difference[0] = 1.0, difference[1] = -1.0, difference[2] = 0.0;
            SimTK::Array_<SimTK::MobilizedBodyIndex> bodies{fm.body, m_.coordinateBody[fm.coordinate]};
            SimTK::Array_<SimTK::MobilizerQIndex> qs{SimTK::MobilizerQIndex(0),
                                                    SimTK::MobilizerQIndex(m_.coordinateMobility[fm.coordinate])};
            SimTK::Constraint::CoordinateCoupler(m_.matter, new SimTK::Function::Linear(difference), bodies, qs);
        }
    }

    // Driven frames: bind each to its driving independent coordinate.
    void bindDrivenFrames() {
        for (auto& f : m_.drivenFrames) {
            const JointSpec* joint = nullptr;
            for (const auto& j : spec_.joints)
                if (j.child == f.segment) joint = &j;
            f.coordinate = independentCoordinate(*joint, couplings_.at(joint->coordinates.front().name).independent);
        }
    }

    // dependsOn[b] and followersMoving[b]: the coordinates and followers whose
    // mobilizer is b's or an ancestor's (the tree is known before topology).
    void computeDependencies() {
        const int nb = m_.matter.getNumBodies();
        const int nc = static_cast<int>(m_.coordinates.size()), nf = static_cast<int>(m_.followers.size());
        m_.dependsOn.assign(nb, IndexSet(nc));
        m_.followersMoving.assign(nb, IndexSet(nf));
        for (int b = 1; b < nb; ++b) {
            for (SimTK::MobilizedBodyIndex a(b); a != SimTK::GroundIndex;
                 a = m_.matter.getMobilizedBody(a).getParentMobilizedBody().getMobilizedBodyIndex()) {
                for (int c = 0; c < nc; ++c)
                    if (m_.coordinateBody[c] == a) m_.dependsOn[b].insert(c);
                for (int f = 0; f < nf; ++f)
                    if (m_.followers[f].body == a) m_.followersMoving[b].insert(f);
            }
        }
    }

private:
    int independentCoordinate(const JointSpec& joint, const std::string& driver) const {
        auto it = m_.coordinateByName.find(driver);
        if (it == m_.coordinateByName.end())
            throw ModelError(joint.where, quoted("joint", joint.name),
                             "its coordinates follow '" + driver + "', which is not an independent coordinate");
        return it->second;
    }

    void addJoint(const JointSpec& j) {
        const JointCoordinates jc = classifyCoordinates(j, couplings_);
        std::array<Resolved, 6> axes;
        for (int k = 0; k < 6; ++k) axes[k] = resolve(j.transform[k], couplings_);
        for (int k = 0; k < 6; ++k) m_.jointFunctions[j.name][k] = axes[k].own;
        const SegmentSpec& child = *spec_.findSegment(j.child);
        if (jc.coupledToOther && child.mass == 0.0 && !parents_.count(j.child))
            addDrivenFrame(j, axes);
        else
            addMobilizedJoint(j, jc, axes, child);
    }

    // A massless leaf following another joint (the Delp 1990 patella) becomes a
    // driven frame on its parent: no Simbody body, its pose an explicit function
    // of the independent coordinate, so moment arms stay exact with one chain
    // rule and dynamics carries no extra constraint.
    void addDrivenFrame(const JointSpec& j, const std::array<Resolved, 6>& axes) {
        DrivenFrame f;
        f.segment = j.child;
        f.host = m_.placement(j.parent);
        if (j.parent != "ground" && m_.segments.at(j.parent).drivenFrame >= 0)
            throw ModelError(j.where, quoted("joint", j.name), "the parent of a driven segment cannot itself be driven");
        f.X_HF = toTransform(j.frameInParent);
        f.X_SM = toTransform(j.frameInChild);
        for (int k = 0; k < 6; ++k) {
            f.motion.functions[k] = axes[k].function;
            f.motion.usesArgument[k] = !axes[k].coordinate.empty();
            f.motion.axes[k] = unitAxis(j.transform[k].axis, k);
        }
        m_.segments[j.child] = {f.host, static_cast<int>(m_.drivenFrames.size())};
        m_.drivenFrames.push_back(std::move(f));
        m_.mobilizerKind[j.name] = "driven frame";
    }

    // A joint with its own body. One that follows another joint (a body with
    // mass or children: URDF mimic joints, a patella with mass) gets a
    // one-coordinate mobilizer whose functions already hold the coupling
    // f(g(q)), so that its q is a copy of the independent coordinate (a
    // follower, bound by bindFollowers).
    void addMobilizedJoint(const JointSpec& j, const JointCoordinates& jc, const std::array<Resolved, 6>& axes,
                           const SegmentSpec& child) {
        if (jc.coupledToOther && j.parent != "ground" && m_.segments.at(j.parent).drivenFrame >= 0)
            throw ModelError(j.where, quoted("joint", j.name),
                             "its parent '" + j.parent + "' is a driven frame (a massless leaf)");
        JointPlan plan;
        plan.name = j.name;
        plan.X_PF = toTransform(j.frameInParent);
        plan.X_BM = toTransform(j.frameInChild);
        plan.numCoordinates = jc.coupledToOther ? 1 : static_cast<int>(jc.independents.size());
        for (int k = 0; k < 6; ++k) {
            plan.functions[k] = axes[k].function;
            plan.identity[k] = axes[k].identity;
            plan.axes[k] = unitAxis(j.transform[k].axis, k);
            if (jc.coupledToOther && !axes[k].coordinate.empty()) plan.argument[k] = 0;
            for (size_t i = 0; i < jc.independents.size(); ++i)
                if (jc.independents[i]->name == axes[k].coordinate) plan.argument[k] = static_cast<int>(i);
        }
        SimTK::MobilizedBody& parent = m_.matter.updMobilizedBody(m_.placement(j.parent));
        AddedMobilizer added;
        try {
            added = addMobilizer(parent, makeBody(child, dynamics_), plan);
        } catch (const std::invalid_argument& e) {
            throw ModelError(j.where, quoted("joint", j.name), e.what());
        }
        const SimTK::MobilizedBodyIndex body = added.mobod.getMobilizedBodyIndex();
        m_.mobilizerKind[j.name] = jc.coupledToOther ? added.kind + " (follows " + jc.driver + ")" : added.kind;
        if (added.custom) m_.customMobilizers.push_back({added.custom, body});
        m_.segments[j.child] = {body, -1};
        if (jc.coupledToOther) {
            FollowerMobility fm;
            fm.body = body;
            fm.joint = j.name;
            followerDrivers_.push_back(jc.driver);
            m_.followers.push_back(fm);
        }
        for (size_t i = 0; i < jc.independents.size(); ++i) {
            const CoordinateSpec* c = jc.independents[i];
            m_.coordinateByName[c->name] = static_cast<int>(m_.coordinates.size());
            m_.coordinates.push_back(
                {c->name, c->motion, c->defaultValue, c->rangeMin, c->rangeMax, c->clamped, c->locked, j.name});
            m_.coordinateBody.push_back(body);
            m_.coordinateMobility.push_back(added.mobility[i]);
        }
    }

    Skeleton& m_;
    const ModelSpec& spec_;
    const bool dynamics_;
    Couplings couplings_;
    std::set<std::string> parents_;          // segments that are some joint's parent
    std::vector<std::string> followerDrivers_;  // per follower, its independent coordinate's name
};

// Every mobilizer used has u = dq/dt and one q per coordinate, in the order
// the joint lists them.
void mapCoordinates(Skeleton& m) {
    m.qIndex.resize(m.coordinates.size());
    m.uIndex.resize(m.coordinates.size());
    for (size_t c = 0; c < m.coordinates.size(); ++c) {
        const SimTK::MobilizedBody& mb = m.matter.getMobilizedBody(m.coordinateBody[c]);
        m.qIndex[c] = SimTK::QIndex(mb.getFirstQIndex(m.defaultState) + m.coordinateMobility[c]);
        m.uIndex[c] = SimTK::UIndex(mb.getFirstUIndex(m.defaultState) + m.coordinateMobility[c]);
    }
    for (auto& fm : m.followers) {
        const SimTK::MobilizedBody& mb = m.matter.getMobilizedBody(fm.body);
        fm.q = mb.getFirstQIndex(m.defaultState);
        fm.u = mb.getFirstUIndex(m.defaultState);
    }
}

void bindCustomMobilizers(Skeleton& m) {
    for (auto& [custom, b] : m.customMobilizers) {
        const SimTK::MobilizedBody& mb = m.matter.getMobilizedBody(b);
        custom->bindStateIndices(mb.getFirstQIndex(m.defaultState), mb.getFirstUIndex(m.defaultState));
    }
}

}  // namespace

void buildSkeleton(Skeleton& skeleton, bool dynamics) {
    SkeletonBuilder builder(skeleton, dynamics);
    builder.addBodiesAndJoints();
    builder.bindFollowers();
    builder.bindDrivenFrames();
    builder.computeDependencies();
}

void closeTopology(Skeleton& m) {
    m.system.realizeTopology();
    m.defaultState = m.system.getDefaultState();
    bindCustomMobilizers(m);
    mapCoordinates(m);
    m.setCoordinateValues(m.defaultState, m.defaultPose());
    m.system.realize(m.defaultState, SimTK::Stage::Position);
}

}  // namespace sinew
