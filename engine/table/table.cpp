#include "table/table.h"

#include <stdexcept>

namespace sinew {

int Table::addNumberColumn(const std::string& name) {
    if (rows_ != 0) throw std::logic_error("Table: columns must be added before rows");
    columns_.push_back({name, false, numberColumns_++});
    return static_cast<int>(columns_.size()) - 1;
}

int Table::addTextColumn(const std::string& name) {
    if (rows_ != 0) throw std::logic_error("Table: columns must be added before rows");
    columns_.push_back({name, true, text_.size()});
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

}  // namespace sinew
