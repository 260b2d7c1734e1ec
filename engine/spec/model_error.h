// Errors in user input (model files, plans, command-line values).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew {

/// How many problems one report holds and shows; the others are only counted,
/// as compilers do, so that a file with millions of errors neither prints nor
/// keeps them all.
constexpr size_t kMaxReportedProblems = 50;

/// `text` as a message shows it: each control character (a NUL, a tab, an
/// escape...) as \xNN, so that a bad name prints visibly and in full.
std::string printable(const std::string& text);

/// One problem found in a model: where, which element, what is wrong.
struct Diagnostic {
    SourceLocation where;
    std::string element;   ///< e.g. "muscle 'soleus_r'", may be empty
    std::string message;   ///< e.g. "tendon_slack_length must be > 0, got -0.2"

    /// "model.yaml:212: muscle 'soleus_r': tendon_slack_length must be > 0, got -0.2"
    std::string str() const;
};

/// Thrown for bad input; holds the problems found in one pass, at most
/// kMaxReportedProblems of them (the first given), and the count of the rest.
/// what() is the kept diagnostics joined by newlines, then a line
/// "... and N more problems" when some were not kept.
class ModelError : public std::runtime_error {
public:
    /// `unreported`: problems found besides `diagnostics`, counted only.
    explicit ModelError(std::vector<Diagnostic> diagnostics, size_t unreported = 0);
    ModelError(SourceLocation where, std::string element, std::string message);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
    /// Problems found but not kept.
    size_t unreported() const { return unreported_; }
    /// Every problem found: diagnostics().size() + unreported().
    size_t count() const { return diagnostics_.size() + unreported_; }

private:
    struct Capped {
        std::vector<Diagnostic> kept;
        size_t unreported;
    };
    static Capped capped(std::vector<Diagnostic> diagnostics, size_t unreported);
    explicit ModelError(Capped&& c);
    std::vector<Diagnostic> diagnostics_;
    size_t unreported_;
};

/// Collects diagnostics and throws them together. Past kMaxReportedProblems it
/// only counts them.
class DiagnosticList {
public:
    void add(SourceLocation where, std::string element, std::string message);
    /// A ModelError's problems, and its count of unreported ones.
    void add(const ModelError& e);
    bool empty() const { return size() == 0; }
    /// Every problem added, kept or only counted.
    size_t size() const { return items_.size() + unreported_; }
    /// Throws ModelError if anything was added.
    void throwIfAny() const;

private:
    std::vector<Diagnostic> items_;
    size_t unreported_ = 0;
};

}  // namespace sinew
