// Errors in user input (model files, plans, command-line values).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew {

/// One problem found in a model: where, which element, what is wrong.
struct Diagnostic {
    SourceLocation where;
    std::string element;   ///< e.g. "muscle 'soleus_r'", may be empty
    std::string message;   ///< e.g. "tendon_slack_length must be > 0, got -0.2"

    /// "model.yaml:212: muscle 'soleus_r': tendon_slack_length must be > 0, got -0.2"
    std::string str() const;
};

/// Thrown for bad input; holds every problem found in one pass.
/// what() is the diagnostics joined by newlines.
class ModelError : public std::runtime_error {
public:
    explicit ModelError(std::vector<Diagnostic> diagnostics);
    ModelError(SourceLocation where, std::string element, std::string message);
    const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }

private:
    std::vector<Diagnostic> diagnostics_;
};

/// Collects diagnostics and throws them together.
class DiagnosticList {
public:
    void add(SourceLocation where, std::string element, std::string message);
    bool empty() const { return items_.empty(); }
    size_t size() const { return items_.size(); }
    /// Throws ModelError if anything was added.
    void throwIfAny() const;

private:
    std::vector<Diagnostic> items_;
};

}  // namespace sinew
