// q(t) = mean + amplitude sin(2 pi hz t + phase) as a ScalarFunction, with its
// exact derivatives: the analytic motion of the dynamics tests.
#pragma once

#include <cmath>

#include "math/scalar_function.h"

namespace sinew::test {

class Sine final : public ScalarFunction {
public:
    Sine(double mean, double amplitude, double hz, double phase)
        : mean_(mean), amplitude_(amplitude), w_(2 * M_PI * hz), phase_(phase) {}
    double value(double t) const override { return mean_ + amplitude_ * std::sin(w_ * t + phase_); }
    double derivative(double t, int order) const override {
        return amplitude_ * std::pow(w_, order) * std::sin(w_ * t + phase_ + order * M_PI / 2);
    }

private:
    double mean_, amplitude_, w_, phase_;
};

}  // namespace sinew::test
