#include "support/pulley.h"

#include <stdexcept>

namespace sinew::test {

ModelSpec pulleyModel(MuscleSpec muscle, double mass, double height) {
    ModelSpec s;
    s.name = "pulley";
    SegmentSpec load;
    load.name = "load";
    load.mass = mass;
    load.inertia = {0.01, 0.01, 0.01, 0, 0, 0};
    s.segments = {load};
    // A custom joint with fixed axes: rotations about z, x, y, then translations x, y, z.
    JointSpec slide;
    slide.name = "slide";
    slide.parent = "ground";
    slide.child = "load";
    const Vec3d axes[6] = {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    for (int k = 0; k < 6; ++k) {
        slide.transform[k].axis = axes[k];
        slide.transform[k].function = FunctionSpec::constant(0);
    }
    CoordinateSpec y;
    y.name = "height";
    y.motion = MotionType::Translational;
    y.rangeMin = 0.0;
    y.rangeMax = 1.0;
    y.defaultValue = height;
    slide.coordinates = {y};
    slide.transform[4].coordinate = "height";
    slide.transform[4].function = FunctionSpec::identity();
    s.joints = {slide};
    const char* const names[] = {"origin", "pulley", "insertion"};
    const Vec3d at[] = {{0.1, 1.0, 0}, {0, 1.0, 0}, {0, 0, 0}};
    muscle.path.resize(3);
    for (int k = 0; k < 3; ++k) {
        muscle.path[k].name = names[k];
        muscle.path[k].segment = k < 2 ? "ground" : "load";
        muscle.path[k].location = at[k];
    }
    s.muscles = {muscle};
    return s;
}

double cell(const Table& t, size_t row, const std::string& column) {
    const int c = t.findColumn(column);
    if (c < 0) throw std::runtime_error("no column '" + column + "'");
    return t.number(row, c);
}

}  // namespace sinew::test
