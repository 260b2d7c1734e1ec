#include "motion/marker_file.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "motion/number_text.h"
#include "spec/model_error.h"

namespace sinew {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Fields of a line. TRC rows are tab-separated and an empty field between two
// tabs is a missing entry, so tabs split exactly (TRCFileAdapter's "\t\r");
// a line without tabs is split at runs of spaces.
std::vector<std::string> fields(std::string line) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::vector<std::string> out;
    if (line.find('\t') != std::string::npos) {
        size_t start = 0;
        for (size_t i = 0; i <= line.size(); ++i)
            if (i == line.size() || line[i] == '\t') {
                std::string f = line.substr(start, i - start);
                const size_t a = f.find_first_not_of(" \r");
                f = a == std::string::npos ? "" : f.substr(a, f.find_last_not_of(" \r") - a + 1);
                out.push_back(std::move(f));
                start = i + 1;
            }
        return out;
    }
    size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && (line[i] == ' ' || line[i] == '\r')) ++i;
        const size_t start = i;
        while (i < line.size() && line[i] != ' ' && line[i] != '\r') ++i;
        if (i > start) out.push_back(line.substr(start, i - start));
    }
    return out;
}

std::vector<std::string> nonEmpty(std::vector<std::string> v) {
    v.erase(std::remove(v.begin(), v.end(), std::string()), v.end());
    return v;
}

std::string formatTime(double t) {
    std::ostringstream o;
    o.precision(10);
    o << t;
    return o.str();
}

bool isNaNText(const std::string& s) {
    std::string t = s;
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
    return t == "nan" || t == "-nan" || t == "+nan";
}

}  // namespace

bool MarkerTrajectories::isMissing(size_t frame, size_t marker) const {
    const auto& p = position(frame, marker);
    return std::isnan(p[0]) || std::isnan(p[1]) || std::isnan(p[2]);
}

int MarkerTrajectories::findMarker(const std::string& name) const {
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
    return -1;
}

MarkerTrajectories readMarkerFile(const std::string& path, const DiagnosticPolicy& diagnostics) {
    std::ifstream in(path);
    if (!in) throw ModelError({path, 0}, "", "cannot open the marker file");
    MarkerTrajectories m;
    m.file = path;
    std::string line;
    int lineNumber = 0;
    auto fail = [&](const std::string& message) { throw ModelError({path, lineNumber}, "", message); };
    auto next = [&]() {
        if (!std::getline(in, line)) {
            ++lineNumber;
            fail("the file ends inside the TRC header (5 lines: PathFileType, metadata keys, values, "
                 "marker names, X/Y/Z labels)");
        }
        ++lineNumber;
    };

    next();
    const std::vector<std::string> first = fields(line);
    if (first.empty() || first[0] != "PathFileType")
        fail("not a .trc file: the first line must start with 'PathFileType', got '" +
             printable(first.empty() ? std::string() : first[0]) + "'");

    next();
    const int keysLine = lineNumber;
    const std::vector<std::string> keys = nonEmpty(fields(line));
    next();
    const std::vector<std::string> values = nonEmpty(fields(line));
    if (keys.size() != values.size())
        fail("the header has " + std::to_string(keys.size()) + " metadata keys (line " + std::to_string(keysLine) +
             ") but " + std::to_string(values.size()) + " values");
    std::map<std::string, std::string> meta;
    for (size_t i = 0; i < keys.size(); ++i) meta[keys[i]] = values[i];
    auto number = [&](const char* key, bool required, double fallback) {
        const auto it = meta.find(key);
        if (it == meta.end()) {
            if (required) fail(std::string("the header has no '") + key + "' (keys on line " +
                               std::to_string(keysLine) + ")");
            return fallback;
        }
        double v;
        if (!parseNumberText(it->second, v) || !std::isfinite(v))
            fail(std::string(key) + ": expected a number, got '" + printable(it->second) + "'");
        return v;
    };
    const double numMarkersValue = number("NumMarkers", true, 0);
    if (numMarkersValue < 0 || numMarkersValue != std::floor(numMarkersValue))
        fail("NumMarkers must be a whole number >= 0, got '" + meta["NumMarkers"] + "'");
    const size_t numMarkers = static_cast<size_t>(numMarkersValue);
    const double numFrames = number("NumFrames", false, -1);
    m.dataRate = number("DataRate", false, 0);
    if (meta.find("Units") == meta.end()) fail("the header has no 'Units'");
    m.units = meta["Units"];
    double toMetres = 1;
    if (m.units == "mm") toMetres = 1e-3;
    else if (m.units == "m") toMetres = 1;
    else fail("Units must be mm or m, got '" + printable(m.units) + "'");
    const int valuesLine = lineNumber;

    next();
    std::vector<std::string> labels = nonEmpty(fields(line));
    if (labels.size() < 2 || labels[0] != "Frame#" || labels[1] != "Time")
        fail("the column labels must start with 'Frame#' and 'Time'");
    labels.erase(labels.begin(), labels.begin() + 2);
    if (labels.size() != numMarkers)
        fail(std::to_string(labels.size()) + " marker names, but NumMarkers (line " + std::to_string(valuesLine) +
             ") says " + std::to_string(numMarkers));
    for (size_t i = 0; i < labels.size(); ++i)
        for (size_t j = 0; j < i; ++j)
            if (labels[i] == labels[j]) fail("marker '" + printable(labels[i]) + "' appears twice");
    m.names = labels;

    next();
    const std::vector<std::string> xyz = nonEmpty(fields(line));
    if (xyz.size() != 3 * numMarkers)
        fail("expected " + std::to_string(3 * numMarkers) + " X/Y/Z labels (three per marker), got " +
             std::to_string(xyz.size()));
    for (size_t i = 0; i < numMarkers; ++i) {
        const char* letters = "XYZ";
        for (size_t k = 0; k < 3; ++k) {
            const std::string expected = letters[k] + std::to_string(i + 1);
            if (xyz[3 * i + k] != expected)
                fail("expected the label '" + expected + "' for marker '" + m.names[i] + "', got '" +
                     printable(xyz[3 * i + k]) + "'");
        }
    }

    const size_t width = 2 + 3 * numMarkers;
    while (std::getline(in, line)) {
        ++lineNumber;
        std::vector<std::string> row = fields(line);
        if (nonEmpty(row).empty()) continue;
        // Trailing tabs (empty fields past the last marker) are harmless.
        while (row.size() > width && row.back().empty()) row.pop_back();
        if (row.size() != width)
            fail("a row of " + std::to_string(row.size()) + " fields, but the header's " + std::to_string(numMarkers) +
                 " markers need " + std::to_string(width) + " (Frame#, Time, X/Y/Z per marker)");
        double frame, t;
        if (!parseNumberText(row[0], frame) || frame != std::floor(frame))
            fail("Frame#: expected a whole number, got '" + printable(row[0]) + "'");
        if (!parseNumberText(row[1], t) || !std::isfinite(t))
            fail("Time: expected a finite number, got '" + printable(row[1]) + "'");
        if (!m.time.empty() && !(t > m.time.back()))
            fail("time must increase from frame to frame: " + row[1] + " s after " +
                 formatTime(m.time.back()) + " s (line " + std::to_string(m.lines.back()) + ")");
        for (size_t i = 0; i < numMarkers; ++i) {
            std::array<double, 3> p{kNaN, kNaN, kNaN};
            bool missing = false;
            for (size_t k = 0; k < 3; ++k) {
                const std::string& s = row[2 + 3 * i + k];
                if (s.empty() || isNaNText(s)) {
                    missing = true;
                    continue;
                }
                if (!parseNumberText(s, p[k]) || !std::isfinite(p[k]))
                    fail("marker '" + m.names[i] + "' " + "XYZ"[k] + ": expected a number, got '" + printable(s) + "'");
                p[k] *= toMetres;
            }
            if (missing) p = {kNaN, kNaN, kNaN};
            m.positions.push_back(p);
        }
        m.time.push_back(t);
        m.frameNumbers.push_back(static_cast<int>(frame));
        m.lines.push_back(lineNumber);
    }
    if (m.time.empty()) fail("no frames of data after the header");
    if (numFrames >= 0 && static_cast<size_t>(numFrames) != m.time.size())
        diagnostics.warning({path, valuesLine}, "",
                            "the header says NumFrames=" + meta["NumFrames"] + " but the file has " +
                                std::to_string(m.time.size()) + " frames (Sinew reads them all)");
    return m;
}

void findFrameRange(const MarkerTrajectories& markers, double startTime, double endTime, size_t& first,
                    size_t& last) {
    if (markers.time.empty()) throw std::invalid_argument("findFrameRange: the marker data has no frames");
    if (startTime > endTime)
        throw std::invalid_argument("findFrameRange: the start time " + std::to_string(startTime) +
                                    " s is after the end time " + std::to_string(endTime) + " s");
    const size_t n = markers.time.size();
    first = 0;
    for (size_t i = n; i-- > 0;)
        if (markers.time[i] <= startTime) {
            first = i;
            break;
        }
    last = n - 1;
    for (size_t i = first; i < n; ++i)
        if (markers.time[i] >= endTime) {
            last = i;
            break;
        }
}

MarkerTrajectories averageFrames(const MarkerTrajectories& markers, double startTime, double endTime,
                                 double threshold, const DiagnosticPolicy& diagnostics) {
    size_t first, last;
    findFrameRange(markers, startTime, endTime, first, last);
    MarkerTrajectories out;
    out.names = markers.names;
    out.time = {markers.time[first]};
    out.frameNumbers = {markers.frameNumbers[first]};
    out.dataRate = markers.dataRate;
    out.units = markers.units;
    out.file = markers.file;
    out.lines = {markers.lines[first]};
    const size_t n = markers.numMarkers();
    out.positions.assign(n, {kNaN, kNaN, kNaN});
    const std::string frames = "frames " + std::to_string(markers.frameNumbers[first]) + " to " +
                               std::to_string(markers.frameNumbers[last]);
    for (size_t i = 0; i < n; ++i) {
        std::array<double, 3> sum{0, 0, 0}, lo, hi;
        lo.fill(std::numeric_limits<double>::infinity());
        hi.fill(-std::numeric_limits<double>::infinity());
        int count = 0;
        for (size_t f = first; f <= last; ++f) {
            if (markers.isMissing(f, i)) continue;
            const auto& p = markers.position(f, i);
            for (int k = 0; k < 3; ++k) {
                sum[k] += p[k];
                lo[k] = std::min(lo[k], p[k]);
                hi[k] = std::max(hi[k], p[k]);
            }
            ++count;
        }
        if (count > 0)
            for (int k = 0; k < 3; ++k) out.positions[i][k] = sum[k] / count;
        if (threshold > 0) {
            const SourceLocation where{markers.file, markers.lines[first]};
            if (count == 0) {
                diagnostics.warning(where, "marker '" + markers.names[i] + "'", "missing in " + frames);
            } else {
                const double range = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]});
                if (range > threshold)
                    diagnostics.warning(where, "marker '" + markers.names[i] + "'",
                                        "moves " + std::to_string(range) + " m over " + frames +
                                            " (threshold " + std::to_string(threshold) + " m)");
            }
        }
    }
    return out;
}

}  // namespace sinew
