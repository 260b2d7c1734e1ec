#include "analysis/pose_grid.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "model/model.h"
#include "spec/model_error.h"

namespace sinew {

size_t PoseGrid::size() const {
    size_t n = 1;
    for (const auto& a : axes) n *= a.values.size();  // bounded by PoseGridBuilder::build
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
std::string coordinateElement(const Model& model, int c) { return "coordinate '" + model.coordinates()[c].name + "'"; }
}  // namespace

PoseGridBuilder::PoseGridBuilder(const Model& model) : model_(model) { grid_.base = model.defaultPose(); }

void PoseGridBuilder::checkIndex(int coordinate) const {
    const size_t n = model_.coordinates().size();
    if (coordinate < 0 || static_cast<size_t>(coordinate) >= n)
        throw std::invalid_argument("PoseGridBuilder: coordinate index " + std::to_string(coordinate) +
                                    " is not in [0, " + std::to_string(n) + ")");
}

PoseGridBuilder& PoseGridBuilder::set(int coordinate, double value) {
    checkIndex(coordinate);
    if (!std::isfinite(value))
        throw ModelError(SourceLocation{}, coordinateElement(model_, coordinate), "value is not finite");
    grid_.base[coordinate] = value;
    return *this;
}

PoseGridBuilder& PoseGridBuilder::vary(int coordinate, std::vector<double> values) {
    checkIndex(coordinate);
    const std::string element = coordinateElement(model_, coordinate);
    if (model_.coordinates()[coordinate].locked)
        throw ModelError(SourceLocation{}, element, "is locked and cannot be varied");
    for (const auto& a : grid_.axes)
        if (a.coordinate == coordinate) throw ModelError(SourceLocation{}, element, "is varied twice");
    if (values.empty()) throw ModelError(SourceLocation{}, element, "an axis needs at least one value");
    for (double v : values)
        if (!std::isfinite(v)) throw ModelError(SourceLocation{}, element, "value is not finite");
    grid_.axes.push_back({coordinate, std::move(values)});
    return *this;
}

PoseGridBuilder& PoseGridBuilder::varyRange(int coordinate, double from, double to, double step) {
    checkIndex(coordinate);
    std::vector<double> values;
    try {
        values = rangeValues(from, to, step);
    } catch (const std::invalid_argument& e) {
        throw ModelError(SourceLocation{}, coordinateElement(model_, coordinate), e.what());
    }
    return vary(coordinate, std::move(values));
}

PoseGridBuilder& PoseGridBuilder::varyEvenly(int coordinate, double from, double to, size_t count) {
    checkIndex(coordinate);
    if (count < 2)
        throw ModelError(SourceLocation{}, coordinateElement(model_, coordinate),
                         "evenly spaced values need a count of at least 2, got " + std::to_string(count));
    if (count > kMaxPoses)
        throw ModelError(SourceLocation{}, coordinateElement(model_, coordinate), "too many values in the range");
    std::vector<double> values;
    values.reserve(count);
    const int last = static_cast<int>(count - 1);
    for (int i = 0; i < static_cast<int>(count); ++i) values.push_back(from + (to - from) * i / last);
    return vary(coordinate, std::move(values));
}

PoseGrid PoseGridBuilder::build() const {
    // The grid's size, checked before anything is allocated for it (a product
    // of axes can overflow size_t).
    double poses = 1;
    for (const auto& a : grid_.axes) poses *= static_cast<double>(a.values.size());
    if (poses > static_cast<double>(kMaxPoses)) {
        char buf[120];
        std::snprintf(buf, sizeof buf, "the grid has %.4g poses; the limit is %zu", poses, kMaxPoses);
        throw ModelError(SourceLocation{}, "", buf);
    }
    // Every pose of the grid is reachable if the base is and each value of each
    // axis is with the others at the base (clamping is per coordinate).
    std::vector<double> q = grid_.base;
    model_.checkPose(q);
    for (const auto& a : grid_.axes) {
        for (double v : a.values) {
            q = grid_.base;
            q[a.coordinate] = v;
            model_.checkPose(q);
        }
    }
    return grid_;
}

}  // namespace sinew
