// Muscle excitations u(t) for forward dynamics, from the command line.
#pragma once

#include <memory>
#include <string>

#include "math/scalar_function.h"

namespace sinew {

/// Parses one excitation: "U" (constant), "step:U0:U1@T" (U0 before T s, U1
/// from T on), or "sin:MEAN:AMPLITUDE:HZ" (MEAN + AMPLITUDE sin(2 pi HZ t)).
/// Values outside [0, 1] are refused (a sinusoid's extremes included). Throws
/// ModelError (bad input) naming the text.
std::shared_ptr<const ScalarFunction> parseExcitation(const std::string& text);

/// The same for an actuator's control, refused outside [lo, hi] (its
/// min_control and max_control, which may be infinite).
std::shared_ptr<const ScalarFunction> parseControl(const std::string& text, double lo, double hi);

/// u(t) by linear interpolation of samples (t strictly increasing), held
/// constant outside them: excitations read from a file, which must not
/// overshoot [0, 1] as a spline would.
std::shared_ptr<const ScalarFunction> piecewiseLinear(std::vector<double> t, std::vector<double> u);

}  // namespace sinew
