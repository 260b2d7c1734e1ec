// What a scaling run is told: OpenSim's ScaleTool setup (subject01_Setup_Scale.xml)
// or Sinew's YAML scale plan (docs/scale.md), read into one plain-data ScaleSetup,
// and OpenSim marker-set files that replace or add a model's markers.
//
// The readers are not on this floor: the XML ones live in plugins/osim/setup
// (static library sinew_osim_setup, tinyxml2), the YAML plan in
// plugins/yaml/scale_plan_reader.cpp (static library sinew_scale_plan_reader),
// so that the engine links neither; their callers link them.
#pragma once

#include <array>
#include <iosfwd>
#include <string>
#include <vector>

#include "spec/diagnostics.h"
#include "spec/model_spec.h"

namespace sinew {

/// OpenSim's Measurement: the mean ratio of experimental to model distance over
/// its marker pairs scales the listed bodies along the listed axes.
struct ScaleMeasurement {
    struct Body {
        std::string segment;
        std::array<bool, 3> axes{true, true, true};  ///< X, Y, Z
        SourceLocation where;
    };
    struct MarkerPair {
        std::string first, second;
        SourceLocation where;
    };
    std::string name;
    bool apply = true;
    std::vector<MarkerPair> markerPairs;
    std::vector<Body> bodies;
    SourceLocation where;
};

/// OpenSim's Scale: manual factors for one segment.
struct ManualScale {
    std::string segment;
    Vec3d factors{1, 1, 1};
    bool apply = true;
    SourceLocation where;
};

/// OpenSim's IKMarkerTask: a marker's weight in the static-pose fit.
struct MarkerTask {
    std::string marker;
    double weight = 1.0;
    bool apply = true;
    SourceLocation where;
};

/// OpenSim's IKCoordinateTask: a coordinate held near a value in the static-pose fit.
struct CoordinateTask {
    enum class Value { Default, Manual, FromFile };
    std::string coordinate;
    double weight = 1.0;
    bool apply = true;
    Value valueType = Value::Default;
    double value = 0.0;   ///< Manual: rad or m, as OpenSim's MarkerPlacer uses <value> (unconverted)
    SourceLocation where;
};

/// OpenSim's ModelScaler.
struct ModelScalerSetup {
    bool apply = true;
    /// "measurements" and "manualScale", in the order applied.
    std::vector<std::string> scalingOrder{"measurements", "manualScale"};
    std::vector<ScaleMeasurement> measurements;
    std::vector<ManualScale> manualScales;
    std::string markerFile;           ///< static trial (.trc), absolute or relative to the working folder
    std::array<double, 2> timeRange{-1e300, 1e300};  ///< s
    bool hasTimeRange = false;
    bool preserveMassDistribution = true;
    std::string outputModelFile, outputScaleFile;  ///< names as given (Sinew writes into --out)
    SourceLocation where, markerFileWhere, timeRangeWhere;
};

/// OpenSim's MarkerPlacer.
struct MarkerPlacerSetup {
    bool apply = true;
    std::vector<MarkerTask> markerTasks;
    std::vector<CoordinateTask> coordinateTasks;
    std::string markerFile;
    std::string coordinateFile;       ///< "" when none
    std::array<double, 2> timeRange{-1e300, 1e300};
    bool hasTimeRange = false;
    double maxMarkerMovement = -1.0;  ///< m; negative: no limit
    std::string outputMotionFile, outputModelFile, outputMarkerFile;
    SourceLocation where, markerFileWhere, timeRangeWhere;
};

struct ScaleSetup {
    std::string name;                 ///< the subject's (ScaleTool's name)
    std::string file;                 ///< the setup file as given
    double mass = -1.0;               ///< kg; <= 0: masses are not normalized
    double height = -1.0;             ///< mm, for information only (OpenSim's)
    double age = -1.0;
    std::string notes;
    std::string modelFile;            ///< generic model; "" when the command line gives it
    std::string markerSetFile;        ///< "" when none
    SourceLocation where, modelFileWhere, markerSetFileWhere;
    ModelScalerSetup scaler;
    MarkerPlacerSetup placer;
};

/// One segment's scale factors along its X, Y and Z axes (OpenSim's Scale).
struct SegmentScale {
    std::string segment;              ///< a segment's name, or "ground"
    Vec3d factors{1, 1, 1};
};

/// "Unassigned" and "" mean no file in OpenSim's setups.
bool isUnassignedFile(const std::string& name);

/// `name` as a path: unchanged if absolute or empty, else relative to the folder of `setupFile`.
std::string resolveRelativeTo(const std::string& setupFile, const std::string& name);

/// Reads an OpenSim ScaleTool setup, 2.x/3.x (OpenSimDocument Version 20302)
/// or 4.x layout. File names in it are resolved relative to the setup's
/// folder (OpenSim's getPathToSubject). Defined in plugins/osim/setup.
/// @throws ModelError naming file, line and element: malformed XML, no
/// <ScaleTool>, a value that is not a number or a flag, a marker pair that is
/// not two names, axes other than X Y Z, a scaling_order entry other than
/// measurements or manualScale, a time_range that is not two increasing times.
ScaleSetup readScaleSetup(const std::string& path, const DiagnosticPolicy& diagnostics = {});

/// Reads Sinew's YAML scale plan (docs/scale.md): the same content as a
/// ScaleTool setup, lengths and angles with units. Defined in
/// plugins/yaml/scale_plan_reader.cpp.
/// @throws ModelError naming file, line and element, every problem of the file at once.
ScaleSetup readScalePlan(const std::string& path, const DiagnosticPolicy& diagnostics = {});

/// Reads an OpenSim marker-set file (<MarkerSet> of <Marker>s, each with
/// <body> (2.x/3.x) or <socket_parent_frame> (4.x, "/bodyset/NAME" or a
/// segment's name), <location> (m) and <fixed>) and puts its markers into
/// `spec`: one with the name of a marker of the model replaces it, the others
/// are added (OpenSim's Model::updateMarkerSet). Defined in plugins/osim/setup.
/// @throws ModelError naming file, line and element: a marker on a body the
/// model does not have, a marker without a name, location or body, a file
/// that is not a marker set. Nothing is changed in `spec` then.
void readMarkerSetFile(const std::string& path, ModelSpec& spec, const DiagnosticPolicy& diagnostics = {});

/// Writes scale factors as OpenSim's ScaleTool writes output_scale_file (a
/// <ScaleSet> of <Scale> with <scales>, <segment>, <apply>), to `out`.
/// Defined in plugins/osim/setup.
void writeScaleSet(const std::vector<SegmentScale>& scales, std::ostream& out);

}  // namespace sinew
