#include "units.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <vector>

namespace sinew::yaml {
namespace {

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
    // The model files' factor, so that "8 deg" in a plan is the same radian value as "8" in a model file.
    static const std::vector<Unit> angle = {{"deg", kRadiansPerDegree, 1, false}, {"rad", 1, 1, false}};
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

std::string unitList(Quantity q) {
    std::string list;
    const auto& units = unitsOf(q);
    for (size_t i = 0; i < units.size(); ++i)
        list += std::string(i == 0 ? "" : i + 1 == units.size() ? " or " : ", ") + units[i].name;
    return list.empty() ? "none" : list;
}

bool isKnownUnit(const std::string& unit) {
    for (Quantity q : {Quantity::LengthOrPercent, Quantity::Angle, Quantity::Force, Quantity::Time, Quantity::PerTime})
        for (const Unit& u : unitsOf(q))
            if (unit == u.name) return true;
    return false;
}

bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

}  // namespace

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

const char* quantityExample(Quantity q) {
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

std::string trimBlanks(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    const size_t e = s.find_last_not_of(" \t");
    return s.substr(b, e - b + 1);
}

std::string parseAmount(const std::string& rawText, Quantity q, double& si, bool& percent) {
    const std::string text = trimBlanks(rawText);
    percent = false;
    if (text.empty())
        return "malformed amount '': expected " + std::string(quantityName(q)) + " such as " + quantityExample(q);
    // The leading number: an optional sign, digits with an optional point, an optional exponent.
    size_t i = 0;
    if (i < text.size() && (text[i] == '+' || text[i] == '-')) ++i;
    const size_t digitsStart = i;
    while (i < text.size() && (isDigit(text[i]) || text[i] == '.')) ++i;
    const bool hasDigits = std::any_of(text.begin() + digitsStart, text.begin() + i, isDigit);
    if (hasDigits && i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        size_t j = i + 1;
        if (j < text.size() && (text[j] == '+' || text[j] == '-')) ++j;
        if (j < text.size() && isDigit(text[j])) {
            while (j < text.size() && isDigit(text[j])) ++j;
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
               quantityExample(q);
    }
    if (!std::isfinite(value)) return "malformed amount '" + rawText + "': the number must be finite";
    const std::string unit = trimBlanks(text.substr(i));
    if (unit.empty()) {
        // Guessing wrong between degrees and radians is a 57-fold error. Zero is zero in both.
        if (q == Quantity::Angle && value != 0)
            return "an angle needs its unit: write '" + text + " deg' or '" + text + " rad'";
        si = value;
        return "";
    }
    for (const Unit& u : unitsOf(q))
        if (unit == u.name) {
            si = value * u.multiply / u.divide;
            percent = u.percent;
            return "";
        }
    if (unitsOf(q).empty()) return "malformed amount '" + rawText + "': expected a plain number, without a unit";
    return "malformed amount '" + rawText + "': " +
           (isKnownUnit(unit) ? "unit '" + unit + "' does not fit " + quantityName(q) : "unknown unit '" + unit + "'") +
           " (expected " + unitList(q) + ")";
}

}  // namespace sinew::yaml
