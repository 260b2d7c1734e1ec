#include "sto_writer.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <stdexcept>
#include <vector>

#include "table/table.h"

namespace sinew {

namespace {

// OpenSim's MuscleAnalysis storage names for the sweep's muscle quantities.
const std::map<std::string, std::string>& knownQuantities() {
    static const std::map<std::string, std::string> names = {
        {"mt_length", "Length"},
        {"fiber_length", "FiberLength"},
        {"normalized_fiber_length", "NormalizedFiberLength"},
        {"pennation_angle", "PennationAngle"},
        {"tendon_length", "TendonLength"},
        {"active_fiber_force", "ActiveFiberForce"},
        {"passive_fiber_force", "PassiveFiberForce"},
        {"tendon_force", "TendonForce"},
        {"moment_arm", "MomentArm"},
        {"moment", "Moment"},
    };
    return names;
}

// snake_case (or any punctuation) to CamelCase, the style of OpenSim's names.
std::string camelCase(const std::string& s) {
    std::string out;
    bool upper = true;
    for (unsigned char c : s) {
        if (std::isalnum(c)) {
            out += upper ? static_cast<char>(std::toupper(c)) : static_cast<char>(c);
            upper = false;
        } else {
            upper = true;
        }
    }
    return out.empty() ? "Quantity" : out;
}

// A name that is safe both in a file name and as a tab-separated column label.
std::string safeName(const std::string& s) {
    std::string out;
    for (unsigned char c : s) out += (std::isalnum(c) || c == '_' || c == '-' || c == '.') ? static_cast<char>(c) : '_';
    return out.empty() ? "_" : out;
}

std::string number(double v) {
    if (std::isnan(v)) return "NaN";  // what OpenSim writes and reads for a missing value
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.10g", v);  // as the csv writer: sub-micrometre for lengths in m
    return buf;
}

bool exists(const std::string& p) {
    struct stat st;
    return ::lstat(p.c_str(), &st) == 0;
}

// One file to write: its rows go to `temp`, which is renamed over `target` at the end.
struct Output {
    std::string target, temp, backup;
    bool renamed = false;
};

// A rectangular block of numbers for one .sto file.
struct Block {
    std::string target;       // DIR/NAME_<Quantity>.sto
    std::string name;         // first header line: the file name without extension
    std::vector<std::string> labels;
    size_t rows = 0;
    std::function<double(size_t row, size_t col)> value;  // col 0 is the first (x) column
};

void writeBlock(std::ostream& out, const Block& b) {
    // OpenSim's legacy storage header (Storage::print). nColumns counts the first column.
    out << b.name << "\nversion=1\nnRows=" << b.rows << "\nnColumns=" << b.labels.size()
        << "\ninDegrees=yes\nendheader\n";
    for (size_t c = 0; c < b.labels.size(); ++c) out << (c ? "\t" : "") << b.labels[c];
    out << '\n';
    for (size_t r = 0; r < b.rows; ++r) {
        for (size_t c = 0; c < b.labels.size(); ++c) out << (c ? "\t" : "") << number(b.value(r, c));
        out << '\n';
    }
}

// Writes every block to a temporary file, then renames them all. If anything
// fails, the temporaries are removed and the files renamed so far are undone:
// a new file is removed, a replaced one is restored from a hard-link backup.
void writeAll(const std::vector<Block>& blocks, const std::string& path) {
    const std::string pid = std::to_string(::getpid());
    std::vector<Output> outs(blocks.size());
    auto cleanUp = [&outs](bool undoRenames) {
        for (auto& o : outs) {
            if (o.renamed && undoRenames) {
                if (!o.backup.empty()) std::rename(o.backup.c_str(), o.target.c_str());
                else std::remove(o.target.c_str());
            }
            if (!o.temp.empty() && !o.renamed) std::remove(o.temp.c_str());
            if (!o.backup.empty()) std::remove(o.backup.c_str());
        }
    };
    try {
        for (size_t i = 0; i < blocks.size(); ++i) {
            Output& o = outs[i];
            o.target = blocks[i].target;
            o.temp = o.target + ".tmp." + pid;
            std::ofstream out(o.temp, std::ios::binary | std::ios::trunc);
            if (!out)
                throw std::runtime_error("cannot write '" + path + "': cannot create " + o.temp + " (" +
                                         std::strerror(errno) + ")");
            writeBlock(out, blocks[i]);
            out.close();
            if (!out) throw std::runtime_error("cannot write '" + path + "': write to " + o.temp + " failed");
        }
        for (auto& o : outs) {
            if (exists(o.target)) {
                const std::string backup = o.target + ".bak." + pid;
                if (::link(o.target.c_str(), backup.c_str()) == 0) o.backup = backup;
            }
            if (std::rename(o.temp.c_str(), o.target.c_str()) != 0)
                throw std::runtime_error("cannot write '" + path + "': cannot rename " + o.temp + " to " + o.target +
                                         " (" + std::strerror(errno) + ")");
            o.renamed = true;
        }
    } catch (...) {
        cleanUp(true);
        throw;
    }
    cleanUp(false);
}

// DIR/NAME for DIR/NAME.sto (any case of the extension); the whole path otherwise.
std::string basePath(const std::string& path) {
    const auto slash = path.find_last_of('/');
    const auto dot = path.find_last_of('.');
    if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
        std::string ext = path.substr(dot);
        for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        if (ext == ".sto") return path.substr(0, dot);
    }
    return path;
}

std::string fileStem(const std::string& target) {
    const auto slash = target.find_last_of('/');
    std::string name = slash == std::string::npos ? target : target.substr(slash + 1);
    return name.substr(0, name.size() - 4);  // ".sto"
}

}  // namespace

std::string StoWriter::quantityName(const std::string& column) {
    const auto colon = column.find(':');
    const std::string base = column.substr(0, colon);
    const auto known = knownQuantities().find(base);
    std::string name = known != knownQuantities().end() ? known->second : camelCase(base);
    if (colon != std::string::npos) name += "_" + safeName(column.substr(colon + 1));
    return name;
}

void StoWriter::write(const Table& t, const std::string& path) const {
    // Every file says inDegrees=yes: the numbers as people read them, columns
    // stored in radians (Table::Column::unit) in degrees.
    std::vector<double> scale(t.numColumns());
    for (size_t c = 0; c < t.numColumns(); ++c) scale[c] = displayScaleOf(t.column(c).unit);
    const auto shown = [&t, &scale](size_t r, size_t c) {
        const double v = t.number(r, c);
        return scale[c] == 1.0 ? v : v * scale[c];
    };
    const std::string base = basePath(path);
    const int muscleCol = t.findColumn("muscle");
    const int poseCol = t.findColumn("pose");
    std::vector<Block> blocks;

    if (muscleCol < 0 || !t.column(muscleCol).isText) {
        // Not a sweep: the table as it is, its first column playing OpenSim's time.
        Block b;
        b.target = base + ".sto";
        b.name = fileStem(b.target);
        b.rows = t.numRows();
        for (size_t c = 0; c < t.numColumns(); ++c) {
            if (t.column(c).isText)
                throw PluginError("cannot write '" + path + "': column '" + t.column(c).name +
                                  "' holds text, which a .sto file cannot (only numbers, or a sweep with a 'muscle' column)");
            b.labels.push_back(safeName(t.column(c).name));
        }
        if (b.labels.empty()) throw PluginError("cannot write '" + path + "': the table has no columns");
        b.value = shown;
        blocks.push_back(std::move(b));
        writeAll(blocks, path);
        return;
    }
    if (poseCol < 0 || t.column(poseCol).isText || poseCol > muscleCol)
        throw PluginError("cannot write '" + path + "': a sweep table needs a number column 'pose' before 'muscle'");

    // Coordinates: the number columns between pose and muscle; quantities: those after muscle.
    std::vector<size_t> coords, quantities;
    for (size_t c = poseCol + 1; c < static_cast<size_t>(muscleCol); ++c)
        if (!t.column(c).isText) coords.push_back(c);
    for (size_t c = muscleCol + 1; c < t.numColumns(); ++c)
        if (!t.column(c).isText) quantities.push_back(c);

    // Poses and muscles in order of first appearance; cell[pose][muscle] is a table row.
    constexpr size_t kNone = static_cast<size_t>(-1);
    std::map<double, size_t> poseIndex;
    std::map<std::string, size_t> muscleIndex;
    std::vector<size_t> poseRow;  // first row of each pose, for its coordinates
    std::vector<std::string> muscles;
    for (size_t r = 0; r < t.numRows(); ++r) {
        if (poseIndex.emplace(t.number(r, poseCol), poseRow.size()).second) poseRow.push_back(r);
        if (muscleIndex.emplace(t.text(r, muscleCol), muscles.size()).second) muscles.push_back(t.text(r, muscleCol));
    }
    const size_t np = poseRow.size(), nm = muscles.size();
    std::vector<size_t> cell(np * nm, kNone);
    for (size_t r = 0; r < t.numRows(); ++r) {
        size_t& slot = cell[poseIndex[t.number(r, poseCol)] * nm + muscleIndex[t.text(r, muscleCol)]];
        if (slot != kNone)
            throw PluginError("cannot write '" + path + "': rows " + std::to_string(slot) + " and " +
                              std::to_string(r) + " are both pose " + number(t.number(r, poseCol)) + ", muscle '" +
                              t.text(r, muscleCol) + "'");
        slot = r;
    }

    // The first column plays OpenSim's time: it must increase or decrease
    // strictly, so it is the swept coordinate only when exactly one coordinate
    // varies and does so monotonically; otherwise (a grid over several
    // coordinates, or a single pose) it is the pose index, and
    // NAME_Coordinates.sto maps each pose to its coordinates.
    int swept = -1, varying = 0;
    for (size_t c : coords) {
        bool varies = false, up = true, down = true;
        for (size_t p = 1; p < np; ++p) {
            const double a = shown(poseRow[p - 1], c), b = shown(poseRow[p], c);
            varies = varies || a != b;
            up = up && b > a;
            down = down && b < a;
        }
        if (!varies) continue;
        if (++varying == 1 && (up || down)) swept = static_cast<int>(c);
    }
    if (varying != 1) swept = -1;
    const size_t xCol = swept >= 0 ? static_cast<size_t>(swept) : static_cast<size_t>(poseCol);
    const std::string xLabel = safeName(t.column(xCol).name);

    std::vector<std::string> muscleLabels;
    for (const auto& m : muscles) muscleLabels.push_back(safeName(m));

    std::map<std::string, std::string> fileColumn;  // quantity file -> the column it came from
    auto addBlock = [&](const std::string& quantity, const std::string& from, Block b) {
        b.target = base + "_" + quantity + ".sto";
        b.name = fileStem(b.target);
        b.rows = np;
        const auto [it, fresh] = fileColumn.emplace(quantity, from);
        if (!fresh)
            throw PluginError("cannot write '" + path + "': columns '" + it->second + "' and '" + from +
                              "' would both be written to " + b.target);
        blocks.push_back(std::move(b));
    };

    {
        Block b;
        b.labels = {"pose"};
        for (size_t c : coords) b.labels.push_back(safeName(t.column(c).name));
        b.value = [&shown, &poseRow, &coords, poseCol](size_t p, size_t c) {
            return shown(poseRow[p], c == 0 ? static_cast<size_t>(poseCol) : coords[c - 1]);
        };
        addBlock("Coordinates", "pose and the coordinates", std::move(b));
    }
    for (size_t q : quantities) {
        Block b;
        b.labels = {xLabel};
        b.labels.insert(b.labels.end(), muscleLabels.begin(), muscleLabels.end());
        b.value = [&shown, &poseRow, &cell, nm, xCol, q](size_t p, size_t c) {
            if (c == 0) return shown(poseRow[p], xCol);
            const size_t r = cell[p * nm + c - 1];
            return r == kNone ? NAN : shown(r, q);  // a muscle missing at this pose
        };
        addBlock(quantityName(t.column(q).name), t.column(q).name, std::move(b));
    }
    writeAll(blocks, path);
}

}  // namespace sinew
