// OpenSim 4.x frames: which body a socket path ends on, and where on it.
#pragma once

#include <map>

#include "xml_values.h"

namespace sinew::osim {

/// A frame placed on a segment (or "ground"): the segment and the frame's
/// transform in it (body-fixed X-Y-Z angles, OpenSim's convention).
struct Placement {
    std::string segment;
    FrameSpec frame;
};

/// Resolves socket paths ("/bodyset/femur_r", "/ground", "pelvis_offset" inside a
/// joint, "/jointset/hip_r/pelvis_offset") to the body they sit on, composing
/// PhysicalOffsetFrames on PhysicalOffsetFrames.
class FrameResolver {
public:
    FrameResolver(Context& ctx, const XMLElement* model);

    /// @param owner absolute path of the component holding the socket (relative
    ///   names and ".." are taken from there), e.g. "/jointset/hip_r".
    /// @return false (with an error at `socket`) for a path that names no frame.
    bool resolve(const std::string& path, const std::string& owner, const XMLElement* socket,
                 const std::string& element, Placement& out) const;

private:
    bool resolveAbsolute(const std::string& path, const XMLElement* socket, const std::string& element, int depth,
                         Placement& out) const;
    Context& ctx_;
    std::map<std::string, const XMLElement*> frames_;  // absolute path -> Body, Ground or PhysicalOffsetFrame
};

/// X_AC = X_AB * X_BC for frames given as translation and body-fixed X-Y-Z angles.
FrameSpec compose(const FrameSpec& X_AB, const FrameSpec& X_BC);
/// X_AB applied to a point given in B.
Vec3d transformPoint(const FrameSpec& X_AB, const Vec3d& p_B);
/// True for the identity frame.
bool isIdentity(const FrameSpec& f);

}  // namespace sinew::osim
