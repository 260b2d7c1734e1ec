// sinew serve MODEL: the browser front end and its HTTP API (docs/web-api.md).
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <pthread.h>
#include <sys/stat.h>
#include <thread>

#include "common.h"
#include "server.h"
#include "spec/model_error.h"
#include "util/model_path.h"

namespace sinew {

namespace {
struct ServeOptions {
    std::string model;
    int port = 8080;
    std::string host = "127.0.0.1";
    std::vector<std::string> geometry, motions;
    std::string webRoot = SINEW_WEB_ROOT;
    std::string saveDir = ".";
};

bool isFolder(const std::string& path) {
    struct stat st;
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

bool isLoopback(const std::string& host) { return host == "127.0.0.1" || host == "localhost" || host == "::1"; }

int runServe(const ServeOptions& o) {
    if (o.port < 0 || o.port > 65535)
        throw ModelError(SourceLocation{}, "--port", "must lie in 0..65535 (0: any free port)");
    for (const auto& d : o.geometry)
        if (!isFolder(d)) throw ModelError(SourceLocation{d, 0}, "--geometry", "no such folder");
    if (!isFolder(o.saveDir)) throw ModelError(SourceLocation{o.saveDir, 0}, "--save-dir", "no such folder");
    server::ServerConfig config;
    config.modelFile = resolveModelPath(o.model);
    config.geometryDirs = o.geometry;
    config.webRoot = o.webRoot;
    // Absolute, so that POST /api/save answers with a path the user can find.
    if (char* real = ::realpath(o.saveDir.c_str(), nullptr)) {
        config.saveDir = real;
        std::free(real);
    } else {
        config.saveDir = o.saveDir;
    }
    config.motionFiles = o.motions;
    ModelSpec spec = loadModelSpec(o.model);
    if (!isFolder(o.webRoot))
        warn("no front end in " + o.webRoot + " (tools/setup builds it); serving the API only");
    if (!isLoopback(o.host))
        warn("listening on " + o.host + ", not 127.0.0.1: anyone who can reach this machine can read and edit the "
             "model and write files to " + o.saveDir);

    // Ctrl-C and SIGTERM are taken by one thread, which stops the server; every
    // other thread (httplib's pool too) inherits the blocked mask.
    sigset_t signals;
    sigemptyset(&signals);
    sigaddset(&signals, SIGINT);
    sigaddset(&signals, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &signals, nullptr);

    server::Server srv(std::move(spec), config);
    int port = o.port;
    if (port == 0) port = srv.bindToAnyPort(o.host);
    else if (!srv.bind(o.host, port)) port = -1;
    if (port < 0) throw ModelError(SourceLocation{}, "--port", "cannot listen on " + o.host + ":" + std::to_string(o.port) +
                                                               " (in use, or the host is not this machine's)");
    const std::string shown = o.host.find(':') != std::string::npos ? "[" + o.host + "]" : o.host;
    std::printf("sinew serve: http://%s:%d/  (model %s; Ctrl-C stops)\n", shown.c_str(), port, config.modelFile.c_str());
    std::fflush(stdout);

    std::thread watcher([&srv, signals] {
        int which = 0;
        sigwait(&signals, &which);
        srv.stop();
    });
    const bool ok = srv.listenAfterBind();
    pthread_kill(watcher.native_handle(), SIGTERM);  // wakes the watcher if the server stopped by itself
    watcher.join();
    std::printf("sinew serve: stopped\n");
    return ok ? kExitOk : kExitInputError;
}
}  // namespace

void addServeCommand(CLI::App& app, std::function<int()>& run) {
    auto o = std::make_shared<ServeOptions>();
    CLI::App* cmd = app.add_subcommand("serve", "Serve the interactive model in a browser (docs/web-api.md)");
    cmd->footer("Examples:\n"
                "  sinew serve delp1990 --geometry /path/to/geometry\n"
                "  sinew serve models/delp1990/model.yaml --port 0 --save-dir /tmp");
    cmd->add_option("MODEL", o->model, "model file, folder with model.yaml, or shipped model name")->required();
    cmd->add_option("--port", o->port, "TCP port (0: any free port, printed)")->capture_default_str();
    cmd->add_option("--host", o->host, "address to listen on (anything but 127.0.0.1 is reachable from elsewhere)")
        ->capture_default_str();
    cmd->add_option("--geometry", o->geometry, "folder(s) of .vtp bone meshes, after <model folder>/geometry")
        ->type_name("DIR");
    cmd->add_option("--web-root", o->webRoot, "the built front end")->capture_default_str()->type_name("DIR");
    cmd->add_option("--save-dir", o->saveDir, "folder POST /api/save writes to")->capture_default_str()->type_name("DIR");
    cmd->add_option("--motion", o->motions, "motion file(s) (.mot, .sto) and marker file(s) (.trc) clients may load")->type_name("FILE");
    cmd->callback([o, &run] { run = [o] { return runServe(*o); }; });
}

}  // namespace sinew
