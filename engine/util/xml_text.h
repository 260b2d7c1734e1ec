// The bytes of an XML model file (URDF, .osim), checked before an XML library
// sees them: what TinyXML and tinyxml2 accept silently, or mangle, is said here
// with file and line.
#pragma once

#include <string>
#include <vector>

#include "spec/model_error.h"

namespace sinew {

/// An XML file's text in UTF-8, and what was done to make it so.
struct XmlText {
    std::string text;                    ///< UTF-8
    std::vector<Diagnostic> warnings;    ///< e.g. a byte that is not UTF-8
};

/// Reads `path` and checks its bytes with checkXmlText().
/// @param kind how messages name the format, e.g. "URDF", "OpenSim model".
/// @throws ModelError if the file cannot be opened, or as checkXmlText().
XmlText readXmlText(const std::string& path, const std::string& kind);

/// Checks `bytes` (the content of `path`) as XML text.
/// Refused (ModelError naming file and line): an empty file (or only white
/// space); a binary file (a NUL or another control byte XML 1.0 forbids);
/// UTF-16 or UTF-32 text (tinyxml2 and TinyXML read only UTF-8); a <!DOCTYPE>
/// with an internal subset and an entity reference other than XML's five
/// (neither library reads a DTD: the entities would be lost or garbled).
/// Bytes that are not UTF-8 are read as Windows-1252 (a superset of the
/// printable ISO-8859-1), with a warning: OpenSim's own example models carry
/// such bytes in their <publications>.
XmlText checkXmlText(const std::string& bytes, const std::string& path, const std::string& kind);

}  // namespace sinew
