// OpenSim's InverseKinematicsTool setup file (Setup_IK.xml), as a plain struct.
//
// Reading it is not the engine's: readInverseKinematicsSetup is defined in
// plugins/osim/ik_setup_reader.cpp (CMake target sinew_osim_ik_setup, which its
// callers link), so that only plugins/osim links tinyxml2.
#pragma once

#include <string>
#include <vector>

#include "inverse/inverse_kinematics.h"
#include "spec/diagnostics.h"

namespace sinew {

struct InverseKinematicsSetup {
    std::string file;               ///< the setup file, as given
    std::string name;               ///< the tool's name (OpenSim names its outputs after it)
    /// Files named by the setup, relative to its folder already ("" when unassigned).
    std::string modelFile, markerFile, coordinateFile, outputMotionFile;
    SourceLocation modelFileWhere, markerFileWhere, coordinateFileWhere;
    bool hasTimeRange = false;
    double startTime = 0, endTime = 0;  ///< s
    SourceLocation timeRangeWhere;
    double accuracy = 1e-5;         ///< OpenSim's default
    double constraintWeight = 0;    ///< 0 when absent (OpenSim: infinite, constraints enforced)
    /// The applied IKMarkerTasks (apply=true) and IKCoordinateTasks, in file
    /// order, each with its line. A from_file task has no trajectory yet: the
    /// caller reads coordinateFile and fills it.
    std::vector<IKMarkerWeight> markerTasks;
    std::vector<IKCoordinateTask> coordinateTasks;
    /// True when the IKTaskSet held any IKMarkerTask (applied or not): then
    /// only the applied ones are tracked (OpenSim's MarkersReference).
    bool hasMarkerTasks = false;
};

/// Reads an InverseKinematicsTool setup of the 2.x/3.x (`OpenSimDocument
/// Version="20302"`, `30000`) or 4.x layout; an IKTaskSet given by a `file`
/// attribute is read from that file. Paths are made relative to the setup's
/// folder. Throws ModelError naming file, line and element: malformed XML,
/// no InverseKinematicsTool, a number, flag or value_type that does not read,
/// a time_range without two increasing times.
InverseKinematicsSetup readInverseKinematicsSetup(const std::string& path, const DiagnosticPolicy& diagnostics = {});

}  // namespace sinew
