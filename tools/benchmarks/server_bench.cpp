// `sinew serve` end to end over HTTP on loopback (issue 8's speed targets):
//
//   Server/EditAndSweep   PATCH one muscle's tendon slack length (the session's
//                         model is rebuilt and validated), then POST /api/sweep
//                         of that muscle over 100 poses of one coordinate, as
//                         the plot maker does after an edit. Target: < 50 ms.
//   Server/Pose           POST /api/pose: segment poses, paths and forces of all
//                         43 muscles, as the view asks at each slider step while
//                         dragging (30 fps needs it well under 33 ms).
//   Server/Sweep          the 100-pose sweep alone.
//   Server/Model          GET /api/model, which the front end reloads after each edit.
// Times are wall-clock per request pair (or request), client and server in one process.
#include <benchmark/benchmark.h>

#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "plugin/registry.h"
#include "server.h"

namespace {

using namespace sinew;
using Json = nlohmann::json;

struct BenchServer {
    std::unique_ptr<server::Server> server;
    std::thread thread;
    int port = -1;
    std::string session;

    BenchServer() {
        PluginRegistry::instance().loadFrom({SINEW_PLUGIN_DIR});
        server::ServerConfig config;
        config.modelFile = std::string(SINEW_MODELS_DIR) + "/delp1990/model.yaml";
        server = std::make_unique<server::Server>(readModelFile(config.modelFile), config);
        port = server->bindToAnyPort("127.0.0.1");
        thread = std::thread([this] { server->listenAfterBind(); });
        while (!server->isRunning()) std::this_thread::yield();
        httplib::Client c("127.0.0.1", port);
        auto r = c.Post("/api/sessions", "{}", "application/json");
        session = Json::parse(r->body)["session"];
    }
    ~BenchServer() {
        server->stop();
        thread.join();
    }
};

BenchServer& benchServer() {
    static BenchServer s;
    return s;
}

std::unique_ptr<httplib::Client> client(BenchServer& s) {
    auto c = std::make_unique<httplib::Client>("127.0.0.1", s.port);
    c->set_keep_alive(true);
    c->set_tcp_nodelay(true);  // as browsers do
    return c;
}

void check(const httplib::Result& r, benchmark::State& state) {
    if (!r || r->status != 200) state.SkipWithError(r ? r->body.c_str() : "no answer");
}

void EditAndSweep(benchmark::State& state) {
    BenchServer& s = benchServer();
    auto c = client(s);
    const httplib::Headers h = {{"X-Sinew-Session", s.session}};
    const std::string sweep = Json{{"x", "ankle_angle_r"}, {"points", 100}, {"quantity", "tendon_force"},
                                   {"muscles", "soleus_r"}}.dump();
    int i = 0;
    for (auto _ : state) {
        // Alternate two values so that every PATCH changes the model.
        const Json patch = {{"parameters", {{"tendon_slack_length", 0.25 + 0.005 * (i++ % 2)}}}};
        check(c->Patch("/api/muscles/soleus_r", h, patch.dump(), "application/json"), state);
        check(c->Post("/api/sweep", h, sweep, "application/json"), state);
    }
}
BENCHMARK(EditAndSweep)->Name("Server/EditAndSweep")->Unit(benchmark::kMillisecond)->UseRealTime();

void Pose(benchmark::State& state) {
    BenchServer& s = benchServer();
    auto c = client(s);
    const httplib::Headers h = {{"X-Sinew-Session", s.session}};
    int i = 0;
    for (auto _ : state) {
        const Json pose = {{"pose", {{"knee_angle_r", -1.0 * (i++ % 120)}, {"hip_flexion_r", 30}}}};
        check(c->Post("/api/pose", h, pose.dump(), "application/json"), state);
    }
}
BENCHMARK(Pose)->Name("Server/Pose")->Unit(benchmark::kMillisecond)->UseRealTime();

void Sweep(benchmark::State& state) {
    BenchServer& s = benchServer();
    auto c = client(s);
    const httplib::Headers h = {{"X-Sinew-Session", s.session}};
    const std::string sweep = Json{{"x", "ankle_angle_r"}, {"points", 100}, {"quantity", "tendon_force"},
                                   {"muscles", "soleus_r"}}.dump();
    for (auto _ : state) check(c->Post("/api/sweep", h, sweep, "application/json"), state);
}
BENCHMARK(Sweep)->Name("Server/Sweep")->Unit(benchmark::kMillisecond)->UseRealTime();

void ModelDescription(benchmark::State& state) {
    BenchServer& s = benchServer();
    auto c = client(s);
    const httplib::Headers h = {{"X-Sinew-Session", s.session}};
    size_t bytes = 0;
    for (auto _ : state) {
        auto r = c->Get("/api/model", h);
        check(r, state);
        if (r) bytes = r->body.size();
    }
    state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(ModelDescription)->Name("Server/Model")->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
