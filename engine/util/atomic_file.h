// Writing outputs so that nothing is ever half-written.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>

namespace sinew {

/// Calls `write` on a stream to a temporary file next to `path`, then renames it
/// over `path`. If `write` throws or the stream fails, the temporary file is
/// removed, `path` is untouched and the error propagates (std::runtime_error
/// naming the path for I/O failures).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Formats a double with 17 significant digits, so that it reads back identically.
std::string formatExact(double value);

}  // namespace sinew
