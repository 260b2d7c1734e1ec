#include "motion/motion_file.h"

#include <cmath>
#include <fstream>
#include <set>

#include "motion/number_text.h"
#include "spec/diagnostics.h"
#include "spec/model_error.h"

namespace sinew {
namespace {

std::string trimmed(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r");
    if (a == std::string::npos) return "";
    return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

bool endsWith(const std::string& s, const std::string& tail) {
    return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// Fields of a line: split at `separator` for CSV, else at runs of tabs and spaces.
std::vector<std::string> fields(const std::string& line, char separator) {
    std::vector<std::string> out;
    if (separator) {
        size_t start = 0;
        for (size_t i = 0; i <= line.size(); ++i)
            if (i == line.size() || line[i] == separator) {
                out.push_back(trimmed(line.substr(start, i - start)));
                start = i + 1;
            }
        return out;
    }
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
        const size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\t' && line[i] != '\r') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

}  // namespace

MotionTable readMotionFile(const std::string& path, const DiagnosticPolicy& diagnostics) {
    std::ifstream in(path);
    if (!in) throw ModelError({path, 0}, "", "cannot open the motion file");
    MotionTable m;
    m.file = path;
    const bool csv = endsWith(path, ".csv") || endsWith(path, ".CSV");
    const char separator = csv ? ',' : '\0';
    std::string line;
    int lineNumber = 0;
    auto fail = [&](const std::string& message) { throw ModelError({path, lineNumber}, "", message); };

    // The legacy header's counts (nColumns includes time), to compare with the data.
    long headerRows = -1, headerColumns = -1;
    int headerRowsLine = 0, headerColumnsLine = 0;
    if (!csv) {
        // Header: free text and key=value lines up to `endheader`.
        bool ended = false;
        while (std::getline(in, line)) {
            ++lineNumber;
            const std::string t = trimmed(line);
            if (t == "endheader") {
                ended = true;
                break;
            }
            const size_t eq = t.find('=');
            if (eq == std::string::npos) continue;
            const std::string key = trimmed(t.substr(0, eq)), value = trimmed(t.substr(eq + 1));
            if (key == "inDegrees") {
                if (value == "yes") m.inDegrees = true;
                else if (value == "no") m.inDegrees = false;
                else fail("inDegrees must be yes or no, got '" + value + "'");
            } else if (key == "nRows" || key == "nColumns") {
                char* end = nullptr;
                const long n = std::strtol(value.c_str(), &end, 10);
                // Only a count is compared; other text is free as the rest of the header is.
                if (!value.empty() && *end == '\0' && n >= 0) {
                    (key == "nRows" ? headerRows : headerColumns) = n;
                    (key == "nRows" ? headerRowsLine : headerColumnsLine) = lineNumber;
                }
            }
        }
        if (!ended) fail("no 'endheader' line: not an OpenSim .mot/.sto file");
    }

    // Column labels: the first non-blank line after the header.
    std::vector<std::string> labels;
    while (labels.empty() && std::getline(in, line)) {
        ++lineNumber;
        if (!trimmed(line).empty()) labels = fields(line, separator);
    }
    if (labels.empty()) fail("no column labels");
    m.labelLine = lineNumber;
    size_t timeColumn = labels.size();
    for (size_t j = 0; j < labels.size(); ++j)
        if (labels[j] == "time") timeColumn = j;
    if (timeColumn == labels.size()) fail("no 'time' column (labels: " + trimmed(line) + ")");
    std::set<std::string> seen;
    for (size_t j = 0; j < labels.size(); ++j) {
        if (labels[j].empty()) fail("column " + std::to_string(j + 1) + " has an empty label");
        if (!seen.insert(labels[j]).second) fail("column label '" + labels[j] + "' appears twice");
        if (j != timeColumn) m.labels.push_back(labels[j]);
    }

    while (std::getline(in, line)) {
        ++lineNumber;
        if (trimmed(line).empty()) continue;
        const std::vector<std::string> values = fields(line, separator);
        if (values.size() != labels.size())
            fail("a row of " + std::to_string(values.size()) + " values, but there are " +
                 std::to_string(labels.size()) + " column labels");
        std::vector<double> row;
        row.reserve(labels.size() - 1);
        for (size_t j = 0; j < values.size(); ++j) {
            double v;
            if (!parseNumberText(values[j], v) || !std::isfinite(v))
                fail("column '" + labels[j] + "': expected a finite number, got '" + values[j] + "'");
            if (j == timeColumn) {
                if (!m.time.empty() && v < m.time.back())
                    fail("time goes backwards (" + values[j] + " after " + std::to_string(m.time.back()) + ")");
                m.time.push_back(v);
            } else {
                row.push_back(v);
            }
        }
        m.rows.push_back(std::move(row));
        m.lines.push_back(lineNumber);
    }
    if (m.rows.empty()) fail("no rows of data");
    const auto disagree = [&](int line, const char* key, long header, size_t data, const char* what) {
        if (header < 0 || static_cast<size_t>(header) == data) return;
        const Diagnostic d{{path, line}, "",
                           std::string("the header says ") + key + "=" + std::to_string(header) + " but the file has " +
                               std::to_string(data) + " " + what + " (OpenSim would trust the header; Sinew reads all " +
                               std::to_string(data) + ")"};
        m.warnings.push_back(d.str());
        diagnostics.warning(d);
    };
    disagree(headerRowsLine, "nRows", headerRows, m.rows.size(), "rows of data");
    disagree(headerColumnsLine, "nColumns", headerColumns, labels.size(), "columns (time included)");
    return m;
}

std::string coordinateOfLabel(const std::string& label) {
    if (label.empty() || label[0] != '/') return label;
    // /jointset/<joint>/<coordinate>/value
    const size_t last = label.rfind('/');
    if (label.compare(last + 1, std::string::npos, "value") != 0 || last == 0) return "";
    const size_t before = label.rfind('/', last - 1);
    return label.substr(before + 1, last - before - 1);
}

}  // namespace sinew
