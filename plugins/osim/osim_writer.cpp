// A ModelSpec written as an OpenSim 4.x model (document version 40000), in the
// element names and nesting of OpenSim's own 4.x files (the opensim-models
// gait2392 and Rajagopal2016 files): bodies, joints as CustomJoints (WeldJoints
// for joints without coordinates), coordinate couplers, markers, landmarks as
// offset frames, and the ForceSet (osim_write_muscles.cpp). What OpenSim's
// vocabulary cannot say is an error naming the element, never a different file.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "math/scalar_function.h"
#include "osim_model.h"
#include "osim_writer.h"
#include "spec/frame_math.h"

namespace sinew::osim {

// ---- XML text ----

namespace {
std::string escape(const std::string& s) {
    std::string out;
    for (char c : s) {
        if (c == '&') out += "&amp;";
        else if (c == '<') out += "&lt;";
        else if (c == '>') out += "&gt;";
        else if (c == '"') out += "&quot;";
        else out += c;
    }
    return out;
}
}  // namespace

void XmlOut::indent() { out_ << std::string(open_.size(), '\t'); }

void XmlOut::open(const std::string& tag, const std::string& name) {
    indent();
    out_ << '<' << tag;
    if (!name.empty()) out_ << " name=\"" << escape(name) << '"';
    out_ << ">\n";
    open_.push_back(tag);
}

void XmlOut::close() {
    // The tag without the attributes open() may have been given with it.
    const std::string tag = open_.back().substr(0, open_.back().find(' '));
    open_.pop_back();
    indent();
    out_ << "</" << tag << ">\n";
}

void XmlOut::leaf(const std::string& tag, const std::string& text) {
    indent();
    out_ << '<' << tag << '>' << escape(text) << "</" << tag << ">\n";
}

void XmlOut::empty(const std::string& tag) {
    indent();
    out_ << '<' << tag << " />\n";
}

void XmlOut::openSet(const std::string& tag, const std::string& name) {
    open(tag, name);
    open("objects");
}

void XmlOut::closeSet(bool groups) {
    close();
    if (groups) empty("groups");
    close();
}

std::string number(double v) {
    // The shortest of 15, 16 or 17 significant digits that reads back exactly
    // (17 always does), so that write -> read changes no bit.
    char buf[40];
    for (int digits = 15; digits <= 17; ++digits) {
        std::snprintf(buf, sizeof buf, "%.*g", digits, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

std::string numbers(const std::vector<double>& v) {
    std::string out;
    for (size_t i = 0; i < v.size(); ++i) out += (i ? " " : "") + number(v[i]);
    return out;
}

std::string vec3(const Vec3d& v) { return number(v[0]) + " " + number(v[1]) + " " + number(v[2]); }
std::string flag(bool b) { return b ? "true" : "false"; }

// ---- context ----

std::string WriteContext::framePath(const std::string& segment) const {
    return segment == "ground" ? "/ground" : "/bodyset/" + segment;
}

std::string WriteContext::coordinatePath(const std::string& coordinate) const {
    for (const JointSpec& j : spec.joints)
        for (const CoordinateSpec& c : j.coordinates)
            if (c.name == coordinate) return "/jointset/" + j.name + "/" + c.name;
    return "";
}

void WriteContext::error(const SourceLocation& where, const std::string& element, const std::string& message) {
    problems.add(where.file.empty() ? SourceLocation{spec.sourceFile, 0} : where, element,
                 "cannot be written as OpenSim .osim: " + message);
}

void WriteContext::checkName(const std::string& name, const SourceLocation& where, const std::string& element) {
    if (name.find_first_of("\\*+ \t\n\r/") != std::string::npos)
        error(where, element,
              "OpenSim 4 component names may not contain '\\', '*', '+', '/' or white space (ComponentPath.cpp)");
}

// ---- functions ----

void writeFunction(XmlOut& x, WriteContext& ctx, const FunctionSpec& f, const std::string& name,
                   const std::string& element) {
    switch (f.kind) {
    case FunctionKind::Constant:
        x.open("Constant", name);
        x.leaf("value", number(f.value));
        break;
    case FunctionKind::Linear:
        x.open("LinearFunction", name);
        x.leaf("coefficients", number(f.slope) + " " + number(f.intercept));
        break;
    case FunctionKind::Spline:  // Sinew's Spline is OpenSim's SimmSpline (engine/math/simm_spline.h)
    case FunctionKind::PiecewiseLinear:
        x.open(f.kind == FunctionKind::Spline ? "SimmSpline" : "PiecewiseLinearFunction", name);
        x.leaf("x", numbers(f.x));
        x.leaf("y", numbers(f.y));
        break;
    case FunctionKind::Polynomial:
        x.open("PolynomialFunction", name);
        x.leaf("coefficients", numbers(f.coefficients));
        break;
    case FunctionKind::NaturalSpline:
        // OpenSim's GCVSpline of half order (degree + 1) / 2 at error variance 0
        // interpolates with the natural spline of that degree (GCVSpline.cpp:
        // SplineFitter::fitFromErrorVariance), as the importer reads it.
        x.open("GCVSpline", name);
        x.leaf("half_order", std::to_string((f.degree + 1) / 2));
        x.leaf("error_variance", "0");
        x.leaf("x", numbers(f.x));
        x.leaf("y", numbers(f.y));
        break;
    case FunctionKind::Multiplier:
        if (f.inner.size() != 1) {
            ctx.error(f.where, element, "a multiplier function needs exactly one inner function");
            return;
        }
        x.open("MultiplierFunction", name);
        x.open("function");
        writeFunction(x, ctx, f.inner[0], "", element);
        x.close();
        x.leaf("scale", number(f.scale));
        break;
    default:
        ctx.error(f.where, element, std::string("function kind ") + functionKindName(f.kind) + " has no OpenSim class");
        return;
    }
    x.close();
}

namespace {

const char* const kAxisNames[6] = {"rotation1", "rotation2", "rotation3", "translation1", "translation2", "translation3"};

// ---- bodies ----

void writeLandmarkFrames(XmlOut& x, WriteContext& ctx, const std::string& segment) {
    // A landmark is an OpenSim PhysicalOffsetFrame on its body, named as the
    // landmark: what OpenSim's own property text says such frames are for ("the
    // fixed transformation from a Body's origin to another location of interest
    // on the Body", the description of Joint's `frames` in 4.x files).
    bool any = false;
    for (const LandmarkSpec& l : ctx.spec.landmarks) {
        if (l.segment != segment) continue;
        if (!any) x.open("components");
        any = true;
        x.open("PhysicalOffsetFrame", l.name);
        x.leaf("socket_parent", "..");
        x.leaf("translation", vec3(l.location));
        x.leaf("orientation", "0 0 0");
        x.close();
    }
    if (any) x.close();
}

// A body's subcomponents (meshes, wrap objects, landmark frames) need names
// unique among themselves in OpenSim 4 (Component::finalizeFromProperties).
void checkBodyComponents(WriteContext& ctx, const SegmentSpec* s, const std::string& segment) {
    std::map<std::string, std::string> names;  // name -> what
    if (s)
        for (size_t i = 0; i < s->meshes.size(); ++i) names[segment + "_geom_" + std::to_string(i + 1)] = "mesh";
    auto add = [&](const std::string& name, const std::string& what, const SourceLocation& where) {
        const auto r = names.emplace(name, what);
        if (!r.second)
            ctx.error(where, what + " '" + name + "'",
                      "on '" + segment + "' its name is also that of a " + r.first->second +
                          " there, and OpenSim needs the names of a body's components to differ");
    };
    for (const WrapSurfaceSpec& w : ctx.spec.wrapSurfaces)
        if (w.segment == segment) add(w.name, "wrap surface", w.where);
    for (const LandmarkSpec& l : ctx.spec.landmarks)
        if (l.segment == segment) {
            add(l.name, "landmark", l.where);
            ctx.checkName(l.name, l.where, "landmark '" + l.name + "'");
        }
}

void writeBody(XmlOut& x, WriteContext& ctx, const SegmentSpec& s) {
    ctx.checkName(s.name, s.where, "segment '" + s.name + "'");
    checkBodyComponents(ctx, &s, s.name);
    x.open("Body", s.name);
    if (!s.meshes.empty()) {
        x.open("attached_geometry");
        for (size_t i = 0; i < s.meshes.size(); ++i) {
            x.open("Mesh", s.name + "_geom_" + std::to_string(i + 1));
            x.leaf("socket_frame", "..");
            x.leaf("scale_factors", vec3(s.meshScale));
            x.leaf("mesh_file", s.meshes[i]);
            x.close();
        }
        x.close();
    }
    writeWrapObjects(x, ctx, s.name);
    x.leaf("mass", number(s.mass));
    x.leaf("mass_center", vec3(s.massCenter));
    x.leaf("inertia", numbers({s.inertia.begin(), s.inertia.end()}));
    writeLandmarkFrames(x, ctx, s.name);
    x.close();
}

// ---- joints ----

// The coordinate's motion type as Sinew's importer infers it from a 4.x
// joint: the kind of the first TransformAxis that uses it.
MotionType inferredMotion(const JointSpec& j, const std::string& coordinate) {
    for (int k = 0; k < 6; ++k)
        if (j.transform[k].coordinate == coordinate) return k < 3 ? MotionType::Rotational : MotionType::Translational;
    return MotionType::Rotational;
}

// As OpenSim infers it (CustomJoint.cpp constructCoordinates): the kind of the
// last axis that moves by the coordinate itself (a LinearFunction of slope +-1);
// false when none does (OpenSim's "Coupled").
bool openSimMotion(const JointSpec& j, const std::string& coordinate, MotionType& out) {
    bool pure = false;
    for (int k = 0; k < 6; ++k) {
        const FunctionSpec& f = j.transform[k].function;
        if (j.transform[k].coordinate == coordinate && f.kind == FunctionKind::Linear &&
            (f.slope == 1.0 || f.slope == -1.0)) {
            out = k < 3 ? MotionType::Rotational : MotionType::Translational;
            pure = true;
        }
    }
    return pure;
}

void writeCoordinate(XmlOut& x, WriteContext& ctx, const JointSpec& j, const CoordinateSpec& c) {
    ctx.checkName(c.name, c.where, "coordinate '" + c.name + "'");
    // OpenSim's CustomJoint has a mobility per coordinate its SpatialTransform
    // names (CustomJoint.cpp constructCoordinates); one it does not name would
    // leave the joint's coordinates and mobilities unequal.
    bool used = false;
    for (const TransformAxisSpec& a : j.transform) used = used || a.coordinate == c.name;
    if (!used)
        ctx.error(c.where, "coordinate '" + c.name + "'",
                  "no TransformAxis of joint '" + j.name + "' uses it, and OpenSim's CustomJoint needs each of its "
                  "coordinates to move an axis");
    MotionType openSim = c.motion;
    const bool pure = used && openSimMotion(j, c.name, openSim);
    if (used && (inferredMotion(j, c.name) != c.motion || (pure && openSim != c.motion)))
        ctx.error(c.where, "coordinate '" + c.name + "'",
                  std::string("its motion is ") + (c.motion == MotionType::Rotational ? "rotational" : "translational") +
                      " but a 4.x file does not say so: OpenSim takes it from the axes of joint '" + j.name +
                      "' that move by the coordinate (CustomJoint.cpp), Sinew from the first axis that uses it, "
                      "and these say otherwise");
    x.open("Coordinate", c.name);
    x.leaf("default_value", number(c.defaultValue));
    x.leaf("default_speed_value", "0");
    x.leaf("range", number(c.rangeMin) + " " + number(c.rangeMax));
    x.leaf("clamped", flag(c.clamped));
    x.leaf("locked", flag(c.locked));
    x.close();
}

}  // namespace

void writeOffsetFrame(XmlOut& x, WriteContext& ctx, const std::string& name, const std::string& segment,
                      const FrameSpec& f) {
    x.open("PhysicalOffsetFrame", name);
    x.leaf("socket_parent", ctx.framePath(segment));
    x.leaf("translation", vec3(f.translation));
    x.leaf("orientation", vec3(f.orientation));
    x.close();
}

namespace {

// The joint's motion X_FM when every function is constant (a joint without
// coordinates): R1 R2 R3 about the rotation axes, then the translations along
// the unit translation axes, in F (model_spec.h JointSpec).
bool constantMotion(const JointSpec& j, FrameSpec& X_FM) {
    double value[6];
    bool identity = true;
    for (int k = 0; k < 6; ++k) {
        value[k] = makeFunction(j.transform[k].function)->value(0.0);
        identity = identity && value[k] == 0.0;
    }
    if (identity) return false;
    Mat3 R = frameRotation({0, 0, 0});
    for (int k = 0; k < 3; ++k) R = multiply(R, axisRotation(j.transform[k].axis, value[k]));
    Vec3d p{0, 0, 0};
    for (int k = 3; k < 6; ++k) {
        const Vec3d& a = j.transform[k].axis;
        const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
        for (int i = 0; i < 3; ++i) p[i] += value[k] * a[i] / n;
    }
    X_FM.translation = p;
    X_FM.orientation = frameOrientation(R);
    return true;
}

FrameSpec composeFrames(const FrameSpec& X_AB, const FrameSpec& X_BC) {
    FrameSpec out;
    const Mat3 R_AB = frameRotation(X_AB.orientation);
    const Vec3d r = times(R_AB, X_BC.translation);
    for (int i = 0; i < 3; ++i) out.translation[i] = X_AB.translation[i] + r[i];
    out.orientation = frameOrientation(multiply(R_AB, frameRotation(X_BC.orientation)));
    return out;
}

Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double norm(const Vec3d& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// OpenSim refuses a CustomJoint whose three rotation (or translation) axes
// include a collinear pair, used or not (CustomJoint.cpp
// extendFinalizeFromProperties, |a x b| < 1e-5). An axis with no coordinate
// and a zero function moves nothing, so it may point anywhere: such an axis is
// turned perpendicular to the other two. Two moving collinear axes are an error.
void independentAxes(WriteContext& ctx, const JointSpec& j, std::array<TransformAxisSpec, 6>& t) {
    auto still = [&](int k) {
        return t[k].coordinate.empty() && t[k].function.kind == FunctionKind::Constant && t[k].function.value == 0.0;
    };
    for (int start : {0, 3}) {
        for (int a = start; a < start + 3; ++a)
            for (int b = a + 1; b < start + 3; ++b) {
                if (norm(cross(t[a].axis, t[b].axis)) >= 1e-5) continue;
                const int k = still(b) ? b : still(a) ? a : -1;
                if (k < 0) {
                    ctx.error(j.where, "joint '" + j.name + "'",
                              std::string(kAxisNames[a]) + " and " + kAxisNames[b] +
                                  " have collinear axes, which OpenSim's CustomJoint refuses");
                    continue;
                }
                // Perpendicular to the other two (or to the one that is not degenerate).
                const int o1 = start + (k - start + 1) % 3, o2 = start + (k - start + 2) % 3;
                Vec3d n = cross(t[o1].axis, t[o2].axis);
                if (norm(n) < 1e-5) {
                    const Vec3d& u = norm(t[o1].axis) > 0 ? t[o1].axis : t[o2].axis;
                    const int least = std::fabs(u[0]) <= std::fabs(u[1]) && std::fabs(u[0]) <= std::fabs(u[2]) ? 0
                                      : std::fabs(u[1]) <= std::fabs(u[2])                                 ? 1
                                                                                                            : 2;
                    Vec3d e{0, 0, 0};
                    e[least] = 1;
                    n = cross(u, e);
                }
                const double l = norm(n);
                t[k].axis = {n[0] / l, n[1] / l, n[2] / l};
            }
    }
}

void writeJoint(XmlOut& x, WriteContext& ctx, const JointSpec& j) {
    ctx.checkName(j.name, j.where, "joint '" + j.name + "'");
    const std::string parentFrame = j.parent + "_offset", childFrame = j.child + "_offset";
    // OpenSim's CustomJoint needs a coordinate (its FunctionBased mobilizer has
    // one mobility per coordinate); without any the joint is a weld, its
    // constant motion folded into the parent-side frame.
    const bool weld = j.coordinates.empty();
    FrameSpec inParent = j.frameInParent;
    if (weld) {
        FrameSpec X_FM;
        if (constantMotion(j, X_FM)) inParent = composeFrames(j.frameInParent, X_FM);
    }
    x.open(weld ? "WeldJoint" : "CustomJoint", j.name);
    x.leaf("socket_parent_frame", parentFrame);
    x.leaf("socket_child_frame", childFrame);
    if (!weld) {
        x.open("coordinates");
        for (const CoordinateSpec& c : j.coordinates) writeCoordinate(x, ctx, j, c);
        x.close();
    }
    x.open("frames");
    writeOffsetFrame(x, ctx, parentFrame, j.parent, inParent);
    writeOffsetFrame(x, ctx, childFrame, j.child, j.frameInChild);
    x.close();
    if (!weld) {
        std::array<TransformAxisSpec, 6> transform = j.transform;
        independentAxes(ctx, j, transform);
        x.open("SpatialTransform");
        for (int k = 0; k < 6; ++k) {
            const TransformAxisSpec& a = transform[k];
            const std::string element = "joint '" + j.name + "' " + kAxisNames[k];
            x.open("TransformAxis", kAxisNames[k]);
            x.leaf("coordinates", a.coordinate);
            x.leaf("axis", vec3(a.axis));
            // An axis without a coordinate is its function at 0 (model_spec.h); OpenSim
            // would call a non-constant function with no argument, so write its value.
            if (a.coordinate.empty() && a.function.kind != FunctionKind::Constant)
                writeFunction(x, ctx, FunctionSpec::constant(makeFunction(a.function)->value(0.0)), "function",
                              element);
            else
                writeFunction(x, ctx, a.function, "function", element);
            x.close();
        }
        x.close();
    }
    x.close();
}

// ---- constraints and markers ----

void writeCoupling(XmlOut& x, WriteContext& ctx, const CouplingSpec& c) {
    ctx.checkName(c.name, c.where, "coupling '" + c.name + "'");
    if (ctx.coordinatePath(c.dependent).empty() || ctx.coordinatePath(c.independent).empty())
        ctx.error(c.where, "coupling '" + c.name + "'", "names a coordinate that no joint has");
    x.open("CoordinateCouplerConstraint", c.name);
    x.leaf("isEnforced", "true");
    x.open("coupled_coordinates_function");
    writeFunction(x, ctx, c.function, "", "coupling '" + c.name + "'");
    x.close();
    x.leaf("independent_coordinate_names", c.independent);
    x.leaf("dependent_coordinate_name", c.dependent);
    // The scale, if any, is the function's own (a MultiplierFunction).
    x.leaf("scale_factor", "1");
    x.close();
}

void writeMarker(XmlOut& x, WriteContext& ctx, const MarkerSpec& m) {
    ctx.checkName(m.name, m.where, "marker '" + m.name + "'");
    x.open("Marker", m.name);
    x.leaf("socket_parent_frame", ctx.framePath(m.segment));
    x.leaf("location", vec3(m.location));
    x.leaf("fixed", flag(m.fixed));
    x.close();
}

void emptySet(XmlOut& x, const std::string& tag, const std::string& name) {
    x.open(tag, name);
    x.empty("objects");
    x.empty("groups");
    x.close();
}

}  // namespace

void writeModel(const ModelSpec& spec, std::ostream& out) {
    WriteContext ctx{spec, {}};
    for (const JointSpec& j : spec.joints)
        if (j.child == "ground") ctx.error(j.where, "joint '" + j.name + "'", "moves ground");
    XmlOut x(out);
    out << "<?xml version=\"1.0\" encoding=\"UTF-8\" ?>\n";
    x.open("OpenSimDocument Version=\"40000\"");
    x.open("Model", spec.name.empty() ? "model" : spec.name);
    checkBodyComponents(ctx, nullptr, "ground");
    x.open("Ground", "ground");
    writeWrapObjects(x, ctx, "ground");
    writeLandmarkFrames(x, ctx, "ground");
    x.close();
    x.leaf("gravity", vec3(spec.gravity));
    if (!spec.credits.empty()) x.leaf("credits", spec.credits);
    x.leaf("length_units", "meters");
    x.leaf("force_units", "N");

    x.openSet("BodySet", "bodyset");
    for (const SegmentSpec& s : spec.segments) writeBody(x, ctx, s);
    x.closeSet();
    x.openSet("JointSet", "jointset");
    for (const JointSpec& j : spec.joints) writeJoint(x, ctx, j);
    x.closeSet(false);
    writeControllerSet(x, ctx);  // osim_write_actuators.cpp
    x.openSet("ConstraintSet", "constraintset");
    for (const CouplingSpec& c : spec.couplings) writeCoupling(x, ctx, c);
    writePointOnLineConstraints(x, ctx);  // osim_write_forces.cpp
    x.closeSet();
    writeForceSet(x, ctx);
    x.openSet("MarkerSet", "markerset");
    for (const MarkerSpec& m : spec.markers) writeMarker(x, ctx, m);
    x.closeSet();
    writeContactGeometry(x, ctx);
    emptySet(x, "ProbeSet", "probeset");
    emptySet(x, "ComponentSet", "componentset");
    x.close();
    x.close();
    ctx.problems.throwIfAny();
}

}  // namespace sinew::osim
