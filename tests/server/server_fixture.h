// A `sinew serve` server in the test process, on a free loopback port, with a
// client that speaks JSON to it.
#pragma once

#include <memory>
#include <string>
#include <thread>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "server.h"

namespace sinew::test {

using Json = nlohmann::json;

struct Reply {
    int status = 0;        ///< 0: no answer
    Json body;             ///< parsed, or null when not JSON
    std::string text;
};

class TestServer {
public:
    /// Starts the server on the shipped delp1990 model, with the reference
    /// meshes as --geometry when they exist, a web root holding index.html
    /// and app.js, and a fresh save folder.
    TestServer();
    ~TestServer();

    int port() const { return port_; }
    const std::string& webRoot() const { return webRoot_; }
    const std::string& saveDir() const { return saveDir_; }
    bool hasMeshes() const { return !geometry_.empty(); }

    /// A new session's id.
    std::string newSession();
    Reply get(const std::string& path, const std::string& session = "");
    Reply send(const std::string& method, const std::string& path, const std::string& body,
               const std::string& session = "", const char* contentType = "application/json",
               const httplib::Headers& extraHeaders = {});
    Reply post(const std::string& path, const Json& body, const std::string& session) {
        return send("POST", path, body.dump(), session);
    }
    Reply patch(const std::string& path, const Json& body, const std::string& session) {
        return send("PATCH", path, body.dump(), session);
    }
    Reply put(const std::string& path, const Json& body, const std::string& session) {
        return send("PUT", path, body.dump(), session);
    }

private:
    std::unique_ptr<server::Server> server_;
    std::thread thread_;
    int port_ = -1;
    std::string webRoot_, saveDir_, geometry_, scratch_;
    std::unique_ptr<httplib::Client> client_;
};

/// The one server of a test program, started on first use.
TestServer& testServer();

}  // namespace sinew::test
