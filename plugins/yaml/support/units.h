// Units of Sinew's YAML files, in one place so that the model reader, its
// writer and the surgery plan reader cannot disagree: the one degree-to-radian
// factor, a file number's scale to SI, and amounts written with their unit
// ("1 cm", "8 deg", "10 %") as surgery plans give them (docs/surgery-plans.md).
#pragma once

#include <cmath>
#include <string>

namespace sinew::yaml {

/// The one degree-to-radian factor: a file angle d is d * kRadiansPerDegree inside.
constexpr double kRadiansPerDegree = M_PI / 180.0;

/// How a number in the file becomes SI: times `factor`, or divided by it (a
/// slope per degree). `factor` is kRadiansPerDegree or 1, and 1 is exact.
struct Scale {
    double factor = 1.0;
    bool divides = false;

    double toSI(double fileValue) const { return divides ? fileValue / factor : fileValue * factor; }
    /// A first guess at the file value whose toSI() is `si` (the writer refines it).
    double guessFileValue(double si) const { return divides ? si * factor : si / factor; }
    bool isIdentity() const { return factor == 1.0; }
};

/// The scales of a function's numbers: `x` for the abscissae, `y` for what it
/// yields (spline y, constant value, linear intercept), `slope` for y per x.
/// A multiplier's scale is a plain number and its inner function has the same scales.
struct FunctionScales {
    Scale x, y, slope;
};

/// What an amount measures, which fixes the units it may be written in.
enum class Quantity { Length, LengthOrPercent, Angle, Force, Time, PerTime, Factor, Number };

/// "a length", "an angle": for messages.
const char* quantityName(Quantity q);
/// "'1 cm', '5 mm' or '0.01' (m)": how such an amount is written.
const char* quantityExample(Quantity q);

/// A number with its unit: "1 cm", "10%", "0.01", "-20 deg", to SI. A bare
/// number is SI, except that a bare non-zero angle is refused (degrees and
/// radians are both common). Metric prefixes divide ("1 cm" is exactly 0.01).
/// @param[out] si the value in SI (m, rad, N, s, 1/s; a percentage as a fraction)
/// @param[out] percent whether it was written as a percentage
/// @return "" when read, else what is wrong ("unknown unit 'cmm' (expected m, cm, mm or %)").
std::string parseAmount(const std::string& text, Quantity q, double& si, bool& percent);

/// `text` without leading and trailing blanks and tabs.
std::string trimBlanks(const std::string& text);

}  // namespace sinew::yaml
