#include "spec/model_error.h"

namespace sinew {

std::string Diagnostic::str() const {
    std::string s;
    if (!where.file.empty()) {
        s += where.file;
        if (where.line > 0) s += ":" + std::to_string(where.line);
        s += ": ";
    }
    if (!element.empty()) s += element + ": ";
    s += message;
    return s;
}

namespace {
std::string joined(const std::vector<Diagnostic>& ds) {
    std::string s;
    for (const auto& d : ds) {
        if (!s.empty()) s += '\n';
        s += d.str();
    }
    return s;
}
}  // namespace

ModelError::ModelError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(joined(diagnostics)), diagnostics_(std::move(diagnostics)) {}

ModelError::ModelError(SourceLocation where, std::string element, std::string message)
    : ModelError(std::vector<Diagnostic>{{std::move(where), std::move(element), std::move(message)}}) {}

void DiagnosticList::add(SourceLocation where, std::string element, std::string message) {
    items_.push_back({std::move(where), std::move(element), std::move(message)});
}

void DiagnosticList::throwIfAny() const {
    if (!items_.empty()) throw ModelError(items_);
}

}  // namespace sinew
