// A muscle lifting a mass over a pulley, for forward-dynamics tests of the
// muscle models (tests/engine/simulation_test.cpp, tests/plugins/*_dynamics_test.cpp):
// a slider body under gravity, the muscle from a ground point 0.1 m beside the
// pulley over a ground "pulley" point at height 1 m straight down to the load,
// so lMT = 0.1 + (1 - y) and dlMT/dt = -dy/dt with y the coordinate "height".
#pragma once

#include <array>
#include <string>

#include "spec/model_spec.h"
#include "table/table.h"

namespace sinew::test {

/// The model: one segment "load" of `mass` (kg) on joint "slide", coordinate
/// "height" in [0, 1] m starting at `height`, and `muscle` given the pulley path.
ModelSpec pulleyModel(MuscleSpec muscle, double mass, double height);

/// Musculotendon length (m) at load height y.
inline double pulleyLength(double y) { return 0.1 + (1.0 - y); }

/// The number in `column` of row `row`; throws std::runtime_error if no such column.
double cell(const Table& t, size_t row, const std::string& column);

/// One classical RK4 step of dx/dt = rate(t, x).
template <size_t N, class Rate>
std::array<double, N> rk4Step(const Rate& rate, double t, const std::array<double, N>& x, double h) {
    auto plus = [](std::array<double, N> a, const std::array<double, N>& b, double k) {
        for (size_t i = 0; i < N; ++i) a[i] += k * b[i];
        return a;
    };
    const auto k1 = rate(t, x), k2 = rate(t + h / 2, plus(x, k1, h / 2)), k3 = rate(t + h / 2, plus(x, k2, h / 2)),
               k4 = rate(t + h, plus(x, k3, h));
    std::array<double, N> out = x;
    for (size_t i = 0; i < N; ++i) out[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    return out;
}

}  // namespace sinew::test
