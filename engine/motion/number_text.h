// Numbers in the text of motion and marker files.
#pragma once

#include <cerrno>
#include <cstdlib>
#include <string>

namespace sinew {

/// True and the value when all of `s` reads as a number (strtod: "nan" and
/// "inf" included, out of range refused).
inline bool parseNumberText(const std::string& s, double& v) {
    if (s.empty()) return false;
    errno = 0;
    char* end = nullptr;
    v = std::strtod(s.c_str(), &end);
    return end == s.c_str() + s.size() && errno != ERANGE;
}

}  // namespace sinew
