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

/// The static pose found and how well it fits.
struct StaticPoseFit {
    std::vector<double> pose;      ///< rad or m, Model::coordinates() order
    double rmsError = 0.0;         ///< m, over the markers fitted (unweighted, as OpenSim reports)
    double maxError = 0.0;         ///< m
    std::string worstMarker;
    int iterations = 0;
};

/// What placeMarkers() did.
struct MarkerPlacement {
    /// The static pose the markers are placed at: OpenSim's, where
    /// assembleFrameAsOpenSim covers the model (asOpenSim), else exactFit.
    StaticPoseFit fit;
    /// The exact least-squares minimum (solveInverseKinematics), which OpenSim's
    /// Assembler, stopped at accuracy 1e-4, does not reach.
    StaticPoseFit exactFit;
    bool asOpenSim = false;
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
/// the coordinate's default; manual_value: <value>) by inverse kinematics of
/// that one frame (solveInverseKinematics, engine/inverse; then, as OpenSim
/// stops there, Simbody's Assembler at accuracy 1e-4 from the default pose:
/// assembleFrameAsOpenSim), then each non-fixed marker
/// that has a position in the averaged frame moved onto it in its segment's
/// frame. Returns the model with the markers placed.
/// @throws ModelError naming the setup's file, line and element: a marker task
/// naming a marker the model lacks, a coordinate task naming a coordinate the
/// model lacks or that is dependent, a from_file task (coordinate files are not
/// read), a time range with no frame of the trial, no marker to fit.
ModelSpec placeMarkers(const ModelSpec& scaled, const MarkerPlacerSetup& setup, const MarkerTrajectories& trial,
                       const DiagnosticPolicy& diagnostics, MarkerPlacement* placement = nullptr);

}  // namespace sinew
