// Surgery plans (engine/surgery) applied to a session's current model; the
// result is kept as the session's post-operative model.
#include <algorithm>

#include "model_file.h"
#include "model_json.h"
#include "server_state.h"
#include "surgery/model_difference.h"
#include "surgery/surgery.h"

namespace sinew::server {

namespace {
constexpr size_t kMaxPlanText = 256 * 1024;
}

void addSurgeryEndpoints(ServerState& state) {
    state.http.Post("/api/surgery", guarded([&state](const httplib::Request& req, httplib::Response& res) {
        const std::string what = "POST /api/surgery";
        const Json body = parseBody(req.body);
        checkKeys(body, {"plan", "text"}, what);
        if (body.contains("plan") == body.contains("text")) throw badRequest(what + ": give exactly one of 'plan' (a file name) or 'text'");
        SurgeryPlan plan;
        if (body.contains("plan")) {
            const std::string name = toText(body["plan"], what + ": plan");
            checkPlainFileName(name, what + ": plan");
            const auto plans = surgeryPlans(state);
            if (std::find(plans.begin(), plans.end(), name) == plans.end())
                throw badRequest(what + ": unknown plan '" + name + "' (GET /api/model lists them under 'surgeries')");
            plan = readSurgeryPlan(surgeryFolder(state) + "/" + name);
        } else {
            const std::string text = toText(body["text"], what + ": text");
            if (text.size() > kMaxPlanText) throw badRequest(what + ": plan text over 256 KiB");
            plan = readSurgeryPlanText(text, "plan.yaml");
        }
        auto s = requestSession(state, req);
        std::lock_guard<std::mutex> lock(s->mutex);
        auto post = std::make_unique<ModelSpec>(applySurgeryPlan(s->current, plan));
        auto model = std::make_unique<Model>(*post, sessionModelOptions());
        // The muscles the plan changed, added or removed, each once, in the order
        // compareModels gives them (the post-operative model's, then the removed).
        Json changed = Json::array();
        for (const ModelChange& c : compareModels(s->current, *post))
            if (c.elementKind == "muscle" && (changed.empty() || changed.back() != c.element))
                changed.push_back(c.element);
        Json operations = Json::array();
        for (const auto& op : plan.operations) operations.push_back(op.description);
        s->postop = std::move(model);
        s->postopSpec = std::move(post);
        sendJson(res, {{"name", plan.name}, {"description", plan.description}, {"operations", operations},
                       {"muscles", changed}});
    }));

    // The post-operative model as a download: native YAML, or OpenSim 4.x (.osim) to open in OpenSim.
    for (const char* extension : {".yaml", ".osim"}) {
        const std::string ext = extension;
        state.http.Get("/api/surgery/model" + ext, guarded([&state, ext](const httplib::Request& req, httplib::Response& res) {
            auto s = requestSession(state, req);
            std::lock_guard<std::mutex> lock(s->mutex);
            if (!s->postopSpec) throw badRequest("no post-operative model: apply a plan first (POST /api/surgery)");
            res.set_content(modelFileText(*s->postopSpec, ext), ext == ".yaml" ? "application/x-yaml" : "application/xml");
            res.set_header("Content-Disposition", "attachment; filename=\"" + s->postopSpec->name + "-postop" + ext + "\"");
        }));
    }
}

}  // namespace sinew::server
