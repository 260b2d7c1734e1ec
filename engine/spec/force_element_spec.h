// Ground contact and passive force elements for forward dynamics: OpenSim's
// ContactSphere and ContactHalfSpace geometry, HuntCrossleyForce,
// SmoothSphereHalfSpaceForce, BushingForce, PointToPointSpring and
// CoordinateLimitForce, with OpenSim's property names and meanings (its
// OpenSim/Simulation/Model/*.h), in SI. The builder (engine/model/force_elements.h)
// puts each on the Simbody element OpenSim itself uses.
//
// It uses ModelSpec's basic types (Vec3d, FrameSpec, SourceLocation):
// model_spec.h declares them and then includes this header, and a file that
// includes this header first gets model_spec.h, which comes back here.
#if !defined(SINEW_MODEL_SPEC_BASIC_TYPES)
#include "spec/model_spec.h"
#elif !defined(SINEW_FORCE_ELEMENT_SPEC_H)
#define SINEW_FORCE_ELEMENT_SPEC_H

#include <string>
#include <vector>

namespace sinew {

/// Contact geometry fixed on a segment (or "ground"): OpenSim's ContactSphere
/// (centre at `frame`'s origin) and ContactHalfSpace (the half-space x > 0 of
/// `frame` is inside the body: its outward normal is `frame`'s -x, so a floor
/// y < 0 in ground is orientation (0, 0, -90 deg), as OpenSim's examples write it).
enum class ContactGeometryKind { Sphere, HalfSpace };
struct ContactGeometrySpec {
    std::string name;
    ContactGeometryKind kind = ContactGeometryKind::Sphere;
    std::string segment;                ///< segment name or "ground"
    FrameSpec frame;                    ///< location (m) and orientation (rad, body-fixed X-Y-Z) on the segment
    double radius = 0.0;                ///< m, sphere only (> 0)
    SourceLocation where;
};

/// One HuntCrossleyForce::ContactParameters: the material of the geometry it
/// names (OpenSim gives every geometry of the set the same parameters, and
/// Simbody combines a pair's as in SimTK::HuntCrossleyForce).
struct ContactParametersSpec {
    std::vector<std::string> geometry;  ///< ContactGeometrySpec names
    double stiffness = 0.0;             ///< Simbody's plane-strain modulus E (N/m^2), >= 0
    double dissipation = 0.0;           ///< c (s/m), >= 0
    double staticFriction = 0.0, dynamicFriction = 0.0, viscousFriction = 0.0;  ///< >= 0 (viscous: s/m)
    SourceLocation where;
};

enum class ForceElementKind { HuntCrossley, SmoothSphereHalfSpace, Bushing, PointToPointSpring, CoordinateLimit };
/// The model format's name of a kind: "hunt_crossley", "smooth_sphere_half_space",
/// "bushing", "point_to_point_spring", "coordinate_limit".
const char* forceElementKindName(ForceElementKind kind);

/// One force element; the fields its kind uses are listed by kind.
struct ForceElementSpec {
    std::string name;
    ForceElementKind kind = ForceElementKind::HuntCrossley;

    /// HuntCrossley: the geometry and material sets (every pair of geometry
    /// named in them may touch, as in OpenSim's one contact set per force).
    std::vector<ContactParametersSpec> contactParameters;
    /// HuntCrossley and SmoothSphereHalfSpace: slip speed (m/s) of peak static friction, > 0.
    /// (OpenSim's defaults: 0.001 for HuntCrossleyForce, 0.01 for SmoothSphereHalfSpaceForce.)
    double transitionVelocity = 0.001;

    /// SmoothSphereHalfSpace: the two geometry and OpenSim's properties
    /// (SimTK::SmoothSphereHalfSpaceForce's meanings).
    std::string sphere, halfSpace;
    ContactParametersSpec material;     ///< its `geometry` is unused
    double constantContactForce = 1e-5; ///< cf (N)
    double hertzSmoothing = 300.0;      ///< bd (1/m)
    double huntCrossleySmoothing = 50.0;///< bv (s/m)

    /// Bushing (frames) and PointToPointSpring (points: frame translations):
    /// the two attachments, each on a segment or "ground".
    std::string segment1, segment2;
    FrameSpec frame1, frame2;
    /// Bushing: about and along frame1's axes (x-y-z body-fixed deflection
    /// angles, as SimTK::Force::LinearBushing). N m/rad, N/m, N m s/rad, N s/m; >= 0.
    Vec3d rotationalStiffness{0, 0, 0}, translationalStiffness{0, 0, 0};
    Vec3d rotationalDamping{0, 0, 0}, translationalDamping{0, 0, 0};

    /// PointToPointSpring: stiffness (N/m, >= 0) and rest length (m, >= 0).
    double stiffness = 0.0, restLength = 0.0;

    /// CoordinateLimit (OpenSim's CoordinateLimitForce), in SI: limits (rad or
    /// m), stiffness (N m/rad or N/m), damping (N m s/rad or N s/m), transition
    /// (rad or m). OpenSim's file holds degrees for a rotational coordinate
    /// (stiffness per degree); the readers convert.
    std::string coordinate;
    double upperStiffness = 0.0, upperLimit = 0.0;
    double lowerStiffness = 0.0, lowerLimit = 0.0;
    double damping = 0.0, transition = 0.0;

    SourceLocation where;
};

/// OpenSim's PointOnLineConstraint (SimTK::Constraint::PointOnLine): a point
/// fixed on the follower segment stays on a line fixed on the line segment.
/// OpenSim's bouncing_block.osim keeps its block and foot on the vertical
/// axis with two of them.
struct PointOnLineConstraintSpec {
    std::string name;
    std::string lineSegment;            ///< segment name or "ground"
    Vec3d lineDirection{0, 1, 0};       ///< in the line segment's frame, not zero (normalized when built)
    Vec3d pointOnLine{0, 0, 0};         ///< m, line segment's frame
    std::string followerSegment;
    Vec3d pointOnFollower{0, 0, 0};     ///< m, follower segment's frame
    SourceLocation where;
};

}  // namespace sinew

namespace sinew {

struct ModelSpec;
class DiagnosticList;

/// The checks of contact geometry and force elements that plain data allows
/// (validateModelSpec makes them): unique names; segments, geometry and
/// coordinates that exist; a SmoothSphereHalfSpace's sphere a sphere and its
/// half-space a half-space; finite numbers; radius, transition velocity and
/// a coordinate limit's stiffness and transition > 0; stiffness, damping,
/// friction and rest length >= 0. One line per problem, at the element.
void checkForceElements(const ModelSpec& spec, DiagnosticList& out);

}  // namespace sinew

#endif  // SINEW_FORCE_ELEMENT_SPEC_H
