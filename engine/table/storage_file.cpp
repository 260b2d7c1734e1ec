#include "table/storage_file.h"

#include <cmath>
#include <ostream>

#include "util/atomic_file.h"

namespace sinew {

void writeStorageFile(const Table& table, const std::string& path, const std::string& name,
                      const std::function<bool(size_t)>& isAngle) {
    writeFileAtomically(path, [&](std::ostream& out) {
        out << name << "\nversion=1\nnRows=" << table.numRows() << "\nnColumns=" << table.numColumns()
            << "\ninDegrees=" << (isAngle ? "yes" : "no") << "\nendheader\n";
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
                if (isAngle && isAngle(c)) v *= 180.0 / M_PI;
                out << formatExact(v);
            }
            out << '\n';
        }
    });
}

}  // namespace sinew
