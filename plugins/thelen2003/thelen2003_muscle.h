// Thelen (2003) musculotendon curves, as OpenSim's Thelen2003Muscle evaluates
// them, in static equilibrium: the "thelen2003" muscle model (README.md).
#pragma once

#include <memory>

#include "fixed_width_equilibrium.h"

namespace sinew::thelen2003 {

/// The curve shapes, OpenSim's defaults unless the muscle gives them.
struct CurveShapes {
    double fmaxTendonStrain = 0.033;  ///< e0T: tendon strain at F0
    double fmaxMuscleStrain = 0.6;    ///< e0M: passive fiber strain at F0
    double kshapeActive = 0.45;       ///< gamma: active force-length width
    double kshapePassive = 5.0;       ///< kPE: passive exponential shape
};

/// fl(l) = exp(-(l - 1)^2 / gamma)  (Thelen 2003, eq. 2).
double activeForceLength(const CurveShapes& s, double normalizedFiberLength);
/// fp(l) = (exp(kPE (l - 1) / e0M) - 1) / (exp(kPE) - 1) for l > 1, else 0  (eq. 3).
double passiveForceLength(const CurveShapes& s, double normalizedFiberLength);
/// ft(e): exponential toe to (eToe, 0.33), then linear through (e0T, 1)  (eq. 4, with
/// OpenSim's exact eToe = 99 e0T e^3 / (166 e^3 - 67) for the paper's 0.609 e0T).
double tendonForceStrain(const CurveShapes& s, double strain);

class Thelen2003Muscle final : public MuscleModel {
public:
    /// Throws ModelError naming the muscle for missing or bad parameters.
    Thelen2003Muscle(const MuscleSpec& muscle, bool rigidTendon);
    MuscleEquilibrium equilibrium(double lMT, double a) const override;
    // A new object from the changed spec, then assigned: as create() would
    // build it, and nothing changes if the constructor throws.
    void setParameters(const MuscleSpec& muscle) override { *this = Thelen2003Muscle(muscle, muscle_.rigidTendon); }
    std::unique_ptr<MuscleModel> withParameters(const MuscleSpec& muscle) const override {
        return std::make_unique<Thelen2003Muscle>(muscle, muscle_.rigidTendon);
    }
    bool rigidTendon() const override { return muscle_.rigidTendon; }

private:
    hill::HillMuscle muscle_;
    CurveShapes shapes_;
};

class Thelen2003Factory final : public MuscleModelFactory {
public:
    std::string description() const override;
    std::unique_ptr<MuscleModel> create(const MuscleSpec& muscle, bool rigidTendon) const override;
    std::vector<OpenSimMuscleClass> openSimClasses() const override;
};

}  // namespace sinew::thelen2003
