#include "yaml_values.h"

#include <algorithm>

#include "numbers.h"

namespace sinew::yamlmodel {
namespace {

const char* const kFunctionTypes = "constant, linear, spline, multiplier, piecewise_linear, polynomial, natural_spline";

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

// "path: message", or just the message for an element's own keys.
std::string at(const std::string& path, const std::string& message) {
    return path.empty() ? message : path + ": " + message;
}

std::string itemCount(size_t n) { return std::to_string(n) + (n == 1 ? " item" : " items"); }

}  // namespace

Value ownElement(const Value& v) { return {v.node, v.mark, "", v.keyMark}; }

std::string describe(const YAML::Node& n) {
    switch (n.Type()) {
        case YAML::NodeType::Scalar: return (n.Tag() == "!" ? "quoted text '" : "'") + n.Scalar() + "'";
        case YAML::NodeType::Sequence: return "a list";
        case YAML::NodeType::Map: return "a map";
        default: return "nothing";
    }
}

std::string peekText(const YAML::Node& map, const char* key) {
    if (!map.IsMap()) return "";
    for (auto it = map.begin(); it != map.end(); ++it)
        if (it->first.IsScalar() && it->first.Scalar() == key && it->second.IsScalar()) return it->second.Scalar();
    return "";
}

Fields::Fields(Problems& problems, const Value& map, std::string element, const std::vector<std::string>& allowed)
    : problems_(problems), element_(std::move(element)), map_(map) {
    if (!map.node.IsMap()) {
        problems_.add(map.mark, element_, at(map.path, "expected a map, got " + describe(map.node)));
        return;
    }
    ok_ = true;
    std::string expected;
    for (const auto& a : allowed) expected += (expected.empty() ? "" : ", ") + a;
    for (auto it = map.node.begin(); it != map.node.end(); ++it) {
        const YAML::Node key = it->first;  // copies: `it->` yields a temporary
        const YAML::Node value = it->second;
        if (!key.IsScalar()) {
            problems_.add(key.Mark(), element_, at(map.path, "a key must be text, got " + describe(key)));
            continue;
        }
        const std::string& name = key.Scalar();
        if (!allowed.empty() && std::find(allowed.begin(), allowed.end(), name) == allowed.end())
            problems_.add(key.Mark(), element_,
                          at(map.path, "unknown key '" + name + "' (expected one of: " + expected + ")"));
        else if (find(name))
            problems_.add(key.Mark(), element_, at(map.path, "duplicate key '" + name + "'"));
        else
            entries_.push_back(
                {name, Value{value, value.IsNull() ? key.Mark() : value.Mark(), join(map.path, name), key.Mark()}});
    }
}

const Value* Fields::find(const std::string& key) const {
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
    return true;
}

bool parse(Problems& problems, const Value& v, const std::string& element, bool& out) {
    const std::string s = v.node.IsScalar() && v.node.Tag() != "!" ? v.node.Scalar() : "";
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
    // Quoted text stays text, even "1.5": the file said it is not a number.
    if (!v.node.IsScalar() || v.node.Tag() == "!" || !parseNumber(v.node.Scalar(), fileValue)) {
        problems.add(v.mark, element, at(v.path, "expected a number, got " + describe(v.node)));
        return false;
    }
    out = scale.toSI(fileValue);
    return true;
}

std::vector<Value> items(Problems& problems, const Value& list, const std::string& element) {
    std::vector<Value> result;
    if (list.node.IsNull()) return result;
    if (!list.node.IsSequence()) {
        problems.add(list.mark, element, at(list.path, "expected a list, got " + describe(list.node)));
        return result;
    }
    size_t i = 0;
    for (auto it = list.node.begin(); it != list.node.end(); ++it, ++i) {
        const YAML::Node item = *it;
        const YAML::Mark mark = item.IsNull() || item.Mark().is_null() ? list.mark : item.Mark();
        result.push_back({item, mark, list.path + "[" + std::to_string(i) + "]", mark});
    }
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
        out.degree = static_cast<int>(degree);
        if (out.degree != degree) out.degree = 0;  // refused by validation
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

}  // namespace sinew::yamlmodel
