// Moment arm by Jacobian against central finite differences of the length.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace sinew {
class Model;
namespace test {

struct MomentArmCheck {
    double maxError = 0.0;        ///< max |r_jacobian - r_fd| over everything checked (m)
    std::string worst;            ///< where it occurred
    int posesChecked = 0;
    int posesSkipped = 0;         ///< within `switchMargin` of a conditional point's switch
    long comparisons = 0;         ///< (pose, muscle, coordinate) triples compared
    long nonZeroSpanned = 0;      ///< spanned comparisons with |r| > 1 mm
};

/// Seeded random poses uniform within each coordinate's range (shrunk by
/// `margin` at both ends). For every muscle and every independent coordinate
/// (spanned or not), compares the moment arm with -(L(q+h) - L(q-h)) / 2h.
MomentArmCheck checkMomentArms(const Model& model, int numPoses, uint32_t seed, double h = 1e-5,
                               double switchMargin = 1e-3, double margin = 1e-3);

}  // namespace test
}  // namespace sinew
