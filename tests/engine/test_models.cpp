#include "test_models.h"

#include <cmath>

namespace sinew::test {

namespace {
constexpr double kDeg = M_PI / 180.0;

CoordinateSpec coordinate(const std::string& name, double lo, double hi, MotionType m = MotionType::Rotational) {
    CoordinateSpec c;
    c.name = name;
    c.motion = m;
    c.rangeMin = lo;
    c.rangeMax = hi;
    c.defaultValue = std::min(std::max(0.0, lo), hi);
    return c;
}

TransformAxisSpec axis(Vec3d a, const std::string& coord, FunctionSpec f) {
    TransformAxisSpec t;
    t.axis = a;
    t.coordinate = coord;
    t.function = std::move(f);
    return t;
}

JointSpec joint(const std::string& name, const std::string& parent, const std::string& child, Vec3d at) {
    JointSpec j;
    j.name = name;
    j.parent = parent;
    j.child = child;
    j.frameInParent.translation = at;
    j.transform = {axis({0, 0, 1}, "", FunctionSpec::constant(0)), axis({1, 0, 0}, "", FunctionSpec::constant(0)),
                   axis({0, 1, 0}, "", FunctionSpec::constant(0)), axis({1, 0, 0}, "", FunctionSpec::constant(0)),
                   axis({0, 1, 0}, "", FunctionSpec::constant(0)), axis({0, 0, 1}, "", FunctionSpec::constant(0))};
    return j;
}

SegmentSpec segment(const std::string& name, double mass) {
    SegmentSpec s;
    s.name = name;
    s.mass = mass;
    s.massCenter = {0, -0.1, 0};
    s.inertia = {0.05, 0.01, 0.05, 0, 0, 0};
    return s;
}

PathPointSpec point(const std::string& name, const std::string& seg, Vec3d at) {
    PathPointSpec p;
    p.name = name;
    p.segment = seg;
    p.location = at;
    return p;
}

MuscleSpec muscle(const std::string& name, std::vector<PathPointSpec> path) {
    MuscleSpec m;
    m.name = name;
    m.parameters = {{"max_isometric_force", 1000}, {"optimal_fiber_length", 0.1}, {"tendon_slack_length", 0.2}};
    m.path = std::move(path);
    return m;
}
}  // namespace

ModelSpec coupledKneeModel(bool kneeTranslates) {
    ModelSpec s;
    s.name = "coupled_knee";
    for (const char* n : {"pelvis", "femur", "tibia", "foot"}) s.segments.push_back(segment(n, 5.0));
    s.segments.push_back(segment("patella", 0.0));

    JointSpec ground = joint("ground_pelvis", "ground", "pelvis", {0, 1, 0});
    JointSpec hip = joint("hip", "pelvis", "femur", {-0.07, -0.07, 0.08});
    hip.coordinates = {coordinate("hip_flexion", -30 * kDeg, 120 * kDeg), coordinate("hip_adduction", -50 * kDeg, 30 * kDeg),
                       coordinate("hip_rotation", -40 * kDeg, 40 * kDeg)};
    hip.transform[0] = axis({0, 0, 1}, "hip_flexion", FunctionSpec::identity());
    hip.transform[1] = axis({1, 0, 0}, "hip_adduction", FunctionSpec::identity());
    hip.transform[2] = axis({0, 1, 0}, "hip_rotation", FunctionSpec::identity());

    JointSpec knee = joint("knee", "femur", "tibia", {0, 0, 0});
    knee.coordinates = {coordinate("knee_angle", -120 * kDeg, 10 * kDeg)};
    knee.transform[0] = axis({0, 0, 1}, "knee_angle", FunctionSpec::identity());
    const std::vector<double> kx = {-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0, 0.2};
    if (kneeTranslates) {
        knee.transform[3] = axis({1, 0, 0}, "knee_angle",
                                 FunctionSpec::spline(kx, {-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001,
                                                           -0.0031, -0.00525, -0.007}));
        knee.transform[4] = axis({0, 1, 0}, "knee_angle",
                                 FunctionSpec::spline({-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.0, 0.2},
                                                      {-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.3960, -0.3955}));
    } else {
        knee.transform[4] = axis({0, 1, 0}, "", FunctionSpec::constant(-0.396));
    }

    // Patella: four coordinates, each coupled to the knee angle (as BothLegs' tp joint).
    JointSpec pat = joint("tibia_patella", "tibia", "patella", {0, 0, 0});
    pat.coordinates = {coordinate("pat_angle", -10, 10), coordinate("pat_tx", -1, 1, MotionType::Translational),
                       coordinate("pat_ty", -1, 1, MotionType::Translational),
                       coordinate("pat_tz", -1, 1, MotionType::Translational)};
    pat.transform[0] = axis({0, 0, 1}, "pat_angle", FunctionSpec::identity());
    pat.transform[3] = axis({1, 0, 0}, "pat_tx", FunctionSpec::identity());
    pat.transform[4] = axis({0, 1, 0}, "pat_ty", FunctionSpec::identity());
    pat.transform[5] = axis({0, 0, 1}, "pat_tz", FunctionSpec::multiplier(2.0, FunctionSpec::identity()));
    auto couple = [&](const std::string& name, const std::string& dep, FunctionSpec f) {
        CouplingSpec c;
        c.name = name;
        c.dependent = dep;
        c.independent = "knee_angle";
        c.function = std::move(f);
        s.couplings.push_back(c);
    };
    couple("pat_angle_con", "pat_angle",
           FunctionSpec::spline({-2.0944, -1.99997, -1.45752, -0.526391, 0.0279253, 0.174533},
                                {0.308051, 0.308051, 0.306305, 0.270177, -0.037001, -0.279951}));
    couple("pat_tx_con", "pat_tx",
           FunctionSpec::spline({-2.0944, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.0},
                                {0.0173, 0.0324, 0.0381, 0.043, 0.0469, 0.0484, 0.0496}));
    couple("pat_ty_con", "pat_ty",
           FunctionSpec::spline({-2.0944, -1.5708, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.00499164},
                                {-0.0219, -0.0202, -0.02, -0.0204, -0.0211, -0.0219, -0.0223, -0.0227}));
    couple("pat_tz_con", "pat_tz", FunctionSpec::linear(0.001, 0.0012));

    JointSpec ankle = joint("ankle", "tibia", "foot", {0, -0.43, 0});
    ankle.coordinates = {coordinate("ankle_angle", -40 * kDeg, 30 * kDeg)};
    ankle.transform[0] = axis({-0.104529, -0.173649, 0.979244}, "ankle_angle", FunctionSpec::identity());
    ankle.transform[1] = axis({0, 1, 0}, "", FunctionSpec::constant(0.1));  // a constant tilt after the pin
    ankle.transform[3] = axis({1, 0, 0}, "", FunctionSpec::constant(0.01));

    s.joints = {ground, hip, knee, pat, ankle};

    MuscleSpec quad = muscle("quad", {point("q1", "pelvis", {-0.03, -0.03, 0.097}), point("q2", "femur", {0.033, -0.403, 0.002}),
                                      point("q3", "patella", {0.012, 0.044, -0.001})});
    quad.path[1].kind = PathPointKind::Conditional;
    quad.path[1].coordinate = "knee_angle";
    quad.path[1].rangeMin = -150 * kDeg;
    quad.path[1].rangeMax = -83.65 * kDeg;
    MuscleSpec ham = muscle("ham", {point("h1", "pelvis", {-0.12, -0.1, 0.07}), point("h2", "tibia", {-0.03, -0.035, 0.03}),
                                    point("h3", "tibia", {-0.02, -0.05, 0.02})});
    MuscleSpec mover = muscle("mover", {point("m1", "femur", {0.03, -0.2, 0.01}), point("m2", "tibia", {0, 0, 0})});
    mover.path[1].kind = PathPointKind::Moving;
    mover.path[1].coordinate = "knee_angle";
    mover.path[1].moving = {FunctionSpec::spline({-2.0944, -1.0, 0.0, 0.2}, {0.01, 0.03, 0.04, 0.041}),
                            FunctionSpec::linear(0.01, 0.02), FunctionSpec::constant(0.002)};
    MuscleSpec calf = muscle("calf", {point("c1", "femur", {-0.02, -0.4, -0.026}), point("c2", "tibia", {-0.03, -0.3, 0}),
                                      point("c3", "foot", {0.0, 0.031, -0.005})});
    calf.path[1].kind = PathPointKind::Conditional;
    calf.path[1].coordinate = "knee_angle";
    calf.path[1].rangeMin = -44.1 * kDeg;
    calf.path[1].rangeMax = 5.7 * kDeg;
    s.muscles = {quad, ham, mover, calf};
    return s;
}

ModelSpec mimicArmModel() {
    ModelSpec s;
    s.name = "mimic_arm";
    for (const char* n : {"base", "arm", "finger", "tip"}) s.segments.push_back(segment(n, 1.0));
    JointSpec ground = joint("ground_base", "ground", "base", {0, 0, 0});
    JointSpec shoulder = joint("shoulder", "base", "arm", {0, 0.1, 0});
    shoulder.coordinates = {coordinate("shoulder", -90 * kDeg, 90 * kDeg)};
    shoulder.transform[0] = axis({0, 0, 1}, "shoulder", FunctionSpec::identity());
    // The finger has mass and a child, so it cannot be a driven frame.
    JointSpec finger = joint("finger", "arm", "finger", {0.05, -0.3, 0.02});
    finger.frameInParent.orientation = {0.3, -0.2, 0.1};
    finger.coordinates = {coordinate("finger", -3, 3)};
    finger.transform[0] = axis({0, 0, 1}, "finger", FunctionSpec::identity());
    finger.transform[3] = axis({1, 0, 0}, "finger", FunctionSpec::linear(0.02, 0.0));
    JointSpec wrist = joint("wrist", "finger", "tip", {0, -0.2, 0});
    wrist.coordinates = {coordinate("wrist", -60 * kDeg, 60 * kDeg)};
    wrist.transform[0] = axis({1, 0, 0}, "wrist", FunctionSpec::identity());
    s.joints = {ground, shoulder, finger, wrist};
    CouplingSpec c;
    c.name = "finger_follows_shoulder";
    c.dependent = "finger";
    c.independent = "shoulder";
    c.function = FunctionSpec::linear(-1.5, 0.25);
    s.couplings = {c};
    s.muscles = {muscle("over_finger", {point("o", "base", {0.04, 0.05, 0.01}), point("i", "finger", {0.03, -0.1, 0.0})}),
                 muscle("arm_to_tip", {point("o", "arm", {-0.03, -0.1, 0.02}), point("i", "tip", {0.02, -0.05, 0.01})}),
                 muscle("base_to_tip", {point("o", "base", {-0.05, 0.0, 0.0}), point("v", "finger", {-0.02, -0.05, 0.0}),
                                        point("i", "tip", {0.0, -0.1, 0.03})})};
    return s;
}

}  // namespace sinew::test
