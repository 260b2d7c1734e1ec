#include "table/storage_file.h"

#include <cmath>
#include <ostream>
#include <stdexcept>
#include <vector>

#include "util/atomic_file.h"

namespace sinew {

void writeStorageFile(const Table& table, const std::string& path, const std::string& name,
                      const std::function<bool(size_t)>& isAngle) {
    std::vector<double> scale(table.numColumns(), 1.0);
    bool degrees = static_cast<bool>(isAngle);
    for (size_t c = 0; c < table.numColumns(); ++c) {
        if (table.column(c).isText) continue;
        scale[c] = isAngle && isAngle(c) ? 180.0 / M_PI : displayScaleOf(table.column(c).unit);
        degrees = degrees || scale[c] != 1.0;
    }
    writeFileAtomically(path, [&](std::ostream& out) {
        out << name << "\nversion=1\nnRows=" << table.numRows() << "\nnColumns=" << table.numColumns()
            << "\ninDegrees=" << (degrees ? "yes" : "no") << "\nendheader\n";
        for (size_t c = 0; c < table.numColumns(); ++c) out << (c ? "\t" : "") << table.column(c).name;
        out << '\n';
        for (size_t r = 0; r < table.numRows(); ++r) {
            for (size_t c = 0; c < table.numColumns(); ++c) {
                if (c) out << '\t';
                if (table.column(c).isText) {
                    out << table.text(r, c);
                    continue;
                }
                double v = table.number(r, c);
                if (scale[c] != 1.0) v *= scale[c];
                out << formatExact(v);
            }
            out << '\n';
        }
    });
}

void writeMotionFile(const std::string& path, const std::vector<std::string>& coordinates,
                     const std::vector<bool>& rotational, const std::vector<double>& time,
                     const std::vector<std::vector<double>>& values) {
    if (rotational.size() != coordinates.size() || values.size() != time.size())
        throw std::invalid_argument("writeMotionFile: one rotational flag per coordinate and one row per time");
    Table t;
    t.addNumberColumn("time", "s");
    for (size_t j = 0; j < coordinates.size(); ++j) t.addNumberColumn(coordinates[j], rotational[j] ? "rad" : "m");
    for (size_t i = 0; i < time.size(); ++i) {
        if (values[i].size() != coordinates.size())
            throw std::invalid_argument("writeMotionFile: row " + std::to_string(i) + " has " +
                                        std::to_string(values[i].size()) + " values for " +
                                        std::to_string(coordinates.size()) + " coordinates");
        const size_t row = t.appendRows();
        t.set(row, 0, time[i]);
        for (size_t j = 0; j < coordinates.size(); ++j) t.set(row, j + 1, values[i][j]);
    }
    writeStorageFile(t, path, "Coordinates");
}

}  // namespace sinew
