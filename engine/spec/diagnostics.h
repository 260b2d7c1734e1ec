// One path for warnings and errors from every reader to every face (CLI,
// server, Python): a DiagnosticPolicy, as Drake's drake::internal::DiagnosticPolicy.
//
// A reader that notices something it reads past (a header count that disagrees
// with the data, an element it drops, an inertia no body can have) hands a
// Diagnostic to the policy it was given; what happens then is the caller's
// choice: print it (the default), keep it (the server, tests, Python), or stop
// the read (warnings as errors). Errors stay exceptions: a reader collects the
// problems of a file in a DiagnosticList and throws one ModelError, and
// DiagnosticPolicy::error() throws one for a single problem.
//
// There is no process-wide policy: each read takes its own (ImportOptions::
// diagnostics, readMotionFile's argument), so threads, server requests and
// Python calls never share one.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "spec/model_error.h"

namespace sinew {

class DiagnosticPolicy {
public:
    using Action = std::function<void(const Diagnostic&)>;

    /// Warnings written to std::cerr as "warning: FILE:LINE: ELEMENT: MESSAGE"; errors thrown.
    DiagnosticPolicy() = default;

    /// Reports a warning to the warning action, or, with warningsAsErrors(), to error().
    void warning(const Diagnostic& d) const;
    void warning(SourceLocation where, std::string element, std::string message) const;

    /// Reports an error: the error action (if any) sees it, then ModelError(d) is thrown.
    [[noreturn]] void error(const Diagnostic& d) const;
    [[noreturn]] void error(SourceLocation where, std::string element, std::string message) const;

    /// Replaces what warning() does; an empty action restores the default (print).
    void setActionForWarnings(Action action) { onWarning_ = std::move(action); }
    /// Runs before error() throws, e.g. to log; an empty action removes it.
    void setActionForErrors(Action action) { onError_ = std::move(action); }
    /// Every warning becomes an error: the read stops at the first with a ModelError.
    void setWarningsAsErrors(bool on) { warningsAsErrors_ = on; }
    bool warningsAsErrors() const { return warningsAsErrors_; }

    /// A policy whose warnings are appended to `warnings` (which must outlive it).
    static DiagnosticPolicy collecting(std::vector<Diagnostic>& warnings);
    /// A policy that drops warnings.
    static DiagnosticPolicy quiet();
    /// "warning: " + d.str() and a newline on `out`: the default warning action's text.
    static void printWarning(std::ostream& out, const Diagnostic& d);

private:
    Action onWarning_, onError_;
    bool warningsAsErrors_ = false;
};

}  // namespace sinew
