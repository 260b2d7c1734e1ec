// A file a client uploads (POST /api/motion, POST /api/markers) is read by the
// engine's readers, which take paths: it is written into a private temporary
// folder under the client's name, read there, and the folder removed.
#pragma once

#include <fstream>
#include <stdexcept>
#include <string>

#include "http_error.h"
#include "model_file.h"

namespace sinew::server {

/// `read(path)` of `text` saved as `name` (a plain file name, already
/// checked). A reader's error becomes a 400 whose message names `name`, not
/// the temporary path. What `read` returns may keep the path (as the file it
/// came from) but must not open it later: the file is gone.
template <class Read>
auto readUploadedFile(const std::string& text, const std::string& name, Read read) -> decltype(read(std::string())) {
    TemporaryFolder folder;
    const std::string path = folder.path() + "/" + name;
    {
        std::ofstream out(path, std::ios::binary);
        out << text;
        if (!out) throw std::runtime_error("cannot write a temporary file for '" + name + "'");
    }
    try {
        return read(path);
    } catch (const std::exception& e) {
        std::string message = e.what();
        for (size_t at; (at = message.find(path)) != std::string::npos;) message.replace(at, path.size(), name);
        throw badRequest(message);
    }
}

}  // namespace sinew::server
