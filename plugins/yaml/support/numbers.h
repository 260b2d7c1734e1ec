// Numbers as YAML text, exact both ways and independent of the C locale.
#pragma once

#include <string>

#include "units.h"

namespace sinew::yaml {

/// Parses a YAML number (also .nan, .inf, -.inf); false if `text` is not one.
/// `outOfRange`, if given, tells a number too large (or too small) for a double, such as 1e400.
bool parseNumber(const std::string& text, double& value, bool* outOfRange = nullptr);

/// The shortest of %.15g, %.16g, %.17g that parses back to the same bits.
std::string formatNumber(double value);

/// The text of a file value d with scale.toSI(d) bit-identical to `si`,
/// preferring the shortest text. Some radian values are the image of no
/// degree value (d -> d * pi/180 skips doubles); those get the nearest one
/// instead, which is then stable over further saves.
std::string formatInFileUnits(double si, const Scale& scale);

}  // namespace sinew::yaml
