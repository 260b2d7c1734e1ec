// The .osim writer's parts: an XML emitter with OpenSim's layout, and the
// sections of the document (docs/osim.md, "Writing .osim").
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "spec/model_error.h"
#include "spec/model_spec.h"

namespace sinew::osim {

/// Elements written one per line, tab-indented as OpenSim writes them.
class XmlOut {
public:
    explicit XmlOut(std::ostream& out) : out_(out) {}
    /// <tag name="name">; no attribute when `name` is empty.
    void open(const std::string& tag, const std::string& name = "");
    void close();
    /// <tag>text</tag>, the text escaped.
    void leaf(const std::string& tag, const std::string& text);
    /// <tag /> (OpenSim's empty list).
    void empty(const std::string& tag);
    /// <Set name="..."><objects>: the opening of an OpenSim Set.
    void openSet(const std::string& tag, const std::string& name);
    /// </objects><groups />...</Set>; without <groups /> for the sets OpenSim
    /// writes without one (JointSet).
    void closeSet(bool groups = true);

private:
    void indent();
    std::ostream& out_;
    std::vector<std::string> open_;
};

/// The shortest text that reads back as exactly `v`.
std::string number(double v);
std::string numbers(const std::vector<double>& v);
std::string vec3(const Vec3d& v);
std::string flag(bool b);

/// What the writer needs to know about the model as a whole.
struct WriteContext {
    const ModelSpec& spec;
    DiagnosticList problems;
    /// The socket path of a segment's frame: "/ground" or "/bodyset/NAME".
    std::string framePath(const std::string& segment) const;
    /// "/jointset/JOINT/COORDINATE", or "" for a coordinate of no joint.
    std::string coordinatePath(const std::string& coordinate) const;
    /// An error naming the element (its source when known, else the model).
    void error(const SourceLocation& where, const std::string& element, const std::string& message);
    /// An error if `name` holds a character OpenSim 4 refuses in a component
    /// name (ComponentPath.cpp: '\\', '*', '+', white space, and '/', the path separator).
    void checkName(const std::string& name, const SourceLocation& where, const std::string& element);
};

/// An OpenSim Function element for `f`; `name` is the name attribute ("function"
/// inside a TransformAxis, "" elsewhere).
void writeFunction(XmlOut& x, WriteContext& ctx, const FunctionSpec& f, const std::string& name,
                   const std::string& element);

/// The ForceSet: muscles (with paths, wraps and curves) and muscle groups.
void writeForceSet(XmlOut& x, WriteContext& ctx);
/// The non-muscle actuators, as ForceSet objects (osim_write_actuators.cpp).
void writeActuators(XmlOut& x, WriteContext& ctx);
/// The ControllerSet: the prescribed controls as PrescribedControllers.
void writeControllerSet(XmlOut& x, WriteContext& ctx);
/// Contact geometry as a ContactGeometrySet; force elements as ForceSet
/// objects, in OpenSim's file units (osim_write_forces.cpp).
void writeContactGeometry(XmlOut& x, WriteContext& ctx);
/// A PhysicalOffsetFrame `name` on `segment` at `f`.
void writeOffsetFrame(XmlOut& x, WriteContext& ctx, const std::string& name, const std::string& segment,
                      const FrameSpec& f);
void writeForceElements(XmlOut& x, WriteContext& ctx);
void writePointOnLineConstraints(XmlOut& x, WriteContext& ctx);
/// A segment's (or ground's) WrapObjectSet.
void writeWrapObjects(XmlOut& x, WriteContext& ctx, const std::string& segment);

}  // namespace sinew::osim
