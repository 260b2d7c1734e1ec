// Scaling a generic model to a subject, as OpenSim's ScaleTool does
// (OpenSim/Tools/ModelScaler.cpp, Simulation/Model/Model.cpp Model::scale):
// scale factors per segment from marker-pair measurements on a static trial
// and manual factors, then everything that lives in a segment's frame scaled
// by that segment's factors, the masses brought to the subject's, and each
// muscle's optimal fiber and tendon slack lengths kept in proportion to its
// musculotendon length in the default pose.
#pragma once

#include <string>
#include <vector>

#include "motion/marker_file.h"
#include "scaling/scale_setup.h"
#include "spec/diagnostics.h"
#include "spec/model_spec.h"

namespace sinew {

/// One marker pair of a measurement: its distances (m).
struct MarkerPairDistance {
    std::string first, second;
    double model = 0.0;          ///< between the model's markers in the default pose
    double experimental = 0.0;   ///< mean over the static trial's frames
};

/// A measurement as taken: its pairs and the factor they give (the mean of
/// experimental / model over the pairs).
struct MeasurementResult {
    std::string name;
    std::vector<MarkerPairDistance> pairs;
    double factor = 1.0;
};

struct ScaleFactors {
    /// ground first, then every segment in model order (OpenSim's ScaleSet of
    /// the model's bodies; a segment no step names keeps 1 1 1).
    std::vector<SegmentScale> segments;
    std::vector<MeasurementResult> measurements;  ///< the applied ones, in setup order
    size_t firstFrame = 0, lastFrame = 0;         ///< static-trial frames averaged (inclusive)

    /// The factors of a segment ("ground" included); nullptr if unknown.
    const Vec3d* find(const std::string& segment) const;
};

/// Scale factors by ModelScaler's rule: ground and every segment start at
/// 1 1 1; then, in `setup.scalingOrder`, each applied measurement sets the
/// named axes of its bodies to the mean over its marker pairs of (mean
/// distance over the static frames) / (distance between the model's markers
/// in the default pose), and each applied manual scale sets its segment's
/// three factors. The static frames are those MarkerData::findFrameRange
/// picks for setup.timeRange.
/// @param model the generic model with its markers (readMarkerSetFile first).
/// @param trial the static trial; may be null when no measurement is applied.
/// @throws ModelError naming the setup's file, line and element: a marker of a
/// measurement that the model or the trial lacks, a marker missing in every
/// static frame, a time range with no frame of the trial, measurements without
/// a trial, a measurement with no marker pair, a pair of coincident model
/// markers. A body of a measurement or manual scale that the model lacks is a
/// warning (OpenSim skips it), as is a marker missing in some static frames
/// (those frames are left out of that pair's mean).
ScaleFactors calcScaleFactors(const ModelSpec& model, const ModelScalerSetup& setup, const MarkerTrajectories* trial,
                              const DiagnosticPolicy& diagnostics = {});

/// What scaleModel() did besides the spec: the musculotendon lengths in the
/// default pose before and after, per muscle, and the total mass.
struct ScaleReport {
    std::vector<double> lengthBefore, lengthAfter;  ///< m, in ModelSpec::muscles order
    double totalMassBefore = 0.0, totalMassAfter = 0.0;  ///< kg
};

/// The generic model scaled by `scales` (Model::scale): for each segment S with
/// factors s (elementwise products written s * p):
/// - S's mass center, the joint frames' origins on S (the parent-side frame of
///   the joints S is the parent of, the child-side frame of S's own joint),
///   path points (fixed and conditional: their location; moving: each of
///   x(q), y(q), z(q) as Multiplier(s_i, f)), markers, landmarks and the origin
///   of wrap surfaces on S are multiplied by s; mesh scale factors by s;
/// - wrap surfaces' sizes by the length of the surface's axes scaled by s
///   (cylinder: radius by the mean over x and y, length by z; sphere: the mean
///   of s; ellipsoid: each semi-axis; torus: both radii by the mean over x, y);
/// - a joint's translation functions (other than a coordinate's identity) by
///   |axis| . s of its parent (OpenSim's SpatialTransform::scale), as
///   Multiplier functions; a coupling whose dependent coordinate is a
///   translation by s_x of its joint's parent;
/// - inertias as Body::scaleInertialProperties: by s^2 for uniform s (and the
///   masses by s_x s_y s_z unless `preserveMassDistribution`), else as a
///   cylinder about the axis of least inertia;
/// - then, if `subjectMass` > 0, every mass and inertia by subjectMass / total;
/// - each muscle's optimal_fiber_length and tendon_slack_length by its
///   musculotendon length in the default pose after / before
///   (ActivationFiberLengthMuscle::extendPostScale).
/// Segments missing from `scales` are not scaled.
/// @throws ModelError if the generic or scaled model cannot be built.
ModelSpec scaleModel(const ModelSpec& generic, const std::vector<SegmentScale>& scales, bool preserveMassDistribution,
                     double subjectMass, ScaleReport* report = nullptr);

}  // namespace sinew
