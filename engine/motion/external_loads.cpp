#include "motion/external_loads.h"

#include <algorithm>

#include "math/natural_spline.h"

namespace sinew {

// The nine time functions of one force (null where it has none of them).
struct ExternalLoads::Columns {
    std::array<std::unique_ptr<NaturalSpline>, 3> force, point, torque;
    std::array<double, 3> constForce{}, constPoint{}, constTorque{};
};

namespace {

// The columns whose labels start with `prefix` (Storage::getColumnIndicesForIdentifier).
std::vector<size_t> columnsOf(const MotionTable& data, const std::string& prefix) {
    std::vector<size_t> found;
    if (prefix.empty()) return found;
    for (size_t j = 0; j < data.labels.size(); ++j)
        if (data.labels[j].compare(0, prefix.size(), prefix) == 0) found.push_back(j);
    return found;
}

}  // namespace

ExternalLoads::ExternalLoads(std::string file, std::vector<ExternalForceSpec> forces, MotionTable data,
                             SourceLocation dataFileElement)
    : file_(std::move(file)), forces_(std::move(forces)), data_(std::move(data)),
      dataFileElement_(dataFileElement.file.empty() ? SourceLocation{data_.file, 0} : std::move(dataFileElement)) {
    const size_t nt = data_.time.size();
    if (nt == 0) throw ModelError(SourceLocation{data_.file, data_.labelLine}, "", "the external-load data file has no rows");
    // Repeated times (a duplicated last sample) would make the splines singular: keep the first.
    std::vector<size_t> keep;
    for (size_t i = 0; i < nt; ++i)
        if (keep.empty() || data_.time[i] > data_.time[keep.back()]) keep.push_back(i);
    std::vector<double> times;
    for (size_t i : keep) times.push_back(data_.time[i]);
    for (const ExternalForceSpec& f : forces_) {
        const std::string element = "ExternalForce '" + f.name + "'";
        auto c = std::make_unique<Columns>();
        const auto fit = [&](const std::string& id, const char* what, std::array<std::unique_ptr<NaturalSpline>, 3>& fn,
                             std::array<double, 3>& constant) {
            if (id.empty()) return false;
            const std::vector<size_t> cols = columnsOf(data_, id);
            if (cols.size() != 3)
                throw ModelError(f.where, element,
                                 std::string(what) + " identifier '" + id + "' names " + std::to_string(cols.size()) +
                                     " columns of " + data_.file + " (it needs exactly 3 labels starting with it)");
            for (int k = 0; k < 3; ++k) {
                std::vector<double> v;
                for (size_t i : keep) v.push_back(data_.rows[i][cols[k]]);
                if (v.size() == 1) constant[k] = v[0];
                else fn[k] = std::make_unique<NaturalSpline>(v.size() <= 3 ? 1 : 3, times, v);
            }
            return true;
        };
        const bool force = fit(f.forceIdentifier, "force", c->force, c->constForce);
        const bool point = fit(f.pointIdentifier, "point", c->point, c->constPoint);
        const bool torque = fit(f.torqueIdentifier, "torque", c->torque, c->constTorque);
        if (!force && !torque) throw ModelError(f.where, element, "applies neither a force nor a torque");
        if (point && !force) throw ModelError(f.where, element, "has a point of application but no force");
        columns_.push_back(std::move(c));
    }
}

ExternalLoads::~ExternalLoads() = default;
ExternalLoads::ExternalLoads(ExternalLoads&&) noexcept = default;
ExternalLoads& ExternalLoads::operator=(ExternalLoads&&) noexcept = default;

size_t ExternalLoads::rowsWithin(double t0, double t1) const {
    return static_cast<size_t>(std::count_if(data_.time.begin(), data_.time.end(),
                                             [&](double t) { return t >= t0 && t <= t1; }));
}

ExternalForceSample ExternalLoads::evaluate(size_t i, double t) const {
    const Columns& c = *columns_.at(i);
    const ExternalForceSpec& f = forces_[i];
    ExternalForceSample s;
    const auto eval = [&](const std::array<std::unique_ptr<NaturalSpline>, 3>& fn, const std::array<double, 3>& k,
                          std::array<double, 3>& out) {
        for (int j = 0; j < 3; ++j) out[j] = fn[j] ? fn[j]->value(t) : k[j];
    };
    s.appliesForce = !f.forceIdentifier.empty();
    s.specifiesPoint = !f.pointIdentifier.empty();
    s.appliesTorque = !f.torqueIdentifier.empty();
    if (s.appliesForce) eval(c.force, c.constForce, s.force);
    if (s.specifiesPoint) eval(c.point, c.constPoint, s.point);
    if (s.appliesTorque) eval(c.torque, c.constTorque, s.torque);
    return s;
}

}  // namespace sinew
