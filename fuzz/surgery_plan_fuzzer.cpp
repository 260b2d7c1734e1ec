// Target surgery_plan: a plan (docs/surgery-plans.md) read from text, then
// applied to the shipped delp1990 model, whose muscles, landmarks, joints and
// groups the plan's names resolve against.
#include <string>

#include "fuzz_support.h"
#include "plugin/registry.h"
#include "surgery/surgery.h"

SINEW_FUZZ_TARGET(surgery_plan) {
    loadPlugins();
    static const ModelSpec model = readModelFile(shippedModelFile("delp1990/model.yaml"));
    const std::string text(reinterpret_cast<const char*>(data), size);
    return run([&] {
        const SurgeryPlan plan = readSurgeryPlanText(text, "plan.yaml");
        applySurgeryPlan(model, plan);
    });
}
