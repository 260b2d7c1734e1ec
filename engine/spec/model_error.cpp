#include "spec/model_error.h"

#include <cstdio>

namespace sinew {

std::string printable(const std::string& text) {
    std::string out;
    out.reserve(text.size());
    for (const char ch : text) {
        const auto c = static_cast<unsigned char>(ch);
        if (c < 0x20 || c == 0x7F) {
            char code[8];
            std::snprintf(code, sizeof code, "\\x%02X", c);
            out += code;
        } else {
            out += ch;
        }
    }
    return out;
}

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

std::string joined(const std::vector<Diagnostic>& ds, size_t unreported) {
    std::string s;
    for (const auto& d : ds) {
        if (!s.empty()) s += '\n';
        s += d.str();
    }
    if (unreported > 0)
        s += "\n... and " + std::to_string(unreported) + " more problem" + (unreported == 1 ? "" : "s") +
             " (only the first " + std::to_string(ds.size()) + " are shown)";
    return s;
}

}  // namespace

// The first kMaxReportedProblems; the others are added to the count.
ModelError::Capped ModelError::capped(std::vector<Diagnostic> ds, size_t unreported) {
    if (ds.size() > kMaxReportedProblems) {
        unreported += ds.size() - kMaxReportedProblems;
        ds.resize(kMaxReportedProblems);
        ds.shrink_to_fit();
    }
    return {std::move(ds), unreported};
}

ModelError::ModelError(std::vector<Diagnostic> diagnostics, size_t unreported)
    : ModelError(capped(std::move(diagnostics), unreported)) {}

ModelError::ModelError(Capped&& c)
    : std::runtime_error(joined(c.kept, c.unreported)), diagnostics_(std::move(c.kept)), unreported_(c.unreported) {}

ModelError::ModelError(SourceLocation where, std::string element, std::string message)
    : ModelError(std::vector<Diagnostic>{{std::move(where), std::move(element), std::move(message)}}) {}

void DiagnosticList::add(SourceLocation where, std::string element, std::string message) {
    if (items_.size() < kMaxReportedProblems)
        items_.push_back({std::move(where), std::move(element), std::move(message)});
    else
        ++unreported_;
}

void DiagnosticList::add(const ModelError& e) {
    for (const auto& d : e.diagnostics()) add(d.where, d.element, d.message);
    unreported_ += e.unreported();
}

void DiagnosticList::throwIfAny() const {
    if (!empty()) throw ModelError(items_, unreported_);
}

}  // namespace sinew
