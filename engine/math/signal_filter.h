// The signal processing of OpenSim's InverseDynamicsTool on sampled
// coordinates (OpenSim/Common/Signal.cpp, OpenSim/Common/Storage.cpp): padding
// by point reflection and the zero-phase third-order Butterworth low-pass.
#pragma once

#include <vector>

namespace sinew {

/// The signal with `pad` samples before and after, each the point reflection
/// of the signal about its end sample (2 x_0 - x_k before, 2 x_{n-1} - x_{n-1-k}
/// after), which keeps the end value and slope (Signal::Pad). A pad of at
/// least the signal's length reflects the padded signal again until it is long
/// enough, as OpenSim does. Times are padded the same way.
std::vector<double> padByReflection(const std::vector<double>& x, int pad);

/// The result of lowpassButterworth: the filtered samples and the cutoff used.
struct LowpassResult {
    std::vector<double> values;
    double cutoff = 0.0;   ///< Hz: the one asked for, or 0.49 of the sampling rate if that was at or above half of it
};

/// Zero-phase low-pass of samples `dt` apart (s): a third-order Butterworth
/// filter from the bilinear transform with frequency pre-warping
/// (tan(pi fc dt)), run forwards and then backwards, so that the gain is
/// |H|^2: 1/2 at the cutoff `fc` (Hz), no phase shift, and 6th-order roll-off.
/// Like Signal::LowpassIIR, each pass starts from the first three input
/// samples as output (no initial-condition matching: pad the signal first).
/// A cutoff at or above half the sampling rate is lowered to 0.49 of it (said
/// in LowpassResult::cutoff). @pre dt > 0, fc > 0, x.size() >= 4.
LowpassResult lowpassButterworth(const std::vector<double>& x, double dt, double fc);

}  // namespace sinew
