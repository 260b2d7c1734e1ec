// Small models built in code for engine tests.
#pragma once

#include "spec/model_spec.h"

namespace sinew::test {

/// A thigh, shank, patella and foot: a 3-rotation hip (FunctionBased), a knee
/// whose tibial translations are splines of the knee angle (the translation
/// term is 10-20 mm, comparable to the moment arms), a patella driven by the knee
/// through coupler splines (a driven frame), an oblique-axis ankle pin. Muscles:
/// a quadriceps over the patella with a conditional (wrapping) point, a
/// hamstring, a muscle with a moving point, and a biarticular calf.
/// `kneeTranslates` false replaces the knee splines by constants.
ModelSpec coupledKneeModel(bool kneeTranslates = true);

/// A base, an arm on a pin (shoulder), a finger with mass whose joint follows
/// the shoulder (rotation -1.5 q + 0.25 and a translation 0.02 m/rad along it,
/// through a coupling, like a URDF mimic joint), and a tip on its own pin
/// (wrist) below the finger. Three muscles: one over the finger joint, one from
/// the arm to the tip, and one from the base over the finger to the tip.
ModelSpec mimicArmModel();

}  // namespace sinew::test
