#include "analysis/pose_grid.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/model.h"
#include "spec/model_error.h"

namespace sinew {

size_t PoseGrid::size() const {
    size_t n = 1;
    for (const auto& a : axes) n *= a.values.size();  // bounded by makePoseGrid
    return n;
}

void PoseGrid::pose(size_t index, std::vector<double>& q) const {
    q = base;
    for (size_t k = axes.size(); k-- > 0;) {
        const auto& a = axes[k];
        q[a.coordinate] = a.values[index % a.values.size()];
        index /= a.values.size();
    }
}

std::vector<double> rangeValues(double from, double to, double step, size_t maxCount) {
    if (!std::isfinite(from) || !std::isfinite(to) || !std::isfinite(step))
        throw std::invalid_argument("FROM, TO and STEP must be finite numbers");
    if (from == to) return {from};
    if (step == 0.0 || (to - from) * step < 0.0)
        throw std::invalid_argument("STEP must be non-zero and go from FROM towards TO");
    const double count = std::floor((to - from) / step + 1e-9) + 1.0;
    if (count > static_cast<double>(maxCount)) throw std::invalid_argument("too many values in the range");
    std::vector<double> v;
    for (size_t i = 0; i < static_cast<size_t>(count); ++i) v.push_back(from + static_cast<double>(i) * step);
    return v;
}

namespace {

double parseNumber(const std::string& text, const std::string& item) {
    size_t used = 0;
    double v = 0;
    try {
        v = std::stod(text, &used);
    } catch (const std::exception&) {
        used = 0;
    }
    while (used < text.size() && text[used] == ' ') ++used;
    if (text.empty() || used != text.size() || !std::isfinite(v))
        throw ModelError(SourceLocation{}, "", "'" + item + "': '" + text + "' is not a finite number");
    return v;
}

std::pair<int, std::string> splitAssignment(const Model& model, const std::string& item, bool varying) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
        throw ModelError(SourceLocation{}, "", "'" + item + "': expected COORD=" + (varying ? "FROM:TO:STEP" : "VALUE"));
    const int c = model.coordinateIndex(item.substr(0, eq));
    if (varying && model.coordinates()[c].locked)
        throw ModelError(SourceLocation{}, "coordinate '" + model.coordinates()[c].name + "'",
                         "is locked and cannot be varied");
    return {c, item.substr(eq + 1)};
}

}  // namespace

PoseGrid makePoseGrid(const Model& model, const std::vector<std::string>& vary, const std::vector<std::string>& set) {
    PoseGrid grid;
    grid.base = model.defaultPose();
    const auto& coords = model.coordinates();
    for (const auto& item : set) {
        auto [c, text] = splitAssignment(model, item, false);
        grid.base[c] = fromDisplayUnits(coords[c].motion, parseNumber(text, item));
    }
    for (const auto& item : vary) {
        auto [c, text] = splitAssignment(model, item, true);
        for (const auto& a : grid.axes)
            if (a.coordinate == c)
                throw ModelError(SourceLocation{}, "coordinate '" + coords[c].name + "'", "is varied twice");
        PoseGrid::Axis axis;
        axis.coordinate = c;
        std::vector<double> display;
        if (text.find(':') != std::string::npos) {
            const size_t a = text.find(':'), b = text.find(':', a + 1);
            if (b == std::string::npos)
                throw ModelError(SourceLocation{}, "", "'" + item + "': expected COORD=FROM:TO:STEP");
            try {
                display = rangeValues(parseNumber(text.substr(0, a), item), parseNumber(text.substr(a + 1, b - a - 1), item),
                                      parseNumber(text.substr(b + 1), item));
            } catch (const std::invalid_argument& e) {
                throw ModelError(SourceLocation{}, "", "'" + item + "': " + e.what());
            }
        } else {
            size_t start = 0;
            while (start <= text.size()) {
                size_t comma = text.find(',', start);
                if (comma == std::string::npos) comma = text.size();
                display.push_back(parseNumber(text.substr(start, comma - start), item));
                start = comma + 1;
            }
        }
        for (double v : display) axis.values.push_back(fromDisplayUnits(coords[c].motion, v));
        grid.axes.push_back(std::move(axis));
    }
    // The grid's size, checked before anything is allocated for it (a product
    // of axes can overflow size_t).
    double poses = 1;
    for (const auto& a : grid.axes) poses *= static_cast<double>(a.values.size());
    if (poses > static_cast<double>(kMaxPoses))
    {
        char buf[160];
        std::snprintf(buf, sizeof buf, "the grid has %.4g poses; the limit is %zu: use fewer or coarser --vary axes",
                      poses, kMaxPoses);
        throw ModelError(SourceLocation{}, "", buf);
    }
    // Every pose of the grid must be reachable: check the extremes of each axis.
    std::vector<double> q = grid.base;
    model.checkPose(q);
    for (const auto& a : grid.axes) {
        for (double v : a.values) {
            q = grid.base;
            q[a.coordinate] = v;
            model.checkPose(q);
        }
    }
    return grid;
}

}  // namespace sinew
