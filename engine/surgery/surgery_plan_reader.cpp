// Reads a surgery plan (docs/surgery-plans.md) into a SurgeryPlan, every
// amount converted to SI. Only the file's own rules are checked here (keys,
// types, units, values impossible in any model); names are resolved against
// the model in surgery.cpp. yaml-cpp stays inside this file: it is linked
// privately to the engine.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include "spec/model_error.h"
#include "surgery/surgery.h"

namespace sinew {

const SourceLocation& SurgeryOperation::at(const std::string& key) const {
    const auto it = keyWhere.find(key);
    return it == keyWhere.end() ? where : it->second;
}

namespace {

const std::vector<std::string> kOperations = {"lengthen_tendon", "shorten_tendon", "set",        "scale",
                                              "transfer",        "move_point",     "add_point",  "remove_point",
                                              "osteotomy"};

std::string joinNames(const std::vector<std::string>& names, const char* separator = ", ") {
    std::string s;
    for (const auto& n : names) s += (s.empty() ? "" : separator) + n;
    return s;
}

std::string describe(const YAML::Node& n) {
    switch (n.Type()) {
        case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
        case YAML::NodeType::Sequence: return "a list";
        case YAML::NodeType::Map: return "a map";
        default: return "nothing";
    }
}

// What an amount measures, which fixes the units it may be written in.
enum class Quantity { Length, LengthOrPercent, Angle, Force, Time, PerTime, Factor, Number };

struct Unit {
    const char* name;
    double multiply, divide;  // SI = value * multiply / divide; exact for the metric prefixes
    bool percent;
};

// Dividing by 100 or 1000, rather than multiplying by 0.01 or 0.001, makes
// "1 cm" exactly the double 0.01 and "5 mm" exactly 0.005.
const std::vector<Unit>& unitsOf(Quantity q) {
    static const std::vector<Unit> length = {{"m", 1, 1, false}, {"cm", 1, 100, false}, {"mm", 1, 1000, false}};
    static const std::vector<Unit> lengthOrPercent = {
        {"m", 1, 1, false}, {"cm", 1, 100, false}, {"mm", 1, 1000, false}, {"%", 1, 100, true}};
    // The model reader's conversion (plugins/yaml/file_units.h), so that "8 deg" here
    // is the same radian value as "8" in a model file.
    static const std::vector<Unit> angle = {{"deg", M_PI / 180.0, 1, false}, {"rad", 1, 1, false}};
    static const std::vector<Unit> force = {{"N", 1, 1, false}, {"kN", 1000, 1, false}};
    static const std::vector<Unit> time = {{"s", 1, 1, false}, {"ms", 1, 1000, false}};
    static const std::vector<Unit> perTime = {{"1/s", 1, 1, false}};
    static const std::vector<Unit> factor = {{"%", 1, 100, true}};
    static const std::vector<Unit> none = {};
    switch (q) {
        case Quantity::Length: return length;
        case Quantity::LengthOrPercent: return lengthOrPercent;
        case Quantity::Angle: return angle;
        case Quantity::Force: return force;
        case Quantity::Time: return time;
        case Quantity::PerTime: return perTime;
        case Quantity::Factor: return factor;
        case Quantity::Number: return none;
    }
    return none;
}

const char* quantityName(Quantity q) {
    switch (q) {
        case Quantity::Length: return "a length";
        case Quantity::LengthOrPercent: return "a length or a percentage";
        case Quantity::Angle: return "an angle";
        case Quantity::Force: return "a force";
        case Quantity::Time: return "a time";
        case Quantity::PerTime: return "a rate (per second)";
        case Quantity::Factor: return "a factor";
        case Quantity::Number: return "a number";
    }
    return "a number";
}

const char* example(Quantity q) {
    switch (q) {
        case Quantity::Length: return "'1 cm', '5 mm' or '0.01' (m)";
        case Quantity::LengthOrPercent: return "'1 cm', '5 mm', '0.01' (m) or '10 %'";
        case Quantity::Angle: return "'8 deg' or '0.14 rad'";
        case Quantity::Force: return "'1500 N' or '1.5 kN'";
        case Quantity::Time: return "'0.01 s' or '10 ms'";
        case Quantity::PerTime: return "'10' or '10 1/s'";
        case Quantity::Factor: return "'0.9' or '90 %'";
        case Quantity::Number: return "'1.5'";
    }
    return "'1'";
}

Quantity quantityOf(ParameterDimension d) {
    switch (d) {
        case ParameterDimension::Force: return Quantity::Force;
        case ParameterDimension::Length: return Quantity::Length;
        case ParameterDimension::Angle: return Quantity::Angle;
        case ParameterDimension::Time: return Quantity::Time;
        case ParameterDimension::PerTime: return Quantity::PerTime;
        case ParameterDimension::Dimensionless: return Quantity::Number;
    }
    return Quantity::Number;
}

std::string unitList(Quantity q) {
    std::vector<std::string> names;
    for (const Unit& u : unitsOf(q)) names.push_back(u.name);
    if (names.empty()) return "none";
    if (names.size() == 1) return names[0];
    const std::string last = names.back();
    names.pop_back();
    return joinNames(names) + " or " + last;
}

bool isKnownUnit(const std::string& unit) {
    for (Quantity q : {Quantity::LengthOrPercent, Quantity::Angle, Quantity::Force, Quantity::Time, Quantity::PerTime})
        for (const Unit& u : unitsOf(q))
            if (unit == u.name) return true;
    return false;
}

std::string trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    const size_t e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

/// A number with its unit: "1 cm", "10%", "0.01", "-20 deg". Returns "" and
/// sets `si` (and `percent`), or returns what is wrong.
std::string parseAmount(const std::string& rawText, Quantity q, double& si, bool& percent) {
    const std::string text = trim(rawText);
    percent = false;
    if (text.empty()) return "malformed amount '': expected " + std::string(quantityName(q)) + " such as " + example(q);
    // The leading number: an optional sign, digits with an optional point, an optional exponent.
    size_t i = 0;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    const size_t digitsStart = i;
    while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
    const bool hasDigits = std::any_of(text.begin() + digitsStart, text.begin() + i,
                                       [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    if (hasDigits && i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        size_t j = i + 1;
        if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
        if (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) {
            while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) ++j;
            i = j;
        }
    }
    double value = 0;
    const char* begin = text.data() + (text[0] == '+' ? 1 : 0);  // from_chars refuses a leading '+'
    const auto r = hasDigits ? std::from_chars(begin, text.data() + i, value) : std::from_chars_result{};
    if (hasDigits && r.ec == std::errc::result_out_of_range)
        return "malformed amount '" + rawText + "': the number is out of range";
    if (!hasDigits || r.ec != std::errc() || r.ptr != text.data() + i) {
        if (q == Quantity::Number) return "expected a number, got '" + rawText + "'";
        return "malformed amount '" + rawText + "': expected " + quantityName(q) + ", a number and a unit such as " +
               example(q);
    }
    if (!std::isfinite(value)) return "malformed amount '" + rawText + "': the number must be finite";
    const std::string unit = trim(text.substr(i));
    if (unit.empty()) {
        // Bare numbers are SI, but a bare angle is refused: degrees and radians are
        // both common, and guessing wrong is a 57-fold error. Zero is zero in both.
        if (q == Quantity::Angle && value != 0)
            return "an angle needs its unit: write '" + trim(text) + " deg' or '" + trim(text) + " rad'";
        si = value;
        return "";
    }
    for (const Unit& u : unitsOf(q))
        if (unit == u.name) {
            si = value * u.multiply / u.divide;
            percent = u.percent;
            return "";
        }
    if (unitsOf(q).empty())
        return "malformed amount '" + rawText + "': expected a plain number, without a unit";
    return "malformed amount '" + rawText + "': " +
           (isKnownUnit(unit) ? "unit '" + unit + "' does not fit " + quantityName(q)
                              : "unknown unit '" + unit + "'") +
           " (expected " + unitList(q) + ")";
}

std::string formatSI(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return buf;
}

/// Reads one plan file, collecting every problem with its line.
class PlanReader {
public:
    explicit PlanReader(std::string file) : file_(std::move(file)) {}

    SurgeryPlan read(const YAML::Node& root);
    std::vector<Diagnostic>& problems() { return problems_; }

    SourceLocation loc(const YAML::Mark& m) const { return {file_, m.is_null() ? 0 : m.line + 1}; }
    void add(const SourceLocation& where, const std::string& element, const std::string& message) {
        problems_.push_back({where, element, message});
    }

private:
    // One map's entries, checked against the keys allowed there.
    struct Entry {
        std::string key;
        YAML::Node value;
        SourceLocation where;  // the value's line, or the key's when the value is empty
    };
    bool entries(const YAML::Node& map, const SourceLocation& where, const std::string& element,
                 const std::vector<std::string>& allowed, std::vector<Entry>& out);
    static const Entry* find(const std::vector<Entry>& entries, const std::string& key) {
        for (const auto& e : entries)
            if (e.key == key) return &e;
        return nullptr;
    }

    SurgeryOperation readOperation(const YAML::Node& node, const SourceLocation& where, int index);
    bool text(const Entry& e, const std::string& element, std::string& out);
    bool amount(const Entry& e, const std::string& element, Quantity q, double& out, bool& percent,
                std::string* written = nullptr);
    bool vector3(const Entry& e, const std::string& element, Quantity q, Vec3d& out);
    bool names(const Entry& e, const std::string& element, std::vector<std::string>& out,
               std::vector<SourceLocation>& lines);
    bool function(const YAML::Node& node, const SourceLocation& where, const std::string& element,
                  const std::string& path, FunctionSpec& out);
    bool number(const YAML::Node& node, const SourceLocation& where, const std::string& element,
                const std::string& path, double& out);
    bool target(const std::vector<Entry>& fields, const std::string& element, SurgeryOperation& op,
                const char* what);
    void viaPoints(const Entry& e, const std::string& element, SurgeryOperation& op);

    std::string file_;
    std::vector<Diagnostic> problems_;
};

bool PlanReader::entries(const YAML::Node& map, const SourceLocation& where, const std::string& element,
                         const std::vector<std::string>& allowed, std::vector<Entry>& out) {
    if (!map.IsMap()) {
        add(where, element, "expected a map, got " + describe(map));
        return false;
    }
    for (auto it = map.begin(); it != map.end(); ++it) {
        const YAML::Node key = it->first;
        const YAML::Node value = it->second;
        if (!key.IsScalar()) {
            add(loc(key.Mark()), element, "a key must be text, got " + describe(key));
            continue;
        }
        const std::string& name = key.Scalar();
        if (std::find(allowed.begin(), allowed.end(), name) == allowed.end())
            add(loc(key.Mark()), element, "unknown key '" + name + "' (expected one of: " + joinNames(allowed) + ")");
        else if (find(out, name))
            add(loc(key.Mark()), element, "duplicate key '" + name + "'");
        else
            out.push_back({name, value, loc(value.IsNull() || value.Mark().is_null() ? key.Mark() : value.Mark())});
    }
    return true;
}

bool PlanReader::text(const Entry& e, const std::string& element, std::string& out) {
    if (!e.value.IsScalar() || e.value.Scalar().empty()) {
        add(e.where, element, e.key + ": expected a name, got " + describe(e.value));
        return false;
    }
    out = e.value.Scalar();
    // As validateModelSpec refuses in a model: a NUL would cut the name short
    // where it is passed on as a C string, and the others do not print.
    for (const char ch : out)
        if (const auto c = static_cast<unsigned char>(ch); c < 0x20 || c == 0x7F) {
            char code[8];
            std::snprintf(code, sizeof code, "0x%02X", c);
            add(e.where, element, e.key + ": a name cannot contain a control character, got " + code);
            return false;
        }
    return true;
}

bool PlanReader::amount(const Entry& e, const std::string& element, Quantity q, double& out, bool& percent,
                        std::string* written) {
    if (!e.value.IsScalar()) {
        add(e.where, element, e.key + ": expected " + quantityName(q) + " such as " + example(q) + ", got " +
                                  describe(e.value));
        return false;
    }
    const std::string problem = parseAmount(e.value.Scalar(), q, out, percent);
    if (!problem.empty()) {
        add(e.where, element, e.key + ": " + problem);
        return false;
    }
    if (written) *written = trim(e.value.Scalar());
    return true;
}

bool PlanReader::vector3(const Entry& e, const std::string& element, Quantity q, Vec3d& out) {
    if (!e.value.IsSequence() || e.value.size() != 3) {
        add(e.where, element,
            e.key + ": expected a list of 3 values (" + quantityName(q) + " each, e.g. " + example(q) + "), got " +
                (e.value.IsSequence() ? std::to_string(e.value.size()) + " item(s)" : describe(e.value)));
        return false;
    }
    bool ok = true;
    for (size_t i = 0; i < 3; ++i) {
        const YAML::Node item = e.value[i];
        const SourceLocation where = item.Mark().is_null() ? e.where : loc(item.Mark());
        bool percent = false;
        ok = amount({e.key + "[" + std::to_string(i) + "]", item, where}, element, q, out[i], percent) && ok;
    }
    return ok;
}

bool PlanReader::names(const Entry& e, const std::string& element, std::vector<std::string>& out,
                       std::vector<SourceLocation>& lines) {
    // A single name is accepted for a one-item list.
    if (e.value.IsScalar()) {
        std::string name;
        if (!text(e, element, name)) return false;
        out.push_back(name);
        lines.push_back(e.where);
        return true;
    }
    if (!e.value.IsSequence() || e.value.size() == 0) {
        add(e.where, element, e.key + ": expected a list of names, got " + describe(e.value));
        return false;
    }
    bool ok = true;
    for (size_t i = 0; i < e.value.size(); ++i) {
        const YAML::Node item = e.value[i];
        const SourceLocation where = item.Mark().is_null() ? e.where : loc(item.Mark());
        std::string name;
        if (text({e.key + "[" + std::to_string(i) + "]", item, where}, element, name)) {
            out.push_back(name);
            lines.push_back(where);
        } else {
            ok = false;
        }
    }
    return ok;
}

bool PlanReader::number(const YAML::Node& node, const SourceLocation& where, const std::string& element,
                        const std::string& path, double& out) {
    bool percent = false;
    if (!node.IsScalar()) {
        add(where, element, path + ": expected a number, got " + describe(node));
        return false;
    }
    const std::string problem = parseAmount(node.Scalar(), Quantity::Number, out, percent);
    if (!problem.empty()) add(where, element, path + ": " + problem);
    return problem.empty();
}

// The model format's functions (docs/model-format.md, "Functions"). Muscle curves
// are dimensionless, so the numbers are plain.
bool PlanReader::function(const YAML::Node& node, const SourceLocation& where, const std::string& element,
                          const std::string& path, FunctionSpec& out) {
    out = FunctionSpec{};
    out.where = where;
    std::vector<Entry> f;
    if (!node.IsMap()) {
        add(where, element, path + ": expected a function map (type: constant, linear, spline or multiplier), got " +
                                describe(node));
        return false;
    }
    std::string type;
    if (node["type"] && node["type"].IsScalar()) type = node["type"].Scalar();
    std::vector<std::string> allowed = {"type"};
    if (type == "constant") allowed.push_back("value");
    else if (type == "linear") allowed.insert(allowed.end(), {"slope", "intercept"});
    else if (type == "spline") allowed.insert(allowed.end(), {"x", "y"});
    else if (type == "multiplier") allowed.insert(allowed.end(), {"scale", "function"});
    else {
        add(where, element, path + ": unknown function type '" + type + "' (expected constant, linear, spline or multiplier)");
        return false;
    }
    if (!entries(node, where, element, allowed, f)) return false;
    for (const auto& key : allowed)
        if (!find(f, key)) {
            add(where, element, path + ": missing required key '" + key + "'");
            return false;
        }
    auto numbers = [&](const Entry& e, std::vector<double>& v) {
        if (!e.value.IsSequence()) {
            add(e.where, element, path + "." + e.key + ": expected a list of numbers, got " + describe(e.value));
            return false;
        }
        bool ok = true;
        v.resize(e.value.size());
        for (size_t i = 0; i < e.value.size(); ++i)
            ok = number(e.value[i], e.where, element, path + "." + e.key + "[" + std::to_string(i) + "]", v[i]) && ok;
        return ok;
    };
    if (type == "constant") {
        out.kind = FunctionKind::Constant;
        return number(find(f, "value")->value, find(f, "value")->where, element, path + ".value", out.value);
    }
    if (type == "linear") {
        out.kind = FunctionKind::Linear;
        const bool a = number(find(f, "slope")->value, find(f, "slope")->where, element, path + ".slope", out.slope);
        return number(find(f, "intercept")->value, find(f, "intercept")->where, element, path + ".intercept",
                      out.intercept) && a;
    }
    if (type == "spline") {
        out.kind = FunctionKind::Spline;
        const bool a = numbers(*find(f, "x"), out.x);
        return numbers(*find(f, "y"), out.y) && a;
    }
    out.kind = FunctionKind::Multiplier;
    const bool a = number(find(f, "scale")->value, find(f, "scale")->where, element, path + ".scale", out.scale);
    FunctionSpec inner;
    const bool b = function(find(f, "function")->value, find(f, "function")->where, element, path + ".function", inner);
    out.inner.push_back(inner);
    return a && b;
}

// A place for a point: `landmark:`, or `segment:` and `location:`.
bool PlanReader::target(const std::vector<Entry>& fields, const std::string& element, SurgeryOperation& op,
                        const char* what) {
    const Entry* landmark = find(fields, "landmark");
    const Entry* segment = find(fields, "segment");
    const Entry* location = find(fields, "location");
    if (landmark && (segment || location)) {
        add(landmark->where, element, std::string("give either landmark or segment and location for ") + what +
                                          ", not both");
        return false;
    }
    if (landmark) return text(*landmark, element, op.landmark);
    if (!segment || !location) {
        add(op.where, element, std::string("missing ") + (segment ? "location" : location ? "segment" : "landmark") +
                                   ": " + what + " is a named landmark, or a segment and a location on it");
        return false;
    }
    const bool a = text(*segment, element, op.segment);
    return vector3(*location, element, Quantity::Length, op.location) && a;
}

void PlanReader::viaPoints(const Entry& e, const std::string& element, SurgeryOperation& op) {
    if (!e.value.IsSequence() || e.value.size() == 0) {
        add(e.where, element, "via: expected a list of points ({name, landmark} or {name, segment, location}), got " +
                                  describe(e.value));
        return;
    }
    for (size_t i = 0; i < e.value.size(); ++i) {
        const YAML::Node item = e.value[i];
        const SourceLocation where = item.Mark().is_null() ? e.where : loc(item.Mark());
        const std::string pointElement = element + ": via[" + std::to_string(i) + "]";
        std::vector<Entry> f;
        if (!entries(item, where, pointElement, {"name", "landmark", "segment", "location"}, f)) continue;
        PathPointSpec p;
        p.where = where;
        std::string landmark;
        const Entry* name = find(f, "name");
        if (!name) add(where, pointElement, "missing required key 'name'");
        else text(*name, pointElement, p.name);
        const Entry* lm = find(f, "landmark");
        const Entry* segment = find(f, "segment");
        const Entry* location = find(f, "location");
        if (lm && (segment || location))
            add(lm->where, pointElement, "give either landmark or segment and location, not both");
        else if (lm)
            text(*lm, pointElement, landmark);
        else if (!segment || !location)
            add(where, pointElement, "a via point needs a landmark, or a segment and a location");
        else {
            text(*segment, pointElement, p.segment);
            vector3(*location, pointElement, Quantity::Length, p.location);
        }
        op.viaPoints.push_back(p);
        op.viaLandmarks.push_back(landmark);
    }
}

std::string muscleList(const SurgeryOperation& op) { return joinNames(op.muscles); }

SurgeryOperation PlanReader::readOperation(const YAML::Node& node, const SourceLocation& where, int index) {
    SurgeryOperation op;
    op.index = index;
    op.where = where;
    std::string element = "operation " + std::to_string(index);
    if (!node.IsMap()) {
        add(where, element, "expected a map starting with 'op:', got " + describe(node));
        return op;
    }
    const YAML::Node kind = node["op"];
    if (!kind) {
        add(where, element, "missing required key 'op' (one of: " + joinNames(kOperations) + ")");
        return op;
    }
    const SourceLocation kindWhere = kind.Mark().is_null() ? where : loc(kind.Mark());
    if (!kind.IsScalar() || std::find(kOperations.begin(), kOperations.end(), kind.Scalar()) == kOperations.end()) {
        add(kindWhere, element, "unknown op " + describe(kind) + " (expected one of: " + joinNames(kOperations) + ")");
        return op;
    }
    op.kind = kind.Scalar();
    element += " (" + op.kind + ")";

    std::vector<std::string> allowed = {"op", "description"};
    const bool muscleOp = op.kind == "lengthen_tendon" || op.kind == "shorten_tendon" || op.kind == "set" ||
                          op.kind == "scale";
    if (muscleOp) allowed.insert(allowed.end(), {"muscles", "muscle"});
    if (op.kind == "lengthen_tendon" || op.kind == "shorten_tendon") allowed.push_back("amount");
    if (op.kind == "set") allowed.insert(allowed.end(), {"parameter", "value", "function"});
    if (op.kind == "scale") allowed.insert(allowed.end(), {"parameter", "factor"});
    if (op.kind == "transfer")
        allowed.insert(allowed.end(), {"muscle", "end", "landmark", "segment", "location", "via", "remove"});
    if (op.kind == "move_point") allowed.insert(allowed.end(), {"muscle", "point", "landmark", "segment", "location"});
    if (op.kind == "add_point")
        allowed.insert(allowed.end(), {"muscle", "point", "after", "landmark", "segment", "location"});
    if (op.kind == "remove_point") allowed.insert(allowed.end(), {"muscle", "point", "points"});
    if (op.kind == "osteotomy") allowed.insert(allowed.end(), {"joint", "frame", "axis", "angle", "rotation", "translation"});

    std::vector<Entry> f;
    entries(node, where, element, allowed, f);
    for (const auto& e : f) op.keyWhere[e.key] = e.where;
    auto required = [&](const char* key) -> const Entry* {
        const Entry* e = find(f, key);
        if (!e) add(where, element, std::string("missing required key '") + key + "'");
        return e;
    };
    if (const Entry* d = find(f, "description")) text(*d, element, op.description);

    // The muscles: `muscle:` for the point operations, `muscles:` or `muscle:` for the others.
    const Entry* muscles = find(f, "muscles");
    const Entry* muscle = find(f, "muscle");
    if (muscles && muscle)
        add(muscle->where, element, "give either muscle or muscles, not both");
    else if (muscles)
        names(*muscles, element, op.muscles, op.muscleWhere);
    else if (muscle) {
        std::string name;
        if (text(*muscle, element, name)) {
            op.muscles.push_back(name);
            op.muscleWhere.push_back(muscle->where);
        }
    } else if (op.kind != "osteotomy") {
        add(where, element, muscleOp ? "missing required key 'muscles' (or 'muscle')" : "missing required key 'muscle'");
    }
    if (!muscleOp && !op.muscles.empty() && op.muscles[0].rfind("group:", 0) == 0)
        add(op.muscleWhere[0], element, "muscle: name one muscle, not a group");
    const std::string who = muscleList(op);

    std::string written;  // an amount as the plan wrote it, for the description
    std::string summary;
    if (op.kind == "lengthen_tendon" || op.kind == "shorten_tendon") {
        if (const Entry* e = required("amount"))
            if (amount(*e, element, Quantity::LengthOrPercent, op.amount, op.percent, &written) && !(op.amount > 0))
                add(e->where, element,
                    "amount must be > 0, got '" + written + "'" +
                        (op.kind == "lengthen_tendon" ? " (to shorten, use shorten_tendon)" : " (to lengthen, use lengthen_tendon)"));
        summary = std::string(op.kind == "lengthen_tendon" ? "lengthen" : "shorten") + " the tendon of " + who +
                  " by " + written;
    } else if (op.kind == "set") {
        const Entry* p = required("parameter");
        const Entry* value = find(f, "value");
        const Entry* fn = find(f, "function");
        if (p && text(*p, element, op.parameter)) {
            const MuscleParameterInfo* info = findMuscleParameter(op.parameter);
            if (value && fn) {
                add(fn->where, element, "give either value (a parameter) or function (a curve), not both");
            } else if (info) {
                if (fn) add(fn->where, element, "'" + op.parameter + "' is a muscle parameter: give its value, not a function");
                else if (!value) add(where, element, "missing required key 'value'");
                else if (amount(*value, element, quantityOf(info->dimension), op.amount, op.percent, &written)) {
                    if (info->dimension == ParameterDimension::Angle && (op.amount < 0 || op.amount >= M_PI / 2))
                        add(value->where, element, op.parameter + " must be in [0, 90) degrees, got '" + written + "'");
                    else if (info->mustBePositive && !(op.amount > 0))
                        add(value->where, element, op.parameter + " must be > 0, got '" + written + "'");
                    else if (!info->mustBePositive && op.amount < 0)
                        add(value->where, element, op.parameter + " must be >= 0, got '" + written + "'");
                }
                summary = "set " + op.parameter + " of " + who + " to " + written;
            } else if (value) {
                std::vector<std::string> known;
                for (const auto& k : knownMuscleParameters()) known.push_back(k.name);
                add(p->where, element,
                    "unknown muscle parameter '" + op.parameter + "' (known: " + joinNames(known) +
                        "); a curve is set with 'function:'");
            } else if (!fn) {
                add(where, element, "missing required key 'value' (a parameter) or 'function' (a curve)");
            } else {
                op.hasCurve = true;
                if (fn->value.IsScalar())
                    text(*fn, element, op.curveRef);  // a named curve of the model
                else
                    function(fn->value, fn->where, element, "function", op.curve);
                summary = "set curve " + op.parameter + " of " + who +
                          (op.curveRef.empty() ? " to an inline function" : " to " + op.curveRef);
            }
        }
    } else if (op.kind == "scale") {
        const Entry* p = required("parameter");
        if (p) text(*p, element, op.parameter);
        if (const Entry* e = required("factor")) {
            bool percent = false;
            if (amount(*e, element, Quantity::Factor, op.amount, percent, &written) && !(op.amount > 0))
                add(e->where, element, "scale factor must be > 0, got '" + written + "'");
        }
        summary = "scale " + op.parameter + " of " + who + " by " + written;
    } else if (op.kind == "transfer") {
        if (const Entry* e = required("end"))
            if (text(*e, element, op.end) && op.end != "origin" && op.end != "insertion")
                add(e->where, element, "end must be origin or insertion, got '" + op.end + "'");
        target(f, element, op, "the new attachment");
        if (const Entry* e = find(f, "via")) viaPoints(*e, element, op);
        if (const Entry* e = find(f, "remove")) names(*e, element, op.removePoints, op.removeWhere);
        std::vector<std::string> via;
        for (size_t i = 0; i < op.viaPoints.size(); ++i)
            via.push_back(op.viaLandmarks[i].empty() ? op.viaPoints[i].name : op.viaLandmarks[i]);
        summary = "transfer the " + op.end + " of " + who + " to " +
                  (op.landmark.empty() ? op.segment : op.landmark) + (via.empty() ? "" : " via " + joinNames(via)) +
                  (op.removePoints.empty() ? "" : "; remove " + joinNames(op.removePoints));
    } else if (op.kind == "move_point" || op.kind == "add_point") {
        if (const Entry* e = required("point")) text(*e, element, op.point);
        if (op.kind == "add_point")
            if (const Entry* e = required("after")) text(*e, element, op.after);
        target(f, element, op, op.kind == "add_point" ? "the new point" : "the point's new place");
        summary = (op.kind == "move_point" ? "move " + who + " point " + op.point + " to "
                                           : "add " + who + " point " + op.point + " after " + op.after + " at ") +
                  (op.landmark.empty() ? op.segment : op.landmark);
    } else if (op.kind == "remove_point") {
        const Entry* one = find(f, "point");
        const Entry* many = find(f, "points");
        if (one && many) add(many->where, element, "give either point or points, not both");
        else if (one || many) names(one ? *one : *many, element, op.removePoints, op.removeWhere);
        else add(where, element, "missing required key 'point' (or 'points')");
        if (op.removePoints.size() == 1) op.point = op.removePoints[0];
        summary = "remove " + who + " point(s) " + joinNames(op.removePoints);
    } else if (op.kind == "osteotomy") {
        if (const Entry* e = required("joint")) text(*e, element, op.joint);
        if (const Entry* e = required("frame"))
            if (text(*e, element, op.frame) && op.frame != "child" && op.frame != "parent")
                add(e->where, element, "frame must be child (frame_in_child) or parent (frame_in_parent), got '" +
                                           op.frame + "'");
        const Entry* axis = find(f, "axis");
        const Entry* angle = find(f, "angle");
        const Entry* rotation = find(f, "rotation");
        const Entry* translation = find(f, "translation");
        if (rotation && (axis || angle)) {
            add(rotation->where, element, "give either axis and angle or rotation, not both");
        } else if (axis || angle) {
            if (!axis || !angle) add(where, element, std::string("missing required key '") + (axis ? "angle" : "axis") + "'");
            if (axis && vector3(*axis, element, Quantity::Number, op.axis) &&
                !(op.axis[0] * op.axis[0] + op.axis[1] * op.axis[1] + op.axis[2] * op.axis[2] > 0))
                add(axis->where, element, "axis must be non-zero");
            bool percent = false;
            if (angle) amount(*angle, element, Quantity::Angle, op.angle, percent, &written);
        } else if (rotation) {
            vector3(*rotation, element, Quantity::Angle, op.rotation);
        } else if (!translation) {
            add(where, element, "an osteotomy needs axis and angle, rotation, or translation");
        }
        if (translation) vector3(*translation, element, Quantity::Length, op.translation);
        summary = "osteotomy at " + op.joint + " (" + op.frame + " frame)" +
                  (angle ? ": turn " + written + " about [" + formatSI(op.axis[0]) + ", " + formatSI(op.axis[1]) + ", " +
                               formatSI(op.axis[2]) + "]"
                         : rotation ? ": rotate" : "") +
                  (translation ? ", translate" : "");
    }
    if (op.description.empty()) op.description = summary;
    return op;
}

SurgeryPlan PlanReader::read(const YAML::Node& root) {
    SurgeryPlan plan;
    plan.file = file_;
    const SourceLocation top{file_, 1};
    if (root.IsNull()) {
        add(top, "", "the file is empty; a surgery plan starts with 'sinew_surgery_plan: 1'");
        return plan;
    }
    if (!root.IsMap()) {
        add(loc(root.Mark()), "", "expected a map starting with 'sinew_surgery_plan: 1', got " + describe(root));
        return plan;
    }
    const YAML::Node version = root["sinew_surgery_plan"];
    if (!version) {
        add(top, "", "missing required key 'sinew_surgery_plan' (the format version: 1)");
        return plan;
    }
    if (!version.IsScalar() || version.Scalar() != "1") {
        add(loc(version.Mark()), "", "sinew_surgery_plan: unsupported version " + describe(version) + " (expected 1)");
        return plan;
    }
    std::vector<Entry> f;
    entries(root, top, "", {"sinew_surgery_plan", "name", "description", "operations"}, f);
    if (const Entry* e = find(f, "name")) text(*e, "", plan.name);
    else add(top, "", "missing required key 'name'");
    if (const Entry* e = find(f, "description")) {
        if (e->value.IsScalar()) plan.description = e->value.Scalar();
        else add(e->where, "", "description: expected text, got " + describe(e->value));
    }
    const Entry* ops = find(f, "operations");
    if (!ops) {
        add(top, "", "missing required key 'operations'");
        return plan;
    }
    if (ops->value.IsNull()) return plan;
    if (!ops->value.IsSequence()) {
        add(ops->where, "", "operations: expected a list of operations, got " + describe(ops->value));
        return plan;
    }
    for (size_t i = 0; i < ops->value.size(); ++i) {
        const YAML::Node item = ops->value[i];
        const SourceLocation where = item.Mark().is_null() ? ops->where : loc(item.Mark());
        plan.operations.push_back(readOperation(item, where, static_cast<int>(i) + 1));
    }
    return plan;
}

}  // namespace

namespace {
// Where a second document starts: its '---' line (LoadAll gives only its first node's).
class SecondDocument : public YAML::EventHandler {
public:
    int documents = 0;
    YAML::Mark mark;
    void OnDocumentStart(const YAML::Mark& m) override {
        if (++documents == 2) mark = m;
    }
    void OnDocumentEnd() override {}
    void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
    void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
    void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string&) override {}
    void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnSequenceEnd() override {}
    void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {}
    void OnMapEnd() override {}
};

// Reads a plan from the stream `open` gives (a file or text), reporting every problem at once, by line.
template <class Open>
SurgeryPlan readPlan(const std::string& name, Open open) {
    PlanReader reader(name);
    SurgeryPlan plan;
    try {
        // A second document after '---' is never what the author meant, and Load
        // would drop it silently. Documents are counted by at most two calls of
        // the parser: YAML::LoadAll never returns on some malformed text (its
        // parser keeps finding empty documents; the fuzzer found it).
        SecondDocument second;
        {
            const auto in = open();  // the parser reads it as it goes: it must outlive the parser
            YAML::Parser parser(*in);
            for (int k = 0; k < 2 && parser.HandleNextDocument(second); ++k) {}
        }
        if (second.documents >= 2)
            reader.add(reader.loc(second.mark), "", "a second YAML document (after '---'); a surgery plan holds one document");
        else
            plan = reader.read(YAML::Load(*open()));
    } catch (const YAML::BadFile&) {
        reader.add({name, 0}, "", "cannot open surgery plan file");
    } catch (const YAML::Exception& e) {
        reader.add(reader.loc(e.mark), "", "malformed YAML: " + e.msg);
    }
    auto& found = reader.problems();
    if (!found.empty()) {
        std::stable_sort(found.begin(), found.end(),
                         [](const Diagnostic& a, const Diagnostic& b) { return a.where.line < b.where.line; });
        throw ModelError(std::move(found));
    }
    return plan;
}
}  // namespace

SurgeryPlan readSurgeryPlan(const std::string& path) {
    // As readModelFile says it: a folder opens as a stream that fails on the
    // first read, which yaml-cpp reports as an internal stream error.
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || S_ISDIR(st.st_mode) || ::access(path.c_str(), R_OK) != 0)
        throw ModelError(SourceLocation{path, 0}, "", "cannot open surgery plan file (no such file or not readable)");
    return readPlan(path, [&] {
        auto in = std::make_unique<std::ifstream>(path, std::ios::binary);
        if (!*in) throw YAML::BadFile(path);
        return in;
    });
}

// The same for a plan held in memory (a plan a browser sends); `name` stands for the file in messages.
SurgeryPlan readSurgeryPlanText(const std::string& text, const std::string& name) {
    return readPlan(name, [&] { return std::make_unique<std::istringstream>(text); });
}

}  // namespace sinew
