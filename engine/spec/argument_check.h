// Checks of the arguments a public entry receives from its caller (a CLI, the
// server, Python): a size or an index that does not fit the model is an error
// that names what was expected and what was got, never an out-of-bounds read.
// As Pinocchio's PINOCCHIO_CHECK_ARGUMENT_SIZE, one function per kind of check,
// used by every entry (Model::Impl, GeometryWorkspace, Workspace, simulate).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace sinew {

// The throws, out of line and marked cold, so that a check in a hot loop
// (a moment arm per muscle and pose) costs a compare and a branch.
[[noreturn]] [[gnu::cold]] [[gnu::noinline]] inline void throwArgumentSize(const char* what, size_t got,
                                                                         size_t expected, const char* of) {
    throw std::invalid_argument(std::string(what) + ": expected " + std::to_string(expected) + " values (" + of +
                                "), got " + std::to_string(got));
}

[[noreturn]] [[gnu::cold]] [[gnu::noinline]] inline void throwArgumentIndex(const char* what, long index,
                                                                          size_t count) {
    throw std::invalid_argument(std::string(what) + " index " + std::to_string(index) +
                                " is out of range: the model has " + std::to_string(count));
}

/// Throws std::invalid_argument "<what>: expected <expected> values (<of>), got <got>"
/// unless got == expected. `of` says what the values are, e.g. "one per independent coordinate".
inline void checkArgumentSize(const char* what, size_t got, size_t expected, const char* of) {
    if (got != expected) throwArgumentSize(what, got, expected, of);
}

/// Throws std::invalid_argument "<what> index <index> is out of range: the model has <count>"
/// unless 0 <= index < count.
inline void checkArgumentIndex(const char* what, long index, size_t count) {
    // One unsigned comparison: a negative index wraps to beyond any count.
    if (static_cast<unsigned long>(index) >= count) throwArgumentIndex(what, index, count);
}

}  // namespace sinew
