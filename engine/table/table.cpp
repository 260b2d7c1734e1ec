#include "table/table.h"

#include <cmath>
#include <stdexcept>

namespace sinew {

namespace {
// "rad" alone or as the numerator ("rad/s"), not a unit that merely starts
// with the letters.
bool inRadians(const std::string& unit) {
    return unit.compare(0, 3, "rad") == 0 && (unit.size() == 3 || unit[3] == '/');
}
}  // namespace

DisplayUnit displayUnitOf(const std::string& unit) {
    if (inRadians(unit)) return {"deg" + unit.substr(3), 180.0 / M_PI};
    return {unit, 1.0};
}

double displayScaleOf(const std::string& unit) { return inRadians(unit) ? 180.0 / M_PI : 1.0; }

int Table::addNumberColumn(const std::string& name, const std::string& unit) {
    if (rows_ != 0) throw std::logic_error("Table: columns must be added before rows");
    columns_.push_back({name, false, numberColumns_++, unit});
    return static_cast<int>(columns_.size()) - 1;
}

int Table::addTextColumn(const std::string& name) {
    if (rows_ != 0) throw std::logic_error("Table: columns must be added before rows");
    columns_.push_back({name, true, text_.size(), ""});
    text_.emplace_back();
    return static_cast<int>(columns_.size()) - 1;
}

size_t Table::appendRows(size_t count) {
    const size_t first = rows_;
    rows_ += count;
    numbers_.resize(rows_ * numberColumns_, 0.0);
    for (auto& t : text_) t.resize(rows_);
    return first;
}

int Table::findColumn(const std::string& name) const {
    for (size_t i = 0; i < columns_.size(); ++i)
        if (columns_[i].name == name) return static_cast<int>(i);
    return -1;
}

double Table::displayNumber(size_t row, size_t col) const {
    const double v = number(row, col);
    const double scale = displayScaleOf(columns_[col].unit);
    // No multiplication by 1: a display value is then the stored value exactly.
    return scale == 1.0 ? v : v * scale;
}

}  // namespace sinew
