// `sinew serve`: the HTTP API of docs/web-api.md and the front end's files.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "spec/model_spec.h"

namespace sinew::server {

struct ServerConfig {
    std::string modelFile;                  ///< the model given on the command line (resolved path)
    std::vector<std::string> geometryDirs;  ///< --geometry: searched for meshes after <model folder>/geometry
    std::string webRoot;                    ///< the built front end (tools/web/dist); "" serves no files
    std::string saveDir = ".";              ///< POST /api/save writes here
    std::vector<std::string> motionFiles;   ///< --motion: extra motion files a client may load
    size_t maxSessions = 32;
    size_t maxBodyBytes = 1 << 20;          ///< larger request bodies get 413
};

struct ServerState;

/// The server: routes, sessions, caches. Plugins must be loaded (the model's
/// muscle models are created through the registry).
class Server {
public:
    /// `model` is the model read from config.modelFile. Throws ModelError if it does not build.
    Server(ModelSpec model, ServerConfig config);
    ~Server();
    Server(const Server&) = delete;
    Server& operator=(const Server&) = delete;

    /// Binds `host`:`port`; false if that fails.
    bool bind(const std::string& host, int port);
    /// Binds `host` on a free port and returns it (-1 on failure): for tests.
    int bindToAnyPort(const std::string& host);
    /// Serves until stop(); blocks. False if the socket fails.
    bool listenAfterBind();
    /// Makes listenAfterBind() return; callable from any thread or a signal-watching thread.
    void stop();
    bool isRunning() const;

private:
    std::unique_ptr<ServerState> state_;
};

}  // namespace sinew::server
