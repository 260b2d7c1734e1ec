// Actuators other than muscles, and controls prescribed by the model file:
// OpenSim's CoordinateActuator, PointActuator and TorqueActuator (their
// OpenSim/Actuators/*.cpp), each producing optimal_force x control, driven by
// the same excitation inputs as the muscles (engine/simulation), and the
// control functions of OpenSim's PrescribedController. Plain data, SI units.
#pragma once

#include <limits>
#include <string>
#include <vector>

// Included by spec/model_spec.h after Vec3d, SourceLocation and FunctionSpec.

namespace sinew {

enum class ActuatorKind { Coordinate, Point, Torque };
/// The model format's name of a kind: "coordinate", "point", "torque".
const char* actuatorKindName(ActuatorKind kind);

/// An actuator of force (or moment) optimalForce x control, the control
/// clamped to [minControl, maxControl] (OpenSim's min_control and
/// max_control, unbounded by default).
/// - Coordinate: the generalized force on `coordinate` (N m for a rotational
///   coordinate, N for a translational one).
/// - Point: a force along `direction` (made unit) at `point` on `body`; the
///   point is in the body's frame unless `pointIsGlobal` (then it is a point
///   of ground, found in the body at every evaluation, as OpenSim's
///   PointActuator does), the direction in the body's frame unless `forceIsGlobal`.
/// - Torque: a moment about `axis` (made unit) on `bodyA` and its opposite
///   on `bodyB` (none when empty); the axis is in ground unless
///   `torqueIsGlobal` is false (then in bodyA's frame).
struct ActuatorSpec {
    std::string name;
    ActuatorKind kind = ActuatorKind::Coordinate;
    double optimalForce = 1.0;                ///< N or N m per unit control (OpenSim's default 1)
    double minControl = -std::numeric_limits<double>::infinity();
    double maxControl = std::numeric_limits<double>::infinity();
    std::string coordinate;                   ///< Coordinate
    std::string body;                         ///< Point: segment name or "ground"
    Vec3d point{0, 0, 0};                     ///< Point: m
    Vec3d direction{1, 0, 0};                 ///< Point
    bool pointIsGlobal = false, forceIsGlobal = false;
    std::string bodyA, bodyB;                 ///< Torque: segment names or "ground"; bodyB may be empty
    Vec3d axis{0, 0, 1};                      ///< Torque
    bool torqueIsGlobal = true;
    SourceLocation where;
};

/// A control prescribed over time for a muscle or an actuator (OpenSim's
/// PrescribedController function): its default excitation or control in a
/// simulation, which an excitation given for the run overrides.
struct ControlSpec {
    std::string target;                       ///< muscle or actuator name
    FunctionSpec function;                    ///< of time (s)
    std::string controller;                   ///< the OpenSim controller it came from, for messages; may be empty
    SourceLocation where;
};

}  // namespace sinew
