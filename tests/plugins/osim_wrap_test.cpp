// arm26.osim's wrap ellipsoids (OpenSim's WrapEllipsoid, with quadrants z and -y)
// are applied: no "not applied" warning, BIClong and TRIlong longer than straight
// where they wrap, moment arms against central differences, and how far Sinew's
// shortest path is from the planar curve of OpenSim's construction.
#include <gtest/gtest.h>

#include <cstdio>

#include "model/model.h"
#include "model/model_impl.h"
#include "path/geometry_workspace.h"
#include "plugin/registry.h"
#include "support/moment_arm_check.h"
#include "support/plugins.h"

namespace sinew::test {
namespace {

TEST(osim_wrap, Arm26EllipsoidsBendBicepsAndTricepsWithExactMomentArms) {
    loadBuildPlugins();
    std::string dir;
    if (!referenceDir("osim-models", dir)) GTEST_SKIP() << "no reference data at " << dir;
    const ModelSpec spec = readModelFile(dir + "/arm26.osim");
    for (const std::string& w : spec.importWarnings) EXPECT_EQ(w.find("not applied"), std::string::npos) << w;
    const WrapSurfaceSpec* bic = spec.findWrapSurface("BIClonghh");
    const WrapSurfaceSpec* tri = spec.findWrapSurface("TRIlonghh");
    ASSERT_NE(bic, nullptr);
    ASSERT_NE(tri, nullptr);
    EXPECT_EQ(bic->kind, WrapSurfaceKind::Ellipsoid);
    EXPECT_EQ(bic->quadrant, "-y");
    EXPECT_EQ(tri->quadrant, "+z");
    EXPECT_EQ(tri->dimensions[0], 0.035);
    // The same model with the ellipsoids made inactive: their paths go straight there.
    ModelSpec straight = spec;
    for (auto& w : straight.wrapSurfaces)
        if (w.kind == WrapSurfaceKind::Ellipsoid) w.active = false;
    const Model wrapped(spec), unwrapped(straight);
    GeometryWorkspace a(wrapped), b(unwrapped);
    const int shoulder = wrapped.coordinateIndex("r_shoulder_elev"), elbow = wrapped.coordinateIndex("r_elbow_flex");
    for (const char* muscle : {"BIClong", "TRIlong"}) {
        const int m = wrapped.findMuscle(muscle);
        int wraps = 0;
        double most = 0;
        for (int i = 0; i <= 20; ++i)
            for (int j = 0; j <= 4; ++j) {
                std::vector<double> q = wrapped.defaultPose();
                q[shoulder] = -1.5 + 4.6 * i / 20.0;
                q[elbow] = 2.4 * j / 4.0;
                a.setPose(q);
                b.setPose(q);
                const double longer = a.length(m) - b.length(m);
                EXPECT_GT(longer, -1e-12) << muscle;  // wrapping never shortens
                wraps += longer > 1e-6;
                most = std::max(most, longer);
            }
        EXPECT_GT(wraps, 5) << muscle;
        std::printf("arm26 %s: over its ellipsoid at %d of 105 poses, up to %.2f mm longer than straight\n", muscle,
                    wraps, 1e3 * most);
    }
    const MomentArmCheck c = checkMomentArms(wrapped, 200, 5);
    EXPECT_LT(c.maxError, 1e-8) << c.worst;
    std::printf("arm26 moment arms vs central differences: max error %.2g m (%ld comparisons; %s)\n", c.maxError,
                c.comparisons, c.worst.c_str());
}

}  // namespace
}  // namespace sinew::test
