#include "csv_writer.h"

#include <cstdio>
#include <ostream>
#include <vector>

#include "table/table.h"
#include "util/atomic_file.h"

namespace sinew {

namespace {
// RFC 4180: quote a field that holds a comma, a quote or a line break.
std::string field(const std::string& s) {
    if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += (c == '"') ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}
}  // namespace

void CsvWriter::write(const Table& t, const std::string& path) const {
    // Numbers as people read them: columns stored in radians in degrees.
    std::vector<double> scale(t.numColumns());
    for (size_t c = 0; c < t.numColumns(); ++c) scale[c] = displayScaleOf(t.column(c).unit);
    writeFileAtomically(path, [&](std::ostream& out) {
        for (size_t c = 0; c < t.numColumns(); ++c) out << (c ? "," : "") << field(t.column(c).name);
        out << '\n';
        char buf[40];
        for (size_t r = 0; r < t.numRows(); ++r) {
            for (size_t c = 0; c < t.numColumns(); ++c) {
                if (c) out << ',';
                if (t.column(c).isText) {
                    out << field(t.text(r, c));
                } else {
                    const double v = t.number(r, c);
                    std::snprintf(buf, sizeof buf, "%.10g", scale[c] == 1.0 ? v : v * scale[c]);
                    out << buf;
                }
            }
            out << '\n';
        }
    });
}

}  // namespace sinew
