// urdfdom reports through console_bridge; this captures those messages for the
// duration of one parse so that they reach the user with the model's errors.
#pragma once

#include <memory>
#include <string>
#include <vector>

namespace sinew::urdf {

struct ConsoleMessage {
    bool error = false;     ///< error, else warning
    std::string text;
};

/// While alive, console_bridge's warnings and errors go to messages() instead
/// of stderr. One at a time per process (a mutex is held): console_bridge's
/// handler is global.
class ConsoleCapture {
public:
    ConsoleCapture();
    ~ConsoleCapture();
    ConsoleCapture(const ConsoleCapture&) = delete;
    ConsoleCapture& operator=(const ConsoleCapture&) = delete;
    const std::vector<ConsoleMessage>& messages() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace sinew::urdf
