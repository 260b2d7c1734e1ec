// Reading marker trajectories: the .trc files of motion capture (the
// OpenSim/Vicon "PathFileType 4 (X/Y/Z)" layout, as OpenSim's TRCFileAdapter
// reads it).
//
// Layout: line 1 `PathFileType ...`; line 2 the metadata keys (DataRate,
// CameraRate, NumFrames, NumMarkers, Units, OrigDataRate, OrigDataStartFrame,
// OrigNumFrames); line 3 their values; line 4 `Frame#`, `Time` and the marker
// names (one per X/Y/Z triple, separated by tabs); line 5 the X1 Y1 Z1 X2 ...
// labels; then, after optional blank lines, one tab-separated row per frame:
// frame number, time, and three coordinates per marker. A blank or NaN entry
// means the marker was not seen in that frame (if any of its three entries is
// blank the whole marker is missing, as OpenSim reads it).
//
// Positions are converted to metres from the file's `Units` (mm or m).
#pragma once

#include <array>
#include <string>
#include <vector>

#include "spec/diagnostics.h"

namespace sinew {

/// Marker positions over time, in metres in the lab (ground) frame.
struct MarkerTrajectories {
    std::vector<std::string> names;   ///< marker names, in file order
    std::vector<double> time;         ///< s, one per frame, strictly increasing
    std::vector<int> frameNumbers;    ///< the file's Frame# column
    /// positions[f * names.size() + m]: marker m at frame f (m); NaN components
    /// when the marker is missing in that frame.
    std::vector<std::array<double, 3>> positions;
    double dataRate = 0;              ///< Hz, from the header (0 if not given)
    std::string units;                ///< the file's Units, as written ("mm", "m")
    std::string file;                 ///< path as given
    std::vector<int> lines;           ///< lines[f]: line (from 1) of frame f, for messages

    size_t numFrames() const { return time.size(); }
    size_t numMarkers() const { return names.size(); }
    const std::array<double, 3>& position(size_t frame, size_t marker) const {
        return positions[frame * names.size() + marker];
    }
    /// True when the marker has no position in that frame.
    bool isMissing(size_t frame, size_t marker) const;
    /// Index of a marker by name, or -1.
    int findMarker(const std::string& name) const;
};

/// Reads a .trc file.
/// @throws ModelError naming file and line: unreadable file, a header that is
/// not the TRC layout (first word not PathFileType, missing NumMarkers or
/// Units, a value that is not a number, marker names that do not match
/// NumMarkers, wrong X/Y/Z labels), a unit other than mm or m, a row of the
/// wrong width, an entry that is not a number, time not strictly increasing,
/// no frames. A NumFrames that disagrees with the data is a warning.
MarkerTrajectories readMarkerFile(const std::string& path, const DiagnosticPolicy& diagnostics = {});

/// The frames OpenSim averages or solves over [startTime, endTime]
/// (MarkerData::findFrameRange): first = the last frame at or before
/// startTime (0 if none), last = the first frame from there at or after
/// endTime (the last frame if none). Both inclusive.
/// @throws std::invalid_argument if startTime > endTime or there are no frames.
void findFrameRange(const MarkerTrajectories& markers, double startTime, double endTime, size_t& first,
                    size_t& last);

/// One frame: the mean position of each marker over the frames of
/// findFrameRange(startTime, endTime), missing entries skipped (NaN if a
/// marker is missing in all of them), as OpenSim's MarkerData::averageFrames
/// for a static trial. The frame keeps the time and number of the first
/// frame averaged. With `threshold` > 0 (m), a marker whose X, Y or Z range
/// over those frames exceeds it, and a marker missing in all of them, is a
/// warning to `diagnostics` naming the marker and the frames.
MarkerTrajectories averageFrames(const MarkerTrajectories& markers, double startTime, double endTime,
                                 double threshold = -1, const DiagnosticPolicy& diagnostics = {});

}  // namespace sinew
