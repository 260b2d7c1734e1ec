// Marker placement, as OpenSim's MarkerPlacer (OpenSim/Tools/MarkerPlacer.cpp):
// the static trial averaged over its time range, the pose that best fits the
// model's markers to it (weighted least squares, with coordinate tasks), then
// every marker that is not `fixed` moved onto its experimental position, in
// its segment's frame.
#pragma once

#include <string>
#include <vector>

#include "motion/marker_file.h"
#include "scaling/scale_setup.h"
#include "spec/diagnostics.h"
#include "spec/model_spec.h"

namespace sinew {

class Model;

/// One marker's target in a single-frame fit.
struct MarkerTarget {
    std::string marker;   ///< a ModelSpec::markers name
    Vec3d position{0, 0, 0};  ///< m, in ground
    double weight = 1.0;
};

/// One coordinate held near a value in the fit (an IKCoordinateTask).
struct CoordinateTarget {
    int coordinate = -1;  ///< index into Model::coordinates()
    double value = 0.0;   ///< rad or m
    double weight = 1.0;
};

/// The pose found and how well it fits.
struct StaticPoseFit {
    std::vector<double> pose;      ///< rad or m, Model::coordinates() order
    double rmsError = 0.0;         ///< m, over the markers fitted (unweighted, as OpenSim reports)
    double maxError = 0.0;         ///< m
    std::string worstMarker;
    int iterations = 0;
};

/// The pose minimizing sum_i w_i |p_i(q) - x_i|^2 / sum_i w_i + sum_c w_c (q_c - v_c)^2
/// (OpenSim's InverseKinematicsSolver objective: Simbody's Markers goal, a
/// weighted mean, beside the coordinate goals; coupled coordinates followed
/// exactly), from `initialPose`, within the ranges of clamped coordinates and
/// with locked coordinates at their defaults. Levenberg-Marquardt on the exact
/// marker Jacobians (GeometryWorkspace::stationJacobian).
/// @throws ModelError if no marker has a positive weight.
StaticPoseFit fitStaticPose(const Model& model, const std::vector<MarkerTarget>& markers,
                            const std::vector<CoordinateTarget>& coordinates, const std::vector<double>& initialPose);

/// What placeMarkers() did.
struct MarkerPlacement {
    StaticPoseFit fit;
    MarkerTrajectories averaged;            ///< the one averaged frame
    std::vector<std::string> moved;         ///< markers moved onto the trial's
    std::vector<std::string> removed;       ///< model markers not in the trial (OpenSim deletes them)
};

/// MarkerPlacer::processModel on a (scaled) model: the trial's frames averaged
/// over setup.timeRange (clipped to the trial, MarkerData::averageFrames with
/// setup.maxMarkerMovement), markers the trial lacks removed from the model
/// (Model::deleteUnusedMarkers), the static pose fitted with the applied
/// marker tasks' weights (only markers with a task are fitted, as
/// MarkersReference with a weight set) and the coordinate tasks (default_value:
/// the coordinate's default; manual_value: <value>), then each non-fixed marker
/// that has a position in the averaged frame moved onto it in its segment's
/// frame. Returns the model with the markers placed.
/// @throws ModelError naming the setup's file, line and element: a marker task
/// naming a marker the model lacks, a coordinate task naming a coordinate the
/// model lacks or that is dependent, a from_file task (coordinate files are not
/// read), a time range with no frame of the trial, no marker to fit.
ModelSpec placeMarkers(const ModelSpec& scaled, const MarkerPlacerSetup& setup, const MarkerTrajectories& trial,
                       const DiagnosticPolicy& diagnostics, MarkerPlacement* placement = nullptr);

}  // namespace sinew
