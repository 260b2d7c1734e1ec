#include "numbers.h"

#include <charconv>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

namespace sinew::yaml {
namespace {

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

std::string format(double v, int precision) {
    char buf[40];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, precision);
    return std::string(buf, r.ptr);
}

bool isOneOf(const std::string& s, std::initializer_list<const char*> options) {
    for (const char* o : options)
        if (s == o) return true;
    return false;
}

}  // namespace

bool parseNumber(const std::string& text, double& value, bool* outOfRange) {
    if (outOfRange) *outOfRange = false;
    // YAML 1.2 core schema spellings of the non-finite values.
    if (isOneOf(text, {".nan", ".NaN", ".NAN"})) {
        value = std::numeric_limits<double>::quiet_NaN();
        return true;
    }
    if (isOneOf(text, {".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF"})) {
        value = std::numeric_limits<double>::infinity();
        return true;
    }
    if (isOneOf(text, {"-.inf", "-.Inf", "-.INF"})) {
        value = -std::numeric_limits<double>::infinity();
        return true;
    }
    const char* begin = text.data();
    const char* end = begin + text.size();
    const bool plus = begin != end && *begin == '+';
    if (plus) ++begin;  // from_chars refuses a leading '+'
    const char* digits = begin != end && *begin == '-' && !plus ? begin + 1 : begin;
    // from_chars would also take "nan" and "inf", which YAML reads as text.
    if (digits == end || !(std::isdigit(static_cast<unsigned char>(*digits)) || *digits == '.')) return false;
    const auto r = std::from_chars(begin, end, value);
    if (outOfRange) *outOfRange = r.ec == std::errc::result_out_of_range && r.ptr == end;
    return r.ec == std::errc() && r.ptr == end;
}

std::string formatNumber(double value) {
    if (std::isnan(value)) return ".nan";
    if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
    for (int precision : {15, 16}) {
        const std::string s = format(value, precision);
        double back = 0;
        if (parseNumber(s, back) && sameBits(back, value)) return s;
    }
    return format(value, 17);
}

// The shortest text of a value near the guess that maps exactly onto `si`, or "".
std::string exactText(double si, const Scale& scale, double& nearest) {
    constexpr int kSteps = 8;  // a few ulps around the guess cover every exact preimage
    const double guess = scale.guessFileValue(si);
    double candidates[2 * kSteps + 1];
    candidates[0] = guess;
    double up = guess, down = guess;
    for (int i = 1; i <= kSteps; ++i) {
        up = std::nextafter(up, std::numeric_limits<double>::infinity());
        down = std::nextafter(down, -std::numeric_limits<double>::infinity());
        candidates[2 * i - 1] = up;
        candidates[2 * i] = down;
    }
    std::string best;
    nearest = guess;
    for (double c : candidates) {
        if (std::fabs(scale.toSI(c) - si) < std::fabs(scale.toSI(nearest) - si)) nearest = c;
        for (int precision : {15, 16, 17}) {
            const std::string s = format(c, precision);
            double back = 0;
            if (!parseNumber(s, back) || !sameBits(scale.toSI(back), si)) continue;
            if (best.empty() || s.size() < best.size()) best = s;
            break;  // more digits of the same candidate cannot be shorter
        }
    }
    return best;
}

std::string formatInFileUnits(double si, const Scale& scale) {
    if (!std::isfinite(si) || scale.isIdentity()) return formatNumber(si);
    double nearest = 0;
    std::string text = exactText(si, scale, nearest);
    if (!text.empty()) return text;
    // Write what the next load will hold, found the same way a later save
    // finds it, so that later saves are byte-identical.
    double unused = 0;
    text = exactText(scale.toSI(nearest), scale, unused);
    return text.empty() ? formatNumber(nearest) : text;
}

}  // namespace sinew::yaml
