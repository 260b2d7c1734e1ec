#include "math/signal_filter.h"

#include <cmath>
#include <stdexcept>

namespace sinew {

std::vector<double> padByReflection(const std::vector<double>& x, int pad) {
    const int n = static_cast<int>(x.size());
    if (pad <= 0 || n == 0) return x;
    if (n == 1) return std::vector<double>(static_cast<size_t>(1 + 2 * pad), x[0]);
    if (pad >= n) {
        // Reflect by what the signal allows, then again, until 2 pad samples are added.
        const int target = n + 2 * pad;
        std::vector<double> s = padByReflection(x, n - 1);
        while (static_cast<int>(s.size()) < target) {
            const int size = static_cast<int>(s.size());
            int p = (target - size) / 2;
            if (p >= size) p = size - 1;
            if (p <= 0) break;
            s = padByReflection(s, p);
        }
        return s;
    }
    std::vector<double> s(static_cast<size_t>(n + 2 * pad));
    for (int i = 0; i < pad; ++i) s[i] = 2.0 * x[0] - x[pad - i];
    for (int i = 0; i < n; ++i) s[pad + i] = x[i];
    for (int k = 0; k < pad; ++k) s[pad + n + k] = 2.0 * x[n - 1] - x[n - 2 - k];
    return s;
}

LowpassResult lowpassButterworth(const std::vector<double>& x, double dt, double fc) {
    if (!(dt > 0) || !(fc > 0) || x.size() < 4)
        throw std::invalid_argument("lowpassButterworth: needs dt > 0, a cutoff > 0 and at least 4 samples");
    LowpassResult r;
    const double fs = 1.0 / dt;
    r.cutoff = fc >= 0.5 * fs ? 0.49 * fs : fc;
    // Third-order Butterworth prototype 1 / ((s + 1)(s^2 + s + 1)) at the
    // pre-warped cutoff w = tan(pi fc dt), through s -> (1 - z^-1) / (w (1 + z^-1)):
    // numerator w^3 (1 + z^-1)^3, denominator below (OpenSim/Common/Signal.cpp, LowpassIIR).
    const double w = std::tan(M_PI * r.cutoff * dt), w2 = w * w, w3 = w2 * w;
    const double d = (w + 1.0) * (w2 + w + 1.0);
    const double a[4] = {w3 / d, 3.0 * w3 / d, 3.0 * w3 / d, w3 / d};
    const double b[4] = {1.0, (3.0 * w3 + 2.0 * w2 - 2.0 * w - 3.0) / d, (3.0 * w3 - 2.0 * w2 - 2.0 * w + 3.0) / d,
                         (w - 1.0) * (w2 - w + 1.0) / d};
    const size_t n = x.size();
    const auto pass = [&](const std::vector<double>& in) {
        std::vector<double> out(n);
        for (size_t i = 0; i < 3; ++i) out[i] = in[i];
        for (size_t i = 3; i < n; ++i)
            out[i] = a[0] * in[i] + a[1] * in[i - 1] + a[2] * in[i - 2] + a[3] * in[i - 3] - b[1] * out[i - 1] -
                     b[2] * out[i - 2] - b[3] * out[i - 3];
        return out;
    };
    std::vector<double> forward = pass(x);
    std::vector<double> reversed(forward.rbegin(), forward.rend());
    std::vector<double> backward = pass(reversed);
    r.values.assign(backward.rbegin(), backward.rend());
    return r;
}

}  // namespace sinew
