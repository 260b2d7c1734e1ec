#include "support/moment_arm_check.h"

#include <cmath>
#include <random>

#include "model/model.h"
#include "path/geometry_workspace.h"

namespace sinew::test {

namespace {
// True if q is within `margin` of a switch of one of the muscle's conditional points.
bool nearSwitch(const ModelSpec& spec, const Model& model, int muscle, const std::vector<double>& q, double margin) {
    for (const auto& p : spec.muscles[muscle].path) {
        if (p.kind != PathPointKind::Conditional) continue;
        const int c = model.findCoordinate(p.coordinate);
        if (std::abs(q[c] - (p.rangeMin - 1e-5)) < margin || std::abs(q[c] - (p.rangeMax + 1e-5)) < margin)
            return true;
    }
    return false;
}
}  // namespace

MomentArmCheck checkMomentArms(const Model& model, int numPoses, uint32_t seed, double h, double switchMargin,
                               double margin) {
    const auto& coords = model.coordinates();
    const int nc = static_cast<int>(coords.size());
    std::mt19937 rng(seed);
    GeometryWorkspace ws(model), probe(model);
    MomentArmCheck out;
    std::vector<double> arms(nc);
    for (int p = 0; p < numPoses; ++p) {
        std::vector<double> q(nc);
        for (int c = 0; c < nc; ++c) {
            std::uniform_real_distribution<double> d(coords[c].rangeMin + margin, coords[c].rangeMax - margin);
            q[c] = coords[c].locked ? coords[c].defaultValue : d(rng);
        }
        ws.setPose(q);
        bool skippedAny = false;
        for (int m = 0; m < model.numMuscles(); ++m) {
            if (nearSwitch(model.spec(), model, m, q, switchMargin)) {
                skippedAny = true;
                continue;
            }
            ws.lengthAndMomentArms(m, arms.data());
            for (int c = 0; c < nc; ++c) {
                std::vector<double> qp = q, qm = q;
                qp[c] += h;
                qm[c] -= h;
                probe.setPose(qp);
                const double Lp = probe.length(m);
                probe.setPose(qm);
                const double Lm = probe.length(m);
                const double fd = -(Lp - Lm) / (2 * h);
                const double err = std::abs(fd - arms[c]);
                ++out.comparisons;
                if (std::abs(arms[c]) > 1e-3) ++out.nonZeroSpanned;
                if (err > out.maxError) {
                    out.maxError = err;
                    out.worst = "pose " + std::to_string(p) + ", muscle " + model.muscleName(m) + ", coordinate " +
                                coords[c].name + ": jacobian " + std::to_string(arms[c]) + " fd " + std::to_string(fd);
                }
            }
        }
        (skippedAny ? out.posesSkipped : out.posesChecked)++;
    }
    return out;
}

}  // namespace sinew::test
