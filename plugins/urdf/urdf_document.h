// A first pass over a URDF's XML, before urdfdom reads it: the order and line
// of every link and joint (urdfdom keeps neither), and the checks urdfdom makes
// without naming the element, or not at all.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "spec/model_error.h"

namespace sinew::urdf {

struct UrdfOutline {
    std::vector<std::string> links;    ///< in file order
    std::vector<std::string> joints;   ///< in file order
    std::map<std::string, int> linkLine, jointLine;

    SourceLocation link(const std::string& file, const std::string& name) const;
    SourceLocation joint(const std::string& file, const std::string& name) const;
};

/// Reads the <robot>'s direct <link> and <joint> children of `text` and adds to
/// `problems`, each with its line and element: no element, or a top element
/// other than <robot>; names missing or given twice;
/// an unknown joint type; a parent or child link that does not exist; a link
/// that is the child of two joints; no root or several; a cycle of joints;
/// origins, axes, limits, dynamics, shapes, masses and inertias that are not
/// finite numbers; a negative mass; a zero axis on a moving joint; a mimic
/// (on a joint that is not fixed) naming no joint.
/// @throws ModelError if the text is not well-formed XML or is nested deeper
///         than tinyxml2's bound (checked before urdfdom's TinyXML, which
///         recurses without one, sees the text).
UrdfOutline outlineUrdf(const std::string& text, const std::string& file, DiagnosticList& problems);

}  // namespace sinew::urdf
