// URDF -> ModelSpec. Every URDF joint frame is the child link's frame, so each
// joint's frame_in_parent is its <origin> and frame_in_child the identity; the
// motion is one identity function per degree of freedom, which the builder maps
// onto Pin, Slider, Planar and Bushing mobilizers exactly.
#include "urdf_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <set>
#include <sstream>
#include <sys/stat.h>

#include <urdf_parser/urdf_parser.h>

#include "model/model.h"
#include "spec/model_error.h"
#include "spec/validate.h"
#include "urdf_console.h"
#include "urdf_document.h"
#include "urdf_frames.h"
#include "util/xml_text.h"

namespace sinew::urdf {

namespace {

constexpr double kPi = 3.141592653589793;

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

std::string numbers(const std::array<double, 6>& v) {
    std::ostringstream out;
    out.precision(6);
    for (size_t k = 0; k < v.size(); ++k) out << (k ? " " : "") << v[k];
    return out.str();
}

FrameSpec toFrame(const ::urdf::Pose& pose) {
    FrameSpec f;
    f.translation = {pose.position.x, pose.position.y, pose.position.z};
    const auto& r = pose.rotation;
    f.orientation = bodyFixedXYZ(rotationFromQuaternion(r.x, r.y, r.z, r.w));
    return f;
}

bool exists(const std::string& p) {
    struct stat st;
    return ::stat(p.c_str(), &st) == 0;
}

// package://NAME/REST is found as DIR/NAME/REST for a folder DIR of
// ROS_PACKAGE_PATH; file://PATH is PATH. Anything else is kept as written, to be
// looked for in the model's folders (util/model_path.h); so is a package that
// is not found: missing meshes are warned about where they are needed, never
// an error.
std::string resolveMesh(const std::string& uri) {
    const std::string package = "package://", fileScheme = "file://";
    if (uri.compare(0, fileScheme.size(), fileScheme) == 0) return uri.substr(fileScheme.size());
    if (uri.compare(0, package.size(), package) != 0) return uri;
    const std::string rest = uri.substr(package.size());
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
        std::stringstream dirs(env);
        std::string dir;
        while (std::getline(dirs, dir, ':'))
            if (!dir.empty() && exists(dir + "/" + rest)) return dir + "/" + rest;
    }
    return uri;
}

class Converter {
public:
    Converter(const ::urdf::ModelInterface& model, const UrdfOutline& outline, const std::string& file,
              const ImportOptions& options)
        : model_(model), outline_(outline), file_(file), options_(options), diagnostics_(options.policy()) {}

    ModelSpec convert() {
        ModelSpec spec;
        spec.name = model_.getName();
        spec.sourceFile = file_;
        spec.credits = "imported from the URDF " + file_;
        // URDF and ROS put z up (REP 103).
        spec.gravity = {0, 0, -9.80665};
        const std::string root = model_.getRoot()->name;
        nameGround(root);
        for (const auto& name : outline_.links)
            if (!(name == root && rootIsGround_)) spec.segments.push_back(segment(*model_.getLink(name)));
        if (!rootIsGround_) spec.joints.push_back(rootJoint(root));
        for (const auto& name : outline_.joints) addJoint(*model_.getJoint(name), spec);
        checkDynamics(spec);
        problems_.throwIfAny();
        return spec;
    }

private:
    // "ground" is Sinew's fixed frame, and a URDF may name a link so. A root
    // link "ground" of a robot that is not given a floating base is that frame:
    // its joints' children hang from ground, as Drake and Gazebo (SDFormat's
    // URDF reader) take a root link named "world" as their world frame; the
    // root would be welded to ground anyway, so the motion is the same. Any
    // other link "ground" (TwoDofs of example-robot-data: world -> ground ->
    // links, rotated) is a body of the robot and is renamed, with a warning.
    void nameGround(const std::string& root) {
        if (!outline_.linkLine.count("ground")) return;
        const ::urdf::Link& link = *model_.getLink("ground");
        const SourceLocation where = outline_.link(file_, "ground");
        const std::string element = "link 'ground'";
        if (root == "ground" && !options_.floatingBase) {
            rootIsGround_ = true;
            std::vector<std::string> unused;
            if (link.inertial) unused.push_back("<inertial>");
            if (!link.visual_array.empty()) unused.push_back("<visual>");
            if (!link.collision_array.empty()) unused.push_back("<collision>");
            std::string list;
            for (size_t k = 0; k < unused.size(); ++k)
                list += (k == 0 ? "" : k + 1 == unused.size() ? " and " : ", ") + unused[k];
            if (!unused.empty())
                diagnostics_.warning(where, element,
                                     "the root link is taken as Sinew's ground frame; its " + list +
                                         (unused.size() == 1 ? " is" : " are") + " not used");
            return;
        }
        std::string name = "ground_link";
        for (int k = 2; outline_.linkLine.count(name); ++k) name = "ground_link_" + std::to_string(k);
        renamed_["ground"] = name;
        diagnostics_.warning(where, element,
                             "'ground' is Sinew's fixed frame, and this link is " +
                                 (root == "ground" ? std::string("the floating base") : "not the URDF's root") +
                                 ": it is read as segment '" + name + "'");
    }

    // The segment a URDF link becomes.
    std::string segmentName(const std::string& link) const {
        if (rootIsGround_ && link == "ground") return "ground";
        const auto it = renamed_.find(link);
        return it == renamed_.end() ? link : it->second;
    }

    SegmentSpec segment(const ::urdf::Link& link) {
        SegmentSpec s;
        s.name = segmentName(link.name);
        s.where = outline_.link(file_, link.name);
        if (const auto& in = link.inertial) {
            // URDF gives the inertia about the mass centre in the inertial frame;
            // Sinew wants it about the mass centre in link axes: R I R^T.
            const auto& r = in->origin.rotation;
            s.mass = in->mass;
            s.massCenter = {in->origin.position.x, in->origin.position.y, in->origin.position.z};
            s.inertia = rotateInertia(rotationFromQuaternion(r.x, r.y, r.z, r.w),
                                      {in->ixx, in->iyy, in->izz, in->ixy, in->ixz, in->iyz});
            const bool anyInertia = std::any_of(s.inertia.begin(), s.inertia.end(), [](double v) { return v != 0; });
            if (s.mass == 0 && anyInertia) {
                // Exporters write a placeholder inertia on frames they give no
                // mass (the ODRI Bolt's feet); without mass it means nothing, and
                // Simbody cannot hold it.
                diagnostics_.warning(s.where, "link '" + link.name + "'",
                                     "has mass 0 and a non-zero inertia; the inertia is ignored");
                s.inertia = {0, 0, 0, 0, 0, 0};
            }
            // Kinematics and static analyses do not need inertia; forward
            // dynamics does, and the builder refuses it then.
            if (!hasPhysicalInertia(s))
                diagnostics_.warning(s.where, "link '" + link.name + "'",
                                     "inertia is not physical (ixx iyy izz ixy ixz iyz in link axes: " +
                                         numbers(s.inertia) + "): " + inertiaProblem(s) +
                                         "; kinematic and static analyses use a point mass here, "
                                         "forward dynamics of this model is refused");
        }
        for (const auto& visual : link.visual_array) {
            if (!visual || !visual->geometry || visual->geometry->type != ::urdf::Geometry::MESH) continue;
            s.meshes.push_back(resolveMesh(static_cast<const ::urdf::Mesh&>(*visual->geometry).filename));
        }
        return s;
    }

    static TransformAxisSpec axis(const Vec3d& a, const std::string& coordinate = "") {
        TransformAxisSpec t;
        t.axis = a;
        t.coordinate = coordinate;
        t.function = coordinate.empty() ? FunctionSpec::constant(0.0) : FunctionSpec::identity();
        return t;
    }

    static CoordinateSpec coordinate(const std::string& name, MotionType motion, const SourceLocation& where,
                                     bool clamped = false) {
        CoordinateSpec c;
        c.name = name;
        c.motion = motion;
        c.clamped = clamped;
        c.where = where;
        return c;
    }

    // Rotations about (a, b, c), then translations along them: the layout of a
    // free joint that the builder maps onto a Bushing.
    static void freeMotion(JointSpec& j, const std::string& prefix) {
        const char* names[6] = {"_rx", "_ry", "_rz", "_tx", "_ty", "_tz"};
        const Vec3d e[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
        for (int k = 0; k < 6; ++k) {
            const MotionType m = k < 3 ? MotionType::Rotational : MotionType::Translational;
            j.coordinates.push_back(coordinate(prefix + names[k], m, j.where));
            j.transform[k] = axis(e[k % 3], prefix + names[k]);
            j.transform[k].where = j.where;
        }
    }

    JointSpec rootJoint(const std::string& root) {
        JointSpec j;
        j.name = "ground_" + segmentName(root);
        while (outline_.jointLine.count(j.name)) j.name += "_root";
        j.parent = "ground";
        j.child = segmentName(root);
        j.where = outline_.link(file_, root);
        if (options_.floatingBase) {
            freeMotion(j, root);
        } else {
            const auto e = frameAlong({1, 0, 0});
            for (int k = 0; k < 6; ++k) j.transform[k] = axis(e[k % 3]);
        }
        return j;
    }

    void addJoint(const ::urdf::Joint& uj, ModelSpec& spec) {
        JointSpec j;
        j.name = uj.name;
        j.parent = segmentName(uj.parent_link_name);
        j.child = segmentName(uj.child_link_name);
        j.where = outline_.joint(file_, uj.name);
        j.frameInParent = toFrame(uj.parent_to_joint_origin_transform);
        const std::string element = quoted("joint", uj.name);
        // urdfdom does not normalize the axis; a fixed joint carries (0, 0, 0).
        const Vec3d a{uj.axis.x, uj.axis.y, uj.axis.z};
        const bool zero = a[0] == 0 && a[1] == 0 && a[2] == 0;
        const auto e = frameAlong(zero ? Vec3d{1, 0, 0} : a);
        for (int k = 0; k < 6; ++k) j.transform[k] = axis(e[k % 3]);
        const auto limits = uj.limits;
        switch (uj.type) {
            case ::urdf::Joint::REVOLUTE:
            case ::urdf::Joint::CONTINUOUS: {
                CoordinateSpec c = coordinate(uj.name, MotionType::Rotational, j.where, uj.type == ::urdf::Joint::REVOLUTE);
                // A continuous joint turns without end: its <limit> (often
                // lower = upper = 0, as exporters write it) is not a range.
                if (uj.type == ::urdf::Joint::REVOLUTE && limits) setRange(c, limits->lower, limits->upper);
                j.coordinates.push_back(c);
                j.transform[0].coordinate = uj.name;
                j.transform[0].function = FunctionSpec::identity();
                break;
            }
            case ::urdf::Joint::PRISMATIC: {
                CoordinateSpec c = coordinate(uj.name, MotionType::Translational, j.where, limits != nullptr);
                if (limits) setRange(c, limits->lower, limits->upper);
                j.coordinates.push_back(c);
                j.transform[3].coordinate = uj.name;
                j.transform[3].function = FunctionSpec::identity();
                break;
            }
            case ::urdf::Joint::PLANAR: {
                // Turning about the axis n and sliding in the plane of (b, c):
                // rotation1 about n, translation1 along b, translation2 along c.
                j.coordinates.push_back(coordinate(uj.name + "_angle", MotionType::Rotational, j.where));
                j.coordinates.push_back(coordinate(uj.name + "_x", MotionType::Translational, j.where));
                j.coordinates.push_back(coordinate(uj.name + "_y", MotionType::Translational, j.where));
                j.transform[0] = axis(e[0], uj.name + "_angle");
                j.transform[3] = axis(e[1], uj.name + "_x");
                j.transform[4] = axis(e[2], uj.name + "_y");
                j.transform[5] = axis(e[0]);
                break;
            }
            case ::urdf::Joint::FLOATING: freeMotion(j, uj.name); break;
            case ::urdf::Joint::FIXED: break;
            default: problems_.add(j.where, element, "unknown joint type"); return;
        }
        for (auto& t : j.transform) t.where = j.where;
        // A fixed joint has no coordinate to couple. Other URDF tools pass over
        // such a mimic (joint_state_publisher skips fixed joints before it reads
        // <mimic>; KDL's parser makes them rigid): so does Sinew, with a warning.
        if (uj.mimic && uj.type == ::urdf::Joint::FIXED)
            diagnostics_.warning(j.where, "joint '" + uj.name + "'",
                                 "a fixed joint has no coordinate to couple: its <mimic joint=\"" +
                                     uj.mimic->joint_name + "\"/> is ignored");
        else if (uj.mimic)
            addMimic(uj, j, spec);
        spec.joints.push_back(std::move(j));
    }

    void setRange(CoordinateSpec& c, double lower, double upper) {
        c.rangeMin = lower;
        c.rangeMax = upper;
        // Zero is the URDF's reference pose; when the range excludes it, start
        // at the nearest bound.
        c.defaultValue = std::min(std::max(0.0, lower), upper);
    }

    // q = multiplier * q_leader + offset, followed to a joint that mimics none.
    void addMimic(const ::urdf::Joint& uj, const JointSpec& j, ModelSpec& spec) {
        const std::string element = quoted("joint", uj.name);
        if (j.coordinates.size() != 1) {
            problems_.add(j.where, element, "a mimic joint must have one degree of freedom (revolute, continuous or prismatic)");
            return;
        }
        double multiplier = uj.mimic->multiplier, offset = uj.mimic->offset;
        std::string leader = uj.mimic->joint_name;
        std::set<std::string> seen{uj.name};
        while (true) {
            const auto l = model_.getJoint(leader);
            if (!l) {
                problems_.add(j.where, element, "mimics joint '" + leader + "', which does not exist");
                return;
            }
            if (seen.count(leader)) {
                problems_.add(j.where, element, "its mimic chain comes back to joint '" + leader + "'");
                return;
            }
            if (l->type != ::urdf::Joint::REVOLUTE && l->type != ::urdf::Joint::CONTINUOUS &&
                l->type != ::urdf::Joint::PRISMATIC) {
                problems_.add(j.where, element, "mimics joint '" + leader + "', which has not one degree of freedom");
                return;
            }
            if (!l->mimic) break;
            seen.insert(leader);
            offset += multiplier * l->mimic->offset;
            multiplier *= l->mimic->multiplier;
            leader = l->mimic->joint_name;
        }
        CouplingSpec c;
        c.name = uj.name + "_mimic";
        c.dependent = uj.name;
        c.independent = leader;
        c.function = FunctionSpec::linear(multiplier, offset);
        c.where = j.where;
        spec.couplings.push_back(c);
    }

    // A moving joint whose whole subtree is massless has no inertia to resist
    // it: Simbody's accelerations come out NaN without an exception. Said at
    // import (a warning: kinematics and static analyses are fine) and refused
    // by the builder for forward dynamics. A massless leaf that only mimics
    // another joint is fine: the builder makes it a driven frame, without a body.
    void checkDynamics(const ModelSpec& spec) {
        for (const JointSpec* j : masslessMovingJoints(spec))
            diagnostics_.warning(j->where, "joint '" + j->name + "'",
                                 "moves link '" + j->child + "', which has no mass and carries nothing with mass: its "
                                 "acceleration would be undefined (NaN), so forward dynamics of this model is "
                                 "refused. Give link '" + j->child + "' an <inertial> with mass, or make the joint "
                                 "fixed");
    }

    const ::urdf::ModelInterface& model_;
    const UrdfOutline& outline_;
    std::string file_;
    const ImportOptions& options_;
    const DiagnosticPolicy diagnostics_;
    DiagnosticList problems_;
    bool rootIsGround_ = false;               // the root link "ground" is Sinew's ground
    std::map<std::string, std::string> renamed_;  // URDF link -> segment
};

}  // namespace

ModelSpec readUrdf(const std::string& path, const ImportOptions& options) {
    const DiagnosticPolicy diagnostics = options.policy();
    const XmlText xml = readXmlText(path, "URDF");
    for (const Diagnostic& w : xml.warnings) diagnostics.warning(w);
    const std::string& text = xml.text;
    DiagnosticList problems;
    const UrdfOutline outline = outlineUrdf(text, path, problems);
    problems.throwIfAny();

    ::urdf::ModelInterfaceSharedPtr model;
    std::vector<ConsoleMessage> messages;
    {
        ConsoleCapture capture;
        model = ::urdf::parseURDF(text);
        messages = capture.messages();
    }
    std::vector<Diagnostic> errors;
    for (const auto& m : messages) {
        if (m.error)
            errors.push_back({SourceLocation{path, 0}, "urdfdom", m.text});
        else
            diagnostics.warning(SourceLocation{path, 0}, "urdfdom", m.text);
    }
    if (!model) {
        if (errors.empty()) errors.push_back({SourceLocation{path, 0}, "urdfdom", "could not read the file"});
        throw ModelError(errors);
    }
    for (const auto& e : errors) diagnostics.warning(e);

    ModelSpec spec = Converter(*model, outline, path, options).convert();
    validateModelSpec(spec);
    return spec;
}

}  // namespace sinew::urdf
