// Joints: CustomJoint's SpatialTransform read as it is; every other joint type
// written as the six TransformAxis functions OpenSim's own class amounts to
// (OpenSim 4 sources, Simulation/SimbodyEngine/<Type>Joint.h: the mobilizer each
// creates and the order of its coordinates).
#include <cmath>
#include <cstring>
#include <map>

#include "osim_functions.h"
#include "osim_reader.h"

namespace sinew::osim {
namespace {

const char* const kAxisNames[6] = {"rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"};

// One of the six functions of a standard joint: the coordinate (by position in
// the joint's list, -1 for none) and the axis, in the joint frames.
struct AxisTemplate {
    int coordinate;
    Vec3d axis;
};
struct JointTemplate {
    const char* type;
    int numCoordinates;
    AxisTemplate axes[6];
};

constexpr Vec3d X{1, 0, 0}, Y{0, 1, 0}, Z{0, 0, 1};
// Rotations are successive body-fixed rotations (R1 R2 R3); translations are
// along the parent-side joint frame's axes, as in Simbody's Planar and Free.
const JointTemplate kJoints[] = {
    // Weld: no motion.
    {"WeldJoint", 0, {{-1, X}, {-1, Y}, {-1, Z}, {-1, X}, {-1, Y}, {-1, Z}}},
    // Pin: one rotation about the joint frames' common z axis.
    {"PinJoint", 1, {{0, Z}, {-1, X}, {-1, Y}, {-1, X}, {-1, Y}, {-1, Z}}},
    // Slider: one translation along x.
    {"SliderJoint", 1, {{-1, X}, {-1, Y}, {-1, Z}, {0, X}, {-1, Y}, {-1, Z}}},
    // Universal: rotation about x, then about the new y.
    {"UniversalJoint", 2, {{0, X}, {1, Y}, {-1, Z}, {-1, X}, {-1, Y}, {-1, Z}}},
    // Gimbal, and Ball with Euler angles (OpenSim's default): body-fixed X-Y-Z.
    {"GimbalJoint", 3, {{0, X}, {1, Y}, {2, Z}, {-1, X}, {-1, Y}, {-1, Z}}},
    {"BallJoint", 3, {{0, X}, {1, Y}, {2, Z}, {-1, X}, {-1, Y}, {-1, Z}}},
    // Planar: rotation about z, translations along x and y (coordinates rz, tx, ty).
    {"PlanarJoint", 3, {{0, Z}, {-1, X}, {-1, Y}, {1, X}, {2, Y}, {-1, Z}}},
    // Free: body-fixed X-Y-Z rotations, then translations along x, y, z.
    {"FreeJoint", 6, {{0, X}, {1, Y}, {2, Z}, {3, X}, {4, Y}, {5, Z}}},
};

const JointTemplate* findTemplate(const std::string& type) {
    for (const auto& t : kJoints)
        if (type == t.type) return &t;
    return nullptr;
}

bool isJointType(const char* tag) { return std::strcmp(tag, "CustomJoint") == 0 || findTemplate(tag); }

struct ReadCoordinate {
    CoordinateSpec spec;
    std::string motionText;  // 3.x motion_type; "" in 4.x, where the joint decides
};

ReadCoordinate readCoordinate(Context& ctx, const XMLElement* c) {
    ReadCoordinate out;
    CoordinateSpec& s = out.spec;
    const std::string element = describe(c);
    s.name = nameOf(c);
    s.where = ctx.at(c);
    s.defaultValue = childNumber(ctx, c, "default_value", element, 0.0);
    if (const XMLElement* r = child(c, "range")) {
        std::vector<double> v;
        if (emptyProperty(ctx, r, element)) {
            s.rangeMin = -10, s.rangeMax = 10;  // OpenSim's Coordinate default range
        } else if (readNumbers(ctx, r, element, v)) {
            if (v.size() == 2) s.rangeMin = v[0], s.rangeMax = v[1];
            else ctx.error(r, element, "<range>: expected 2 numbers, got " + std::to_string(v.size()));
        }
    }
    // OpenSim's Coordinate defaults: not clamped, not locked.
    s.clamped = childFlag(ctx, c, "clamped", element, false);
    s.locked = childFlag(ctx, c, "locked", element, false);
    out.motionText = childText(c, "motion_type");
    if (!out.motionText.empty() && out.motionText != "rotational" && out.motionText != "translational" &&
        out.motionText != "coupled")
        ctx.error(child(c, "motion_type"), element,
                  "<motion_type>: expected rotational, translational or coupled, got '" + out.motionText + "'");
    if (childFlag(ctx, c, "prescribed", element, false))
        ctx.notImported("prescribed motion of " + describe(c) + " (the coordinate is left free)");
    return out;
}

// CustomJoint: the six TransformAxis entries of its SpatialTransform, by name.
void readSpatialTransform(Context& ctx, const XMLElement* joint, JointSpec& j) {
    const std::string element = describe(joint);
    const XMLElement* st = child(joint, "SpatialTransform");
    if (!st) {
        ctx.error(joint, element, "CustomJoint has no <SpatialTransform>");
        return;
    }
    for (const XMLElement* t = st->FirstChildElement("TransformAxis"); t; t = t->NextSiblingElement("TransformAxis")) {
        const std::string name = nameOf(t);
        int k = -1;
        for (int i = 0; i < 6; ++i)
            if (name == kAxisNames[i]) k = i;
        if (k < 0) {
            ctx.error(t, element, "TransformAxis name must be rotation1..3 or translation1..3, got '" + name + "'");
            continue;
        }
        TransformAxisSpec& a = j.transform[k];
        a.where = ctx.at(t);
        const std::vector<std::string> coordinates = words(childText(t, "coordinates"));
        if (coordinates.size() > 1)
            ctx.error(t, element, name + " is a function of " + std::to_string(coordinates.size()) +
                                      " coordinates; Sinew supports one per TransformAxis");
        a.coordinate = coordinates.empty() ? "" : coordinates[0];
        if (!child(t, "axis")) ctx.error(t, element, name + " has no <axis>");
        a.axis = childVec3(ctx, t, "axis", element, a.axis);
        const XMLElement* f = findFunction(t);
        // OpenSim's SpatialTransform gives an axis without a function the identity
        // if it has a coordinate, else the constant 0.
        a.function = f ? readFunction(ctx, f, element + " " + name)
                       : (a.coordinate.empty() ? FunctionSpec::constant(0.0) : FunctionSpec::identity());
    }
}

// The joint's six functions from its type; false if the type is unknown.
bool fillTransform(Context& ctx, const XMLElement* joint, JointSpec& j) {
    const std::string type = joint->Name();
    const std::string element = describe(joint);
    for (int k = 0; k < 6; ++k) {
        j.transform[k].axis = k == 0 || k == 3 ? X : (k == 1 || k == 4 ? Y : Z);
        j.transform[k].function = FunctionSpec::constant(0.0);
        j.transform[k].where = ctx.at(joint);
    }
    if (type == "CustomJoint") {
        readSpatialTransform(ctx, joint, j);
        return true;
    }
    const JointTemplate* t = findTemplate(type);
    if (!t) return false;
    if (static_cast<int>(j.coordinates.size()) != t->numCoordinates) {
        ctx.error(joint, element, "a " + type + " has " + std::to_string(t->numCoordinates) + " coordinate(s), got " +
                                      std::to_string(j.coordinates.size()));
        return true;
    }
    for (int k = 0; k < 6; ++k) {
        j.transform[k].axis = t->axes[k].axis;
        if (t->axes[k].coordinate >= 0) {
            j.transform[k].coordinate = j.coordinates[t->axes[k].coordinate].name;
            j.transform[k].function = FunctionSpec::identity();
        }
    }
    return true;
}

// 4.x files do not state a coordinate's motion type: OpenSim takes it from the
// joint (CustomJoint: the kind of the first TransformAxis that uses it).
void settleMotionTypes(JointSpec& j, const std::vector<ReadCoordinate>& read) {
    for (size_t i = 0; i < j.coordinates.size(); ++i) {
        CoordinateSpec& c = j.coordinates[i];
        const std::string& text = read[i].motionText;
        if (text == "rotational") c.motion = MotionType::Rotational;
        else if (text == "translational") c.motion = MotionType::Translational;
        else {
            c.motion = MotionType::Rotational;
            for (int k = 0; k < 6; ++k)
                if (j.transform[k].coordinate == c.name) {
                    c.motion = k < 3 ? MotionType::Rotational : MotionType::Translational;
                    break;
                }
        }
        // Without a range in the file the coordinate is free.
    }
}

std::vector<const XMLElement*> elementsOf(const XMLElement* list, const char* tag) {
    std::vector<const XMLElement*> out;
    for (const XMLElement* e = list ? list->FirstChildElement(tag) : nullptr; e; e = e->NextSiblingElement(tag))
        out.push_back(e);
    return out;
}

// Everything but the frames and the parent/child names.
bool readJointBody(Context& ctx, const XMLElement* joint, const std::vector<const XMLElement*>& coordinates,
                   JointSpec& j) {
    j.name = nameOf(joint);
    j.where = ctx.at(joint);
    std::vector<ReadCoordinate> read;
    for (const XMLElement* c : coordinates) {
        read.push_back(readCoordinate(ctx, c));
        j.coordinates.push_back(read.back().spec);
    }
    if (!fillTransform(ctx, joint, j)) {
        ctx.error(joint, describe(joint),
                  std::string("joint type ") + joint->Name() +
                      " is not supported (supported: CustomJoint, WeldJoint, PinJoint, SliderJoint, UniversalJoint, "
                      "GimbalJoint, BallJoint, PlanarJoint, FreeJoint)");
        return false;
    }
    settleMotionTypes(j, read);
    if (childFlag(ctx, joint, "reverse", describe(joint), false))
        ctx.error(child(joint, "reverse"), describe(joint),
                  "reversed joints (<reverse>true</reverse>) are not supported; write the joint from parent to child");
    return true;
}

void readJointsWithSockets(Context& ctx, const XMLElement* model, const FrameResolver& frames, ModelSpec& spec) {
    const XMLElement* objects = child(child(model, "JointSet"), "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
        if (!isJointType(e->Name()) && !findTemplate(e->Name())) {
            ctx.error(e, describe(e),
                      std::string("joint type ") + e->Name() +
                          " is not supported (supported: CustomJoint, WeldJoint, PinJoint, SliderJoint, "
                          "UniversalJoint, GimbalJoint, BallJoint, PlanarJoint, FreeJoint)");
            continue;
        }
        JointSpec j;
        if (!readJointBody(ctx, e, elementsOf(child(e, "coordinates"), "Coordinate"), j)) continue;
        const std::string owner = "/jointset/" + j.name;
        Placement parent, childFrame;
        const XMLElement* ps = child(e, "socket_parent_frame");
        const XMLElement* cs = child(e, "socket_child_frame");
        if (!ps || !cs) {
            ctx.error(e, describe(e), "a joint needs <socket_parent_frame> and <socket_child_frame>");
            continue;
        }
        const bool ok = frames.resolve(textOf(ps), owner, ps, describe(e), parent) &
                        frames.resolve(textOf(cs), owner, cs, describe(e), childFrame);
        if (!ok) continue;
        j.parent = parent.segment;
        j.child = childFrame.segment;
        j.frameInParent = parent.frame;
        j.frameInChild = childFrame.frame;
        spec.joints.push_back(std::move(j));
    }
}

void readJointsInBodies(Context& ctx, const XMLElement* model, ModelSpec& spec) {
    for (const XMLElement* body : elementsOf(child(child(model, "BodySet"), "objects"), "Body")) {
        const XMLElement* holder = child(body, "Joint");
        const XMLElement* e = holder ? holder->FirstChildElement() : nullptr;
        if (!e) continue;  // ground, or a body with no joint (an error found by validation)
        JointSpec j;
        const XMLElement* set = child(child(e, "CoordinateSet"), "objects");
        if (!readJointBody(ctx, e, elementsOf(set, "Coordinate"), j)) continue;
        const std::string element = describe(e);
        j.parent = childText(e, "parent_body");
        if (j.parent.empty()) ctx.error(e, element, "<parent_body> is missing or empty");
        j.child = nameOf(body);
        j.frameInParent.translation = childVec3(ctx, e, "location_in_parent", element);
        j.frameInParent.orientation = childVec3(ctx, e, "orientation_in_parent", element);
        j.frameInChild.translation = childVec3(ctx, e, "location", element);
        j.frameInChild.orientation = childVec3(ctx, e, "orientation", element);
        spec.joints.push_back(std::move(j));
    }
}

}  // namespace

void readJoints(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames, ModelSpec& spec) {
    if (layout == Layout::Sockets) readJointsWithSockets(ctx, model, *frames, spec);
    else readJointsInBodies(ctx, model, spec);
}

void readConstraints(Context& ctx, const XMLElement* model, ModelSpec& spec) {
    const XMLElement* objects = child(child(model, "ConstraintSet"), "objects");
    for (const XMLElement* e = objects ? objects->FirstChildElement() : nullptr; e; e = e->NextSiblingElement()) {
        const std::string element = describe(e);
        if (std::strcmp(e->Name(), "PointOnLineConstraint") == 0) continue;  // readPointOnLineConstraints (osim_forces.cpp)
        if (std::strcmp(e->Name(), "CoordinateCouplerConstraint") != 0) {
            ctx.notImported("ConstraintSet: " + element);
            continue;
        }
        // 4.x says isEnforced, older files isDisabled.
        if (!childFlag(ctx, e, "isEnforced", element, true) || childFlag(ctx, e, "isDisabled", element, false)) {
            ctx.notImported("ConstraintSet: " + element + " (not enforced in the file)");
            continue;
        }
        CouplingSpec c;
        c.name = nameOf(e);
        c.where = ctx.at(e);
        const std::vector<std::string> independents = words(childText(e, "independent_coordinate_names"));
        if (independents.size() != 1) {
            ctx.error(e, element, "a coupling needs exactly one independent coordinate, got " +
                                      std::to_string(independents.size()));
            continue;
        }
        c.independent = independents[0];
        c.dependent = childText(e, "dependent_coordinate_name");
        const XMLElement* f = findFunction(child(e, "coupled_coordinates_function"));
        if (!f) {
            ctx.error(e, element, "<coupled_coordinates_function> holds no function");
            continue;
        }
        c.function = readFunction(ctx, f, element);
        // Older files scale the function: dependent = scale_factor * f(independent).
        const double scale = childNumber(ctx, e, "scale_factor", element, 1.0);
        if (scale != 1.0) c.function = FunctionSpec::multiplier(scale, c.function);
        spec.couplings.push_back(std::move(c));
    }
}

}  // namespace sinew::osim
