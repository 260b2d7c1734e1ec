#include "yaml_values.h"

#include <algorithm>
#include <cmath>

#include "numbers.h"

namespace sinew::yaml {
namespace {

const char* const kFunctionTypes = "constant, linear, spline, multiplier, piecewise_linear, polynomial, natural_spline";

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// "path: message", or just the message for an element's own keys.
std::string at(const std::string& path, const std::string& message) {
    return path.empty() ? message : path + ": " + message;
}

std::string itemCount(size_t n) { return std::to_string(n) + (n == 1 ? " item" : " items"); }

}  // namespace

std::string nearestName(const std::string& name, const std::vector<std::string>& names) {
    // Levenshtein distance with transpositions (Damerau's "optimal string alignment").
    auto distance = [](const std::string& a, const std::string& b) {
        std::vector<std::vector<size_t>> d(a.size() + 1, std::vector<size_t>(b.size() + 1));
        for (size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
        for (size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
        for (size_t i = 1; i <= a.size(); ++i)
            for (size_t j = 1; j <= b.size(); ++j) {
                d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] != b[j - 1])});
                if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                    d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
            }
        return d[a.size()][b.size()];
    };
    constexpr size_t kLongest = 64;  // a key longer than this is no misspelling: not worth the table
    std::string best;
    size_t bestDistance = 3;
    if (name.size() > kLongest) return best;
    for (const auto& candidate : names) {
        if (candidate.size() > kLongest) continue;
        const size_t dist = distance(name, candidate);
        if (dist < bestDistance && 2 * dist < name.size()) {
            best = candidate;
            bestDistance = dist;
        }
    }
    return best;
}

Value ownElement(const Value& v) { return {v.node, v.mark, "", v.keyMark}; }

std::string describe(const Node& n) {
    if (n.IsScalar()) return (n.IsQuoted() ? "quoted text '" : "'") + printable(n.Scalar()) + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "nothing";
}

std::optional<Node> valueOf(const Node& map, std::string_view key) {
    for (size_t i = 0; i < map.size() && map.IsMap(); ++i)
        if (map.key(i).IsScalar() && map.key(i).Text() == key) return map.value(i);
    return std::nullopt;
}

std::string peekText(const Node& map, const char* key) {
    const std::optional<Node> value = valueOf(map, key);
    return value && value->IsScalar() ? value->Scalar() : "";
}

void Found::add(Diagnostic d) {
    if (d.where.file == file_ && d.where.line > 0) {
        if (lines_.size() <= static_cast<size_t>(d.where.line)) lines_.resize(d.where.line + 1);
        lines_[d.where.line] = true;
    }
    const size_t order = arrivals_++;
    auto later = [this](const std::pair<size_t, Diagnostic>& a, const std::pair<size_t, Diagnostic>& b) {
        return before(a.second, a.first, b.second, b.first);
    };
    if (kept_.size() < kMaxReportedProblems) {
        kept_.emplace_back(order, std::move(d));
        std::push_heap(kept_.begin(), kept_.end(), later);
    } else if (before(d, order, kept_.front().second, kept_.front().first)) {
        // Keep the first in line order: this one replaces the last kept.
        std::pop_heap(kept_.begin(), kept_.end(), later);
        kept_.back() = {order, std::move(d)};
        std::push_heap(kept_.begin(), kept_.end(), later);
        ++unreported_;
    } else {
        ++unreported_;
    }
}

// In line order within each file, this file's problems first; ties in the order found.
bool Found::before(const Diagnostic& a, size_t aOrder, const Diagnostic& b, size_t bOrder) const {
    const bool aHere = a.where.file == file_, bHere = b.where.file == file_;
    if (aHere != bHere) return aHere;
    if (a.where.line != b.where.line) return a.where.line < b.where.line;
    return aOrder < bOrder;
}

void Found::raise() {
    std::sort(kept_.begin(), kept_.end(), [this](const auto& a, const auto& b) {
        return before(a.second, a.first, b.second, b.first);
    });
    std::vector<Diagnostic> ds;
    ds.reserve(kept_.size());
    for (auto& k : kept_) ds.push_back(std::move(k.second));
    throw ModelError(std::move(ds), unreported_);
}

Fields::Fields(Problems& problems, const Value& map, std::string element, const std::vector<std::string>& allowed)
    : problems_(problems), element_(std::move(element)), map_(map) {
    if (!map.node.IsMap()) {
        problems_.add(map.mark, element_, at(map.path, "expected a map, got " + describe(map.node)));
        return;
    }
    ok_ = true;
    auto expected = [&] {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        return list;
    };
    entries_.reserve(map.node.size());
    for (size_t i = 0; i < map.node.size(); ++i) {
        const Node key = map.node.key(i);
        const Node value = map.node.value(i);
        if (!key.IsScalar()) {
            problems_.add(key.Mark(), element_, at(map.path, "a key must be text, got " + describe(key)));
            continue;
        }
        const std::string name = key.Scalar();
        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
            const std::string near = nearestName(name, allowed);
            problems_.add(key.Mark(), element_,
                          at(map.path, "unknown key '" + printable(name) + "' (expected one of: " + expected() + ")" +
                                           (near.empty() ? "" : "; did you mean '" + near + "'?")));
        }
        else if (find(name))
            problems_.add(key.Mark(), element_, at(map.path, "duplicate key '" + name + "'"));
        else {
            entries_.push_back(
                {name, Value{value, value.IsNull() || value.Mark().is_null() ? key.Mark() : value.Mark(),
                             join(map.path, name), key.Mark()}});
            if (entries_.size() == kIndexedFrom)
                for (size_t k = 0; k < entries_.size(); ++k) index_.emplace(entries_[k].first, k);
            else if (entries_.size() > kIndexedFrom)
                index_.emplace(name, entries_.size() - 1);
        }
    }
}

const Value* Fields::find(const std::string& key) const {
    if (!index_.empty()) {
        const auto it = index_.find(key);
        return it == index_.end() ? nullptr : &entries_[it->second].second;
    }
    for (const auto& e : entries_)
        if (e.first == key) return &e.second;
    return nullptr;
}

const Value* Fields::require(const std::string& key) const {
    const Value* v = find(key);
    if (!v && ok_) problems_.add(map_.keyMark, element_, at(map_.path, "missing required key '" + key + "'"));
    return v;
}

bool parse(Problems& problems, const Value& v, const std::string& element, std::string& out) {
    if (!v.node.IsScalar()) {
        problems.add(v.mark, element, at(v.path, "expected text, got " + describe(v.node)));
        return false;
    }
    out = v.node.Scalar();
    // Text is passed on as C strings (file names, Simbody names, messages), which would end at a NUL.
    if (out.find('\0') != std::string::npos) {
        problems.add(v.mark, element, at(v.path, "text contains a NUL character (\\0)"));
        return false;
    }
    return true;
}

bool parse(Problems& problems, const Value& v, const std::string& element, bool& out) {
    const std::string s = v.node.IsScalar() && !v.node.IsQuoted() ? v.node.Scalar() : "";
    if (s == "true" || s == "True" || s == "TRUE") {
        out = true;
    } else if (s == "false" || s == "False" || s == "FALSE") {
        out = false;
    } else {
        problems.add(v.mark, element, at(v.path, "expected true or false, got " + describe(v.node)));
        return false;
    }
    return true;
}

bool parse(Problems& problems, const Value& v, const std::string& element, double& out, Scale scale) {
    double fileValue = 0;
    bool outOfRange = false;
    // Quoted text stays text, even "1.5": the file said it is not a number.
    if (!v.node.IsScalar() || v.node.IsQuoted() || !parseNumber(v.node.Scalar(), fileValue, &outOfRange)) {
        problems.add(v.mark, element,
                     at(v.path, outOfRange ? "number out of the range of a double, got " + describe(v.node)
                                           : "expected a number, got " + describe(v.node)));
        return false;
    }
    // Every number of the format is finite (docs/model-format.md); refused here,
    // where the value's own line is known, rather than on its element's line.
    if (!std::isfinite(fileValue)) {
        problems.add(v.mark, element, at(v.path, "must be a finite number, got " + v.node.Scalar()));
        return false;
    }
    const double si = scale.toSI(fileValue);
    if (!std::isfinite(si)) {
        problems.add(v.mark, element, at(v.path, "number out of range: " + v.node.Scalar() + " in SI units is infinite"));
        return false;
    }
    out = si;
    return true;
}

size_t itemCount(Problems& problems, const Value& list, const std::string& element) {
    if (list.node.IsNull()) return 0;
    if (!list.node.IsSequence()) {
        problems.add(list.mark, element, at(list.path, "expected a list, got " + describe(list.node)));
        return 0;
    }
    return list.node.size();
}

Value item(const Value& list, size_t i) {
    const Node node = list.node.item(i);
    const YAML::Mark mark = node.IsNull() || node.Mark().is_null() ? list.mark : node.Mark();
    return {node, mark, list.path + "[" + std::to_string(i) + "]", mark};
}

std::vector<Value> items(Problems& problems, const Value& list, const std::string& element) {
    std::vector<Value> result(itemCount(problems, list, element));
    for (size_t i = 0; i < result.size(); ++i) result[i] = item(list, i);
    return result;
}

bool parse(Problems& problems, const Value& v, const std::string& element, std::vector<double>& out, Scale scale) {
    if (!v.node.IsSequence() && !v.node.IsNull()) {
        problems.add(v.mark, element, at(v.path, "expected a list of numbers, got " + describe(v.node)));
        return false;
    }
    out.clear();
    bool ok = true;
    for (const Value& item : items(problems, v, element)) {
        double x = 0;
        ok = parse(problems, item, element, x, scale) && ok;
        out.push_back(x);
    }
    return ok;
}

bool parse(Problems& problems, const Value& v, const std::string& element, std::vector<std::string>& out) {
    if (!v.node.IsSequence() && !v.node.IsNull()) {
        problems.add(v.mark, element, at(v.path, "expected a list of names, got " + describe(v.node)));
        return false;
    }
    out.clear();
    bool ok = true;
    for (const Value& item : items(problems, v, element)) {
        std::string s;
        ok = parse(problems, item, element, s) && ok;
        out.push_back(s);
    }
    return ok;
}

bool parseNumbers(Problems& problems, const Value& v, const std::string& element, size_t count,
                  std::vector<double>& out, Scale scale) {
    if (!v.node.IsSequence() || v.node.size() != count) {
        problems.add(v.mark, element,
                     at(v.path, "expected a list of " + std::to_string(count) + " numbers, got " +
                                    (v.node.IsSequence() ? itemCount(v.node.size()) : describe(v.node))));
        return false;
    }
    return parse(problems, v, element, out, scale);
}

bool parse(Problems& problems, const Value& v, const std::string& element, FunctionSpec& out,
           const FunctionScales& scales) {
    out = FunctionSpec{};
    out.where = problems.loc(v.mark);
    // The keys allowed depend on the type; with an unknown type, only the type is reported.
    const std::string type = peekText(v.node, "type");
    std::vector<std::string> allowed = {"type"};
    if (type == "constant")
        allowed.push_back("value");
    else if (type == "linear")
        allowed.insert(allowed.end(), {"slope", "intercept"});
    else if (type == "spline")
        allowed.insert(allowed.end(), {"x", "y"});
    else if (type == "multiplier")
        allowed.insert(allowed.end(), {"scale", "function"});
    else if (type == "piecewise_linear")
        allowed.insert(allowed.end(), {"x", "y"});
    else if (type == "polynomial")
        allowed.push_back("coefficients");
    else if (type == "natural_spline")
        allowed.insert(allowed.end(), {"degree", "x", "y"});
    else
        allowed.insert(allowed.end(),
                       {"value", "slope", "intercept", "x", "y", "scale", "function", "coefficients", "degree"});

    const Fields f(problems, v, element, allowed);
    const Value* typeValue = f.require("type");
    std::string kind;
    if (!typeValue || !parse(problems, *typeValue, element, kind)) return false;
    if (kind == "constant") {
        out.kind = FunctionKind::Constant;
        f.required("value", out.value, scales.y);
    } else if (kind == "linear") {
        out.kind = FunctionKind::Linear;
        f.required("slope", out.slope, scales.slope);
        f.required("intercept", out.intercept, scales.y);
    } else if (kind == "spline") {
        out.kind = FunctionKind::Spline;
        f.required("x", out.x, scales.x);
        f.required("y", out.y, scales.y);
    } else if (kind == "piecewise_linear") {
        out.kind = FunctionKind::PiecewiseLinear;
        f.required("x", out.x, scales.x);
        f.required("y", out.y, scales.y);
    } else if (kind == "polynomial") {
        // Always SI (docs/model-format.md): a degree conversion of each power's
        // coefficient would not read back bit for bit.
        out.kind = FunctionKind::Polynomial;
        f.required("coefficients", out.coefficients);
    } else if (kind == "natural_spline") {
        out.kind = FunctionKind::NaturalSpline;
        double degree = 5;
        f.required("degree", degree);
        // Compared before the cast: converting .inf or 1e300 to int is undefined; 0 is refused by validation.
        out.degree = std::fabs(degree) < 1e9 && degree == std::floor(degree) ? static_cast<int>(degree) : 0;
        f.required("x", out.x, scales.x);
        f.required("y", out.y, scales.y);
    } else if (kind == "multiplier") {
        out.kind = FunctionKind::Multiplier;
        f.required("scale", out.scale);
        if (const Value* inner = f.require("function")) {
            out.inner.emplace_back();
            parse(problems, *inner, element, out.inner.back(), scales);
        }
    } else {
        problems.add(typeValue->mark, element,
                     at(typeValue->path, "unknown function type '" + kind + "' (known: " + kFunctionTypes + ")"));
        return false;
    }
    return true;
}

}  // namespace sinew::yaml
