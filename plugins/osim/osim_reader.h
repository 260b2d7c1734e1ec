// The parts of the .osim import, one per section of the document.
#pragma once

#include "osim_frames.h"
#include "xml_values.h"

namespace sinew::osim {

/// The document's layout: 4.x (a JointSet, sockets, PhysicalOffsetFrames) or
/// the older one (2.x/3.x: each body holds the joint to its parent).
enum class Layout { Sockets, JointsInBodies };

/// Bodies (mass, mass center, inertia about it, meshes) and their markers' bodies.
void readBodies(Context& ctx, const XMLElement* model, Layout layout, ModelSpec& spec);
/// Joints and their coordinates, as six-function JointSpecs.
void readJoints(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames, ModelSpec& spec);
/// CoordinateCouplerConstraints as couplings; other constraints are listed as not imported.
void readConstraints(Context& ctx, const XMLElement* model, ModelSpec& spec);
/// Muscles (with paths and curves) and muscle groups; other forces are listed as not imported.
void readForces(Context& ctx, const XMLElement* model, Layout layout, const FrameResolver* frames, ModelSpec& spec);

}  // namespace sinew::osim
