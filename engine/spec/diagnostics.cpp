#include "spec/diagnostics.h"

#include <iostream>

namespace sinew {

void DiagnosticPolicy::warning(const Diagnostic& d) const {
    if (warningsAsErrors_) error(d);
    if (onWarning_)
        onWarning_(d);
    else
        printWarning(std::cerr, d);
}

void DiagnosticPolicy::warning(SourceLocation where, std::string element, std::string message) const {
    warning(Diagnostic{std::move(where), std::move(element), std::move(message)});
}

void DiagnosticPolicy::error(const Diagnostic& d) const {
    if (onError_) onError_(d);
    throw ModelError(std::vector<Diagnostic>{d});
}

void DiagnosticPolicy::error(SourceLocation where, std::string element, std::string message) const {
    error(Diagnostic{std::move(where), std::move(element), std::move(message)});
}

DiagnosticPolicy DiagnosticPolicy::collecting(std::vector<Diagnostic>& warnings) {
    DiagnosticPolicy p;
    p.setActionForWarnings([&warnings](const Diagnostic& d) { warnings.push_back(d); });
    return p;
}

DiagnosticPolicy DiagnosticPolicy::quiet() {
    DiagnosticPolicy p;
    p.setActionForWarnings([](const Diagnostic&) {});
    return p;
}

void DiagnosticPolicy::printWarning(std::ostream& out, const Diagnostic& d) {
    out << "warning: " << d.str() << '\n';
}

}  // namespace sinew
