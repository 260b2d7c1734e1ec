#include "model/model.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <set>

#include "model/dynamics_elements.h"
#include "model/joint_adapters.h"
#include "model/model_impl.h"
#include "model/spatial_function_mobilizer.h"
#include "muscle/muscle_model.h"
#include "muscle/musculotendon_force.h"
#include "plugin/registry.h"
#include "spec/argument_check.h"
#include "spec/model_error.h"
#include "spec/validate.h"

namespace sinew {

double toDisplayUnits(MotionType m, double si) { return m == MotionType::Rotational ? si * (180.0 / M_PI) : si; }
double fromDisplayUnits(MotionType m, double v) { return m == MotionType::Rotational ? v * (M_PI / 180.0) : v; }
const char* displayUnit(MotionType m) { return m == MotionType::Rotational ? "deg" : "m"; }

std::string inertiaProblem(const SegmentSpec& s) {
    // A body without mass has no inertia; Simbody refuses one with an
    // "internal bug" assertion (MassProperties.h) that names no segment.
    if (s.mass == 0) {
        for (double v : s.inertia)
            if (v != 0) return "a segment without mass has no inertia (its mass is 0)";
        return "";
    }
    if (!hasPrincipalMomentsOfABody(s))
        return "its principal moments must be >= 0 and each at most the sum of the other two (triangle inequality)";
    return "";
}

bool hasPhysicalInertia(const SegmentSpec& s) { return inertiaProblem(s).empty(); }

bool hasPrincipalMomentsOfABody(const SegmentSpec& s) {
    // An inertia about the mass centre is I = tr(S) 1 - S with S the second
    // moment of the mass distribution (sum of m r r^T), which is positive
    // semi-definite; so I is physical exactly when its largest principal moment
    // is at most half its trace (the triangle inequality of the principal
    // moments; the moments are then >= 0 too). Simbody tests the triangle
    // inequality and |2 Iyz| <= Ixx, ... in whatever frame it holds the inertia
    // (SimTK::Inertia_::errChk, which throws in Debian's build), and re-expresses
    // it in each mobilizer's frame: a test in the file's axes alone lets
    // through inertias that throw later (the Allegro hand's links). Tested
    // invariantly here, within a tolerance far inside Simbody's slop (sqrt(eps)
    // relative), so that an inertia accepted here passes those tests in every
    // frame.
    const auto& I = s.inertia;
    for (double v : I)
        if (!std::isfinite(v)) return false;
    const double xx = I[0], yy = I[1], zz = I[2], xy = I[3], xz = I[4], yz = I[5];
    // Largest eigenvalue of the symmetric matrix (Smith 1961, "Eigenvalues of a
    // symmetric 3x3 matrix", Commun. ACM 4(4):168).
    const double q = (xx + yy + zz) / 3;
    const double offDiagonal = xy * xy + xz * xz + yz * yz;
    const double p = std::sqrt(((xx - q) * (xx - q) + (yy - q) * (yy - q) + (zz - q) * (zz - q) + 2 * offDiagonal) / 6);
    double largest = q;
    if (p > 0) {
        const double a = (xx - q) / p, b = (yy - q) / p, c = (zz - q) / p, d = xy / p, e = xz / p, f = yz / p;
        const double r = std::max(-1.0, std::min(1.0, (a * (b * c - f * f) - d * (d * c - f * e) + e * (d * f - b * e)) / 2));
        largest = q + 2 * p * std::cos(std::acos(r) / 3);
    }
    const double trace = 3 * q;
    const double tolerance = 1e-9 * std::abs(trace) + 1e-14;  // 1e-14: Simbody's SignificantReal, for zero inertias
    return largest <= trace / 2 + tolerance;
}

namespace {

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

struct Coupling {
    std::string independent;
    std::shared_ptr<const ScalarFunction> function;
    bool identity = false;  // dependent = independent exactly
};

// A joint function after folding couplings: a dependent coordinate d = g(c) is
// replaced by its independent c, and f(d) by f(g(c)) (chain rule in compose()).
// This keeps moment arms exact: r = -dL/dc includes dd/dc.
struct Resolved {
    std::string coordinate;  // independent coordinate, "" for a constant
    std::shared_ptr<const ScalarFunction> function;
    bool identity = false;
};

Resolved resolve(const TransformAxisSpec& a, const std::map<std::string, Coupling>& couplings) {
    Resolved r;
    std::shared_ptr<const ScalarFunction> f = makeFunction(a.function);
    if (a.coordinate.empty() || f->isConstant()) {
        r.function = makeConstant(f->value(0.0));
        return r;
    }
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

// Forward dynamics of a moving joint whose whole subtree is massless is
// undefined: Simbody's accelerations come out NaN without an exception.
void refuseMasslessMovingSubtrees(const ModelSpec& spec) {
    DiagnosticList problems;
    for (const JointSpec* j : masslessMovingJoints(spec))
        problems.add(j->where, quoted("joint", j->name),
                     "moves segment '" + j->child + "', which has no mass and carries nothing with mass: forward "
                     "dynamics would be undefined (NaN accelerations). Give it mass, or lock or weld the joint");
    problems.throwIfAny();
}

}  // namespace

void Model::Impl::setCoordinateValues(SimTK::State& state, const std::vector<double>& pose) const {
    checkArgumentSize("pose", pose.size(), coordinates.size(), "one per independent coordinate");
    SimTK::Vector& q = state.updQ();
    for (size_t c = 0; c < pose.size(); ++c) q[qIndex[c]] = pose[c];
    for (const auto& fm : followers) q[fm.q] = pose[fm.coordinate];
}

std::vector<double> Model::Impl::defaultPose() const {
    std::vector<double> q;
    for (const auto& c : coordinates) q.push_back(c.defaultValue);
    return q;
}

SimTK::MobilizedBodyIndex Model::Impl::placement(const std::string& segment) const {
    if (segment == "ground") return SimTK::GroundIndex;
    return segments.at(segment).body;
}

Model::Model(ModelSpec specIn, ModelOptions options) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.spec = std::move(specIn);
    const ModelSpec& spec = m.spec;
    validateModelSpec(spec);

    std::map<std::string, Coupling> couplings;
    for (const auto& c : spec.couplings)
        couplings[c.dependent] = {c.independent, makeFunction(c.function), isIdentity(c.function)};

    // Build joints from ground outwards, in file order where the tree allows.
    std::vector<const JointSpec*> order;
    {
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
    }
    std::set<std::string> parents;
    for (const auto& j : spec.joints) parents.insert(j.parent);
    std::vector<std::pair<SpatialFunctionMobilizer*, SimTK::MobilizedBodyIndex>> customMobilizers;
    std::vector<std::string> followerDrivers;  // per follower, its independent coordinate's name

    for (const JointSpec* jp : order) {
        const JointSpec& j = *jp;
        const std::string element = quoted("joint", j.name);
        const SegmentSpec& child = *spec.findSegment(j.child);

        // Coordinates of this joint that are independent, and where the
        // dependent ones come from.
        std::vector<const CoordinateSpec*> independents;
        std::set<std::string> drivers;
        bool anyDependent = false;
        for (const auto& c : j.coordinates) {
            auto it = couplings.find(c.name);
            if (it == couplings.end()) {
                independents.push_back(&c);
            } else {
                anyDependent = true;
                drivers.insert(it->second.independent);
            }
        }
        std::set<std::string> own;
        for (const auto* c : independents) own.insert(c->name);
        bool external = false;
        for (const auto& d : drivers) external |= !own.count(d);

        std::array<Resolved, 6> axes;
        for (int k = 0; k < 6; ++k) axes[k] = resolve(j.transform[k], couplings);

        // The joint's coordinates all follow one coordinate of another joint.
        const bool coupledToOther = anyDependent && external;
        if (coupledToOther && (!independents.empty() || drivers.size() != 1))
            throw ModelError(j.where, element,
                             "its coordinates follow other joints' coordinates; Sinew supports this only when "
                             "every coordinate of the joint follows one and the same coordinate");
        if (coupledToOther && child.mass == 0.0 && !parents.count(j.child)) {
            // A massless leaf (the Delp 1990 patella) becomes a driven frame on its
            // parent: no Simbody body, its pose an explicit function of the
            // independent coordinate, so moment arms stay exact with one chain rule
            // and dynamics carries no extra constraint.
            DrivenFrame f;
            f.segment = j.child;
            f.host = m.placement(j.parent);
            if (j.parent != "ground" && m.segments.at(j.parent).drivenFrame >= 0)
                throw ModelError(j.where, element, "the parent of a driven segment cannot itself be driven");
            f.X_HF = toTransform(j.frameInParent);
            f.X_SM = toTransform(j.frameInChild);
            for (int k = 0; k < 6; ++k) {
                f.motion.functions[k] = axes[k].function;
                f.motion.usesArgument[k] = !axes[k].coordinate.empty();
                f.motion.axes[k] = unitAxis(j.transform[k].axis, k);
            }
            m.segments[j.child] = {f.host, static_cast<int>(m.drivenFrames.size())};
            m.drivenFrames.push_back(std::move(f));
            m.mobilizerKind[j.name] = "driven frame";
            continue;
        }
        // Otherwise (a body with mass or children: URDF mimic joints, a patella
        // with mass) the joint gets its own one-coordinate mobilizer whose
        // functions already hold the coupling f(g(q)), so that its q is a copy
        // of the independent coordinate; see the followers below.
        if (coupledToOther && j.parent != "ground" && m.segments.at(j.parent).drivenFrame >= 0)
            throw ModelError(j.where, element, "its parent '" + j.parent + "' is a driven frame (a massless leaf)");
        const std::string driver = coupledToOther ? *drivers.begin() : std::string();

        JointPlan plan;
        plan.name = j.name;
        plan.X_PF = toTransform(j.frameInParent);
        plan.X_BM = toTransform(j.frameInChild);
        plan.numCoordinates = coupledToOther ? 1 : static_cast<int>(independents.size());
        for (int k = 0; k < 6; ++k) {
            plan.functions[k] = axes[k].function;
            plan.identity[k] = axes[k].identity;
            plan.axes[k] = unitAxis(j.transform[k].axis, k);
            if (coupledToOther && !axes[k].coordinate.empty()) plan.argument[k] = 0;
            for (size_t i = 0; i < independents.size(); ++i)
                if (independents[i]->name == axes[k].coordinate) plan.argument[k] = static_cast<int>(i);
        }
        SimTK::MobilizedBody& parent = m.matter.updMobilizedBody(m.placement(j.parent));
        AddedMobilizer added;
        try {
            added = addMobilizer(parent, makeBody(child, options.dynamics), plan);
        } catch (const std::invalid_argument& e) {
            throw ModelError(j.where, element, e.what());
        }
        m.mobilizerKind[j.name] = coupledToOther ? added.kind + " (follows " + driver + ")" : added.kind;
        if (added.custom) customMobilizers.push_back({added.custom, added.mobod.getMobilizedBodyIndex()});
        const SimTK::MobilizedBody& mobod = added.mobod;
        m.segments[j.child] = {mobod.getMobilizedBodyIndex(), -1};
        if (coupledToOther) {
            FollowerMobility fm;
            fm.body = mobod.getMobilizedBodyIndex();
            fm.joint = j.name;
            followerDrivers.push_back(driver);
            m.followers.push_back(fm);
        }
        for (size_t i = 0; i < independents.size(); ++i) {
            const CoordinateSpec* c = independents[i];
            ModelCoordinate mc{c->name, c->motion, c->defaultValue, c->rangeMin, c->rangeMax,
                               c->clamped, c->locked, j.name};
            m.coordinateByName[c->name] = static_cast<int>(m.coordinates.size());
            m.coordinates.push_back(mc);
            m.coordinateBody.push_back(mobod.getMobilizedBodyIndex());
            m.coordinateMobility.push_back(static_cast<int>(i));
        }
    }

    // Followers: bind each to its independent coordinate, and keep the two
    // equal in dynamics with q_follower - q_independent = 0 (a holonomic
    // CoordinateCoupler; the coupling function itself is in the mobilizer).
    for (size_t i = 0; i < m.followers.size(); ++i) {
        FollowerMobility& fm = m.followers[i];
        auto it = m.coordinateByName.find(followerDrivers[i]);
        const JointSpec* joint = nullptr;
        for (const auto& j : spec.joints)
            if (j.name == fm.joint) joint = &j;
        if (it == m.coordinateByName.end())
            throw ModelError(joint->where, quoted("joint", joint->name),
                             "its coordinates follow '" + followerDrivers[i] + "', which is not an independent coordinate");
        fm.coordinate = it->second;
        SimTK::Vector difference(3);
        difference[0] = 1.0, difference[1] = -1.0, difference[2] = 0.0;
        SimTK::Array_<SimTK::MobilizedBodyIndex> bodies{fm.body, m.coordinateBody[fm.coordinate]};
        SimTK::Array_<SimTK::MobilizerQIndex> qs{SimTK::MobilizerQIndex(0),
                                                SimTK::MobilizerQIndex(m.coordinateMobility[fm.coordinate])};
        SimTK::Constraint::CoordinateCoupler(m.matter, new SimTK::Function::Linear(difference), bodies, qs);
    }

    // Driven frames: bind each to its driving independent coordinate.
    for (auto& f : m.drivenFrames) {
        const JointSpec* joint = nullptr;
        for (const auto& j : spec.joints)
            if (j.child == f.segment) joint = &j;
        const std::string driver = couplings.at(joint->coordinates.front().name).independent;
        auto it = m.coordinateByName.find(driver);
        if (it == m.coordinateByName.end())
            throw ModelError(joint->where, quoted("joint", joint->name),
                             "its coordinates follow '" + driver + "', which is not an independent coordinate");
        f.coordinate = it->second;
    }

    std::vector<std::unique_ptr<MusculotendonForce>> dynamicMuscles;
    if (options.muscleForces || options.dynamics) {
        // Paths are bound after topology (they need state indices); the force
        // elements only read them when evaluated.
        for (size_t i = 0; i < spec.muscles.size(); ++i) {
            const MuscleSpec& ms = spec.muscles[i];
            const MuscleModelFactory* factory = nullptr;
            try {
                factory = &PluginRegistry::instance().muscleModel(ms.model);
            } catch (const PluginError& e) {
                throw ModelError(ms.where, quoted("muscle", ms.name), e.what());
            }
            const bool shortTendon =
                options.dynamics && ms.parameter("tendon_slack_length", 0.0) <
                                        options.rigidTendonBelowRatio * ms.parameter("optimal_fiber_length", 0.0);
            m.muscleModels.push_back(factory->create(ms, options.rigidTendon || ms.rigidTendon || shortTendon));
            if (options.dynamics && !m.muscleModels.back()->supportsDynamics())
                throw ModelError(ms.where, quoted("muscle", ms.name),
                                 "muscle model '" + ms.model + "' has no forward dynamics");
            if (options.dynamics) {
                dynamicMuscles.push_back(std::make_unique<MusculotendonForce>(
                    m, static_cast<int>(i), *m.muscleModels.back(), m.forces, true,
                    i < options.excitations.size() ? options.excitations[i] : nullptr));
                m.muscleForces.push_back(dynamicMuscles.back().get());
                continue;
            }
            auto* force = new MusculotendonForce(m, static_cast<int>(i), *m.muscleModels.back(), m.forces);
            m.muscleForces.push_back(force);
            m.muscleForceIndex.push_back(SimTK::Force::Custom(m.forces, force).getForceIndex());
        }
        // For dynamics one element evaluates them all, over poses found once.
        if (options.dynamics && !dynamicMuscles.empty()) {
            const SimTK::ForceIndex set =
                SimTK::Force::Custom(m.forces, new MusculotendonForceSet(m, m.forces, std::move(dynamicMuscles)))
                    .getForceIndex();
            m.muscleForceIndex.assign(m.muscleForces.size(), set);
        }
    }

    if (options.dynamics) {
        refuseMasslessMovingSubtrees(spec);
        addDynamicsElements(m, options);
    }

    m.system.realizeTopology();
    m.defaultState = m.system.getDefaultState();
    for (auto& [custom, b] : customMobilizers) {
        const SimTK::MobilizedBody& mb = m.matter.getMobilizedBody(b);
        custom->bindStateIndices(mb.getFirstQIndex(m.defaultState), mb.getFirstUIndex(m.defaultState));
    }

    // Map coordinates to Simbody q and u. Every mobilizer used has u = dq/dt
    // and one q per coordinate, in the order the joint lists them.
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
    m.setCoordinateValues(m.defaultState, m.defaultPose());
    m.system.realize(m.defaultState, SimTK::Stage::Position);

    // dependsOn[b][c]: coordinate c's mobilizer is b or one of b's ancestors.
    const int nb = m.matter.getNumBodies();
    if (m.coordinates.size() > 64)
        throw ModelError(SourceLocation{spec.sourceFile, 0}, "", "more than 64 independent coordinates are not supported");
    if (m.followers.size() > 64)
        throw ModelError(SourceLocation{spec.sourceFile, 0}, "", "more than 64 coupled joints with mass are not supported");
    m.dependsOn.assign(nb, 0);
    m.followersMoving.assign(nb, 0);
    for (int b = 1; b < nb; ++b) {
        for (SimTK::MobilizedBodyIndex a(b); a != SimTK::GroundIndex;
             a = m.matter.getMobilizedBody(a).getParentMobilizedBody().getMobilizedBodyIndex()) {
            for (size_t c = 0; c < m.coordinates.size(); ++c)
                if (m.coordinateBody[c] == a) m.dependsOn[b] |= uint64_t(1) << c;
            for (size_t f = 0; f < m.followers.size(); ++f)
                if (m.followers[f].body == a) m.followersMoving[b] |= uint64_t(1) << f;
        }
    }

    compileMusculotendonPaths(m);
}

Model::~Model() = default;

const ModelSpec& Model::spec() const { return impl_->spec; }
const std::vector<ModelCoordinate>& Model::coordinates() const { return impl_->coordinates; }

int Model::findCoordinate(const std::string& name) const {
    auto it = impl_->coordinateByName.find(name);
    return it == impl_->coordinateByName.end() ? -1 : it->second;
}

int Model::coordinateIndex(const std::string& name) const {
    const int c = findCoordinate(name);
    if (c >= 0) return c;
    std::string known;
    for (const auto& mc : impl_->coordinates) known += (known.empty() ? "" : ", ") + mc.name;
    const bool dependent = impl_->spec.findCoordinate(name) != nullptr;
    throw ModelError(SourceLocation{impl_->spec.sourceFile, 0}, quoted("coordinate", name),
                     dependent ? "is a dependent (coupled) coordinate; give its independent coordinate instead"
                               : "no such independent coordinate (known: " + known + ")");
}

int Model::numMuscles() const { return static_cast<int>(impl_->paths.size()); }
const std::string& Model::muscleName(int i) const { return impl_->paths.at(i).muscle; }

int Model::findMuscle(const std::string& name) const {
    auto it = impl_->muscleByName.find(name);
    return it == impl_->muscleByName.end() ? -1 : it->second;
}

std::vector<int> Model::selectMuscles(const std::string& list) const {
    std::vector<char> chosen(numMuscles(), 0);
    size_t start = 0;
    while (start <= list.size()) {
        size_t comma = list.find(',', start);
        if (comma == std::string::npos) comma = list.size();
        std::string item = list.substr(start, comma - start);
        while (!item.empty() && item.front() == ' ') item.erase(item.begin());
        while (!item.empty() && item.back() == ' ') item.pop_back();
        start = comma + 1;
        if (item.empty()) continue;
        if (item == "all") {
            std::fill(chosen.begin(), chosen.end(), 1);
        } else if (item.rfind("group:", 0) == 0) {
            const std::string g = item.substr(6);
            const MuscleGroupSpec* group = nullptr;
            for (const auto& gs : impl_->spec.groups)
                if (gs.name == g) group = &gs;
            if (!group) {
                std::string known;
                for (const auto& gs : impl_->spec.groups) known += (known.empty() ? "" : ", ") + gs.name;
                throw ModelError(SourceLocation{}, quoted("group", g),
                                 "no such muscle group (known: " + (known.empty() ? "none" : known) + ")");
            }
            for (const auto& mn : group->muscles) chosen[findMuscle(mn)] = 1;
        } else {
            const int i = findMuscle(item);
            if (i < 0) throw ModelError(SourceLocation{}, quoted("muscle", item), "no such muscle in the model");
            chosen[i] = 1;
        }
    }
    std::vector<int> out;
    for (int i = 0; i < numMuscles(); ++i)
        if (chosen[i]) out.push_back(i);
    if (out.empty()) throw ModelError(SourceLocation{}, "", "the muscle selection '" + list + "' is empty");
    return out;
}

std::vector<double> Model::defaultPose() const { return impl_->defaultPose(); }

void Model::checkPose(const std::vector<double>& q) const {
    const auto& cs = impl_->coordinates;
    if (q.size() != cs.size())
        throw ModelError(SourceLocation{}, "", "a pose needs " + std::to_string(cs.size()) + " coordinate values");
    for (size_t i = 0; i < cs.size(); ++i) {
        const auto& c = cs[i];
        const double v = toDisplayUnits(c.motion, q[i]);
        if (!std::isfinite(q[i]))
            throw ModelError(SourceLocation{}, quoted("coordinate", c.name), "value is not finite");
        // A tolerance of 1e-9 (rad or m) absorbs the rounding of degree grids.
        if (c.clamped && (q[i] < c.rangeMin - 1e-9 || q[i] > c.rangeMax + 1e-9)) {
            char buf[200];
            std::snprintf(buf, sizeof buf, "unreachable pose: %.6g %s is outside the range [%.6g, %.6g] %s", v,
                          displayUnit(c.motion), toDisplayUnits(c.motion, c.rangeMin),
                          toDisplayUnits(c.motion, c.rangeMax), displayUnit(c.motion));
            throw ModelError(SourceLocation{}, quoted("coordinate", c.name), buf);
        }
    }
}

const std::vector<int>& Model::spannedCoordinates(int muscle) const { return impl_->spanned.at(muscle); }

bool Model::hasMuscleForces() const { return !impl_->muscleModels.empty() || impl_->spec.muscles.empty(); }

const MuscleModel& Model::muscleModel(int muscle) const {
    if (impl_->muscleModels.empty()) throw std::logic_error("Model built without ModelOptions::muscleForces");
    return *impl_->muscleModels.at(muscle);
}

std::string Model::mobilizerKind(const std::string& joint) const {
    auto it = impl_->mobilizerKind.find(joint);
    return it == impl_->mobilizerKind.end() ? "" : it->second;
}

}  // namespace sinew
