#include "urdf_console.h"

#include <mutex>

#include <console_bridge/console.h>

namespace sinew::urdf {

namespace {
std::mutex consoleMutex;

class Collector final : public console_bridge::OutputHandler {
public:
    void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
        if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN)
            messages.push_back({level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR, text});
    }
    std::vector<ConsoleMessage> messages;
};
}  // namespace

struct ConsoleCapture::Impl {
    std::lock_guard<std::mutex> lock{consoleMutex};
    Collector collector;
    console_bridge::LogLevel previousLevel = console_bridge::getLogLevel();
};

ConsoleCapture::ConsoleCapture() : impl_(std::make_unique<Impl>()) {
    // Warnings are below some programs' default level; ask for them.
    console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
    console_bridge::useOutputHandler(&impl_->collector);
}

ConsoleCapture::~ConsoleCapture() {
    console_bridge::restorePreviousOutputHandler();
    console_bridge::setLogLevel(impl_->previousLevel);
}

const std::vector<ConsoleMessage>& ConsoleCapture::messages() const { return impl_->collector.messages; }

}  // namespace sinew::urdf
