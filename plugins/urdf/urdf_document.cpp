#include "urdf_document.h"

#include <cmath>
#include <cstdlib>
#include <set>

#include <tinyxml2.h>

namespace sinew::urdf {

namespace {

using tinyxml2::XMLElement;

const std::set<std::string> kJointTypes = {"revolute", "continuous", "prismatic", "fixed", "floating", "planar"};

std::string quoted(const char* kind, const std::string& name) { return std::string(kind) + " '" + name + "'"; }

std::string attribute(const XMLElement* e, const char* name) {
    const char* v = e ? e->Attribute(name) : nullptr;
    return v ? v : "";
}

// `count` whitespace-separated numbers; false if there are more, fewer, or a
// token is not a number. NaN and infinities parse (strtod), and are refused by
// the caller with their text.
bool parseNumbers(const std::string& text, size_t count, std::vector<double>& out) {
    out.clear();
    const char* p = text.c_str();
    while (true) {
        while (*p == ' ' || *p == '\t' || *p == '\n' || *p == '\r') ++p;
        if (!*p) break;
        char* end = nullptr;
        const double v = std::strtod(p, &end);
        if (end == p) return false;
        out.push_back(v);
        p = end;
    }
    return out.size() == count;
}

class Outliner {
public:
    Outliner(const std::string& file, DiagnosticList& problems) : file_(file), problems_(problems) {}

    void add(const XMLElement* e, const std::string& element, const std::string& message) {
        problems_.add(SourceLocation{file_, e ? e->GetLineNum() : 0}, element, message);
    }

    // Attribute `name` of `e` as `count` finite numbers; `fallback` if absent.
    void checkNumbers(const XMLElement* e, const char* name, size_t count, const std::string& element,
                      const std::string& what, std::vector<double>* out = nullptr) {
        if (!e || !e->Attribute(name)) return;
        const std::string text = attribute(e, name);
        std::vector<double> v;
        bool ok = parseNumbers(text, count, v);
        for (double x : v) ok = ok && std::isfinite(x);
        if (!ok)
            add(e, element,
                what + " " + name + " must be " + (count == 1 ? "a finite number" : std::to_string(count) + " finite numbers") +
                    ", got '" + text + "'");
        else if (out)
            *out = v;
    }

    void checkOrigin(const XMLElement* parent, const std::string& element, const std::string& what) {
        const XMLElement* origin = parent->FirstChildElement("origin");
        checkNumbers(origin, "xyz", 3, element, what);
        checkNumbers(origin, "rpy", 3, element, what);
    }

    void link(const XMLElement* e, UrdfOutline& out) {
        const std::string name = attribute(e, "name");
        if (name.empty()) return add(e, "link", "has no name");
        const std::string element = quoted("link", name);
        if (out.linkLine.count(name)) return add(e, element, "is given twice (also at line " + std::to_string(out.linkLine[name]) + ")");
        out.links.push_back(name);
        out.linkLine[name] = e->GetLineNum();
        checkShapes(e, element);
        const XMLElement* inertial = e->FirstChildElement("inertial");
        if (!inertial) return;
        checkOrigin(inertial, element, "inertial origin");
        std::vector<double> mass;
        checkNumbers(inertial->FirstChildElement("mass"), "value", 1, element, "mass", &mass);
        if (!mass.empty() && mass[0] < 0)
            add(inertial->FirstChildElement("mass"), element, "mass must be >= 0, got " + attribute(inertial->FirstChildElement("mass"), "value"));
        if (const XMLElement* inertia = inertial->FirstChildElement("inertia"))
            for (const char* k : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) checkNumbers(inertia, k, 1, element, "inertia");
    }

    // urdfdom reads these too, and refuses a bad number without its line.
    void checkShapes(const XMLElement* link, const std::string& element) {
        for (const char* kind : {"visual", "collision"})
            for (const XMLElement* v = link->FirstChildElement(kind); v; v = v->NextSiblingElement(kind)) {
                checkOrigin(v, element, std::string(kind) + " origin");
                const XMLElement* g = v->FirstChildElement("geometry");
                checkNumbers(g ? g->FirstChildElement("box") : nullptr, "size", 3, element, "box");
                for (const char* shape : {"cylinder", "sphere"})
                    for (const char* k : {"radius", "length"})
                        checkNumbers(g ? g->FirstChildElement(shape) : nullptr, k, 1, element, shape);
                checkNumbers(g ? g->FirstChildElement("mesh") : nullptr, "scale", 3, element, "mesh");
            }
    }

    void joint(const XMLElement* e, UrdfOutline& out, std::map<std::string, std::pair<std::string, std::string>>& edges,
               std::map<std::string, std::string>& mimics) {
        const std::string name = attribute(e, "name");
        if (name.empty()) return add(e, "joint", "has no name");
        const std::string element = quoted("joint", name);
        if (out.jointLine.count(name)) return add(e, element, "is given twice (also at line " + std::to_string(out.jointLine[name]) + ")");
        out.joints.push_back(name);
        out.jointLine[name] = e->GetLineNum();
        const std::string type = attribute(e, "type");
        if (!kJointTypes.count(type))
            add(e, element, "unknown joint type '" + type + "' (known: continuous, fixed, floating, planar, prismatic, revolute)");
        const std::string parent = attribute(e->FirstChildElement("parent"), "link");
        const std::string child = attribute(e->FirstChildElement("child"), "link");
        if (parent.empty()) add(e, element, "has no <parent link=\"...\"/>");
        if (child.empty()) add(e, element, "has no <child link=\"...\"/>");
        edges[name] = {parent, child};
        checkOrigin(e, element, "origin");
        std::vector<double> axis;
        checkNumbers(e->FirstChildElement("axis"), "xyz", 3, element, "axis", &axis);
        const bool moving = type == "revolute" || type == "continuous" || type == "prismatic" || type == "planar";
        if (moving && axis.size() == 3 && axis[0] == 0 && axis[1] == 0 && axis[2] == 0)
            add(e->FirstChildElement("axis"), element, "a " + type + " joint needs a non-zero axis, got '" +
                                                          attribute(e->FirstChildElement("axis"), "xyz") + "'");
        const XMLElement* limit = e->FirstChildElement("limit");
        for (const char* k : {"lower", "upper", "effort", "velocity"}) checkNumbers(limit, k, 1, element, "limit");
        const XMLElement* dynamics = e->FirstChildElement("dynamics");
        for (const char* k : {"damping", "friction"}) checkNumbers(dynamics, k, 1, element, "dynamics");
        const XMLElement* safety = e->FirstChildElement("safety_controller");
        for (const char* k : {"soft_lower_limit", "soft_upper_limit", "k_position", "k_velocity"})
            checkNumbers(safety, k, 1, element, "safety_controller");
        const XMLElement* calibration = e->FirstChildElement("calibration");
        for (const char* k : {"rising", "falling"}) checkNumbers(calibration, k, 1, element, "calibration");
        if (const XMLElement* mimic = e->FirstChildElement("mimic")) {
            // A fixed joint's mimic is ignored (urdf_reader.cpp): whom it names
            // does not matter.
            if (type != "fixed") mimics[name] = attribute(mimic, "joint");
            checkNumbers(mimic, "multiplier", 1, element, "mimic");
            checkNumbers(mimic, "offset", 1, element, "mimic");
        }
    }

    // Each link the child of at most one joint, links that exist, one root, no cycle.
    void checkTree(const UrdfOutline& out, const std::map<std::string, std::pair<std::string, std::string>>& edges,
                   const std::map<std::string, std::string>& mimics) {
        auto at = [&](const std::string& joint) { return out.joint(file_, joint); };
        std::map<std::string, std::string> parentJoint;  // child link -> joint
        for (const auto& j : out.joints) {
            const auto& [parent, child] = edges.at(j);
            for (const auto& l : {parent, child})
                if (!l.empty() && !out.linkLine.count(l))
                    problems_.add(at(j), quoted("joint", j),
                                  std::string(l == parent ? "parent" : "child") + " link '" + l + "' does not exist");
            if (child.empty()) continue;
            auto [it, inserted] = parentJoint.emplace(child, j);
            if (!inserted)
                problems_.add(at(j), quoted("joint", j),
                              "link '" + child + "' is already the child of joint '" + it->second +
                                  "' (a URDF is a tree: each link has one parent)");
        }
        std::vector<std::string> roots;
        for (const auto& l : out.links)
            if (!parentJoint.count(l)) roots.push_back(l);
        // A cycle: following parents from a link comes back to it.
        std::set<std::string> reported;
        for (const auto& l : out.links) {
            std::vector<std::string> chain;
            std::set<std::string> seen;
            std::string at_ = l;
            while (parentJoint.count(at_) && !seen.count(at_)) {
                seen.insert(at_);
                chain.push_back(parentJoint.at(at_));
                at_ = edges.at(parentJoint.at(at_)).first;
            }
            if (at_ != l || !parentJoint.count(l) || reported.count(l)) continue;
            std::string text;
            for (const auto& j : chain) {
                text += (text.empty() ? "" : " -> ") + j;
                reported.insert(edges.at(j).second);
            }
            problems_.add(at(chain.front()), quoted("joint", chain.front()),
                          "joints form a cycle (each joint's parent link is the child of the next): " + text);
        }
        if (roots.size() > 1) {
            std::string names;
            for (const auto& r : roots) names += (names.empty() ? "" : ", ") + r;
            problems_.add(out.link(file_, roots[1]), quoted("link", roots[1]),
                          "is not the child of any joint, and neither is '" + roots[0] +
                              "': a URDF has one root link (roots: " + names + ")");
        } else if (roots.empty() && !out.links.empty() && reported.empty()) {
            problems_.add(SourceLocation{file_, 0}, "robot", "has no root link (every link is some joint's child)");
        }
        for (const auto& [joint, leader] : mimics)
            if (!out.jointLine.count(leader))
                problems_.add(at(joint), quoted("joint", joint),
                              "mimics joint '" + leader + "', which does not exist");
    }

private:
    std::string file_;
    DiagnosticList& problems_;
};

}  // namespace

SourceLocation UrdfOutline::link(const std::string& file, const std::string& name) const {
    auto it = linkLine.find(name);
    return SourceLocation{file, it == linkLine.end() ? 0 : it->second};
}

SourceLocation UrdfOutline::joint(const std::string& file, const std::string& name) const {
    auto it = jointLine.find(name);
    return SourceLocation{file, it == jointLine.end() ? 0 : it->second};
}

UrdfOutline outlineUrdf(const std::string& text, const std::string& file, DiagnosticList& problems) {
    // tinyxml2, not urdfdom's TinyXML: TinyXML recurses once per nested
    // element without a bound (a file nested 200 000 deep overflows the stack);
    // tinyxml2 stops at TINYXML2_MAX_ELEMENT_DEPTH. urdfdom parses the text
    // only after this pass has accepted it.
    tinyxml2::XMLDocument doc;
    doc.Parse(text.c_str(), text.size());
    if (doc.ErrorID() == tinyxml2::XML_ELEMENT_DEPTH_EXCEEDED)
        throw ModelError(SourceLocation{file, doc.ErrorLineNum()}, "",
                         "elements are nested more than " + std::to_string(TINYXML2_MAX_ELEMENT_DEPTH) +
                             " deep: not a URDF (a robot's links and joints are the <robot>'s children)");
    if (doc.Error())
        throw ModelError(SourceLocation{file, doc.ErrorLineNum()}, "", std::string("not well-formed XML: ") + doc.ErrorName());
    UrdfOutline out;
    const XMLElement* robot = doc.RootElement();
    if (!robot) {
        problems.add(SourceLocation{file, 1}, "",
                     "holds no element (only a declaration, comments or a <!DOCTYPE>): a URDF's top element is <robot>");
        return out;
    }
    if (std::string(robot->Name()) != "robot") {
        problems.add(SourceLocation{file, robot->GetLineNum()}, "",
                     "a URDF's top element is <robot>, got <" + std::string(robot->Name()) + ">");
        return out;
    }
    Outliner o(file, problems);
    std::map<std::string, std::pair<std::string, std::string>> edges;
    std::map<std::string, std::string> mimics;
    for (const XMLElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
        const std::string tag = e->Name();
        if (tag == "link") o.link(e, out);
        else if (tag == "joint") o.joint(e, out, edges, mimics);
    }
    if (out.links.empty()) problems.add(SourceLocation{file, robot->GetLineNum()}, "robot", "has no links");
    o.checkTree(out, edges, mimics);
    return out;
}

}  // namespace sinew::urdf
