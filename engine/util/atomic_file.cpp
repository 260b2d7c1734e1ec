#include "util/atomic_file.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <dirent.h>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace sinew {

void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    try {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw std::runtime_error("cannot write '" + path + "': cannot create " + tmp);
        write(out);
        out.flush();
        if (!out) throw std::runtime_error("cannot write '" + path + "': write failed");
        out.close();
        if (std::rename(tmp.c_str(), path.c_str()) != 0)
            throw std::runtime_error("cannot write '" + path + "': rename failed");
    } catch (...) {
        std::remove(tmp.c_str());
        throw;
    }
}

namespace {
std::string folderOf(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
}

std::string nameOf(const std::string& path) {
    const size_t slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

// The names in a folder (no "." and ".."), sorted.
std::vector<std::string> entries(const std::string& folder) {
    std::vector<std::string> names;
    if (DIR* d = ::opendir(folder.c_str())) {
        while (const dirent* e = ::readdir(d)) {
            const std::string n = e->d_name;
            if (n != "." && n != "..") names.push_back(n);
        }
        ::closedir(d);
    }
    std::sort(names.begin(), names.end());
    return names;
}

bool isRegularFile(const std::string& path) {
    struct stat st;
    return ::lstat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

bool existsAtAll(const std::string& path) {
    struct stat st;
    return ::lstat(path.c_str(), &st) == 0;
}

// Where a replaced file waits inside a temporary folder until the set is in place.
const char* const kReplaced = ".replaced";
}  // namespace

OutputSet::~OutputSet() {
    if (!committed_) discard();
}

void OutputSet::createFolder(const std::string& folder) {
    // Its missing parents first (mkdir -p), outermost first, so that discard()
    // removes them innermost first.
    const size_t slash = folder.find_last_of('/', folder.find_last_not_of('/'));
    struct stat st;
    if (slash != std::string::npos && slash > 0) {
        const std::string parent = folder.substr(0, slash);
        if (::stat(parent.c_str(), &st) != 0) createFolder(parent);
    }
    if (::mkdir(folder.c_str(), 0777) == 0) {
        createdFolders_.push_back(folder);
        return;
    }
    if (errno == EEXIST && ::stat(folder.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return;
    throw std::runtime_error("cannot create folder '" + folder + "': " + std::strerror(errno));
}

std::string OutputSet::stage(const std::string& path) {
    const std::string destination = folderOf(path);
    for (const auto& f : folders_)
        if (f.destination == destination) return f.temporary + "/" + nameOf(path);
    std::string pattern = destination + "/.sinew-output-XXXXXX";
    if (!::mkdtemp(&pattern[0]))
        throw std::runtime_error("cannot write '" + path + "': cannot make a temporary folder in '" + destination +
                                 "': " + std::strerror(errno));
    folders_.push_back({destination, pattern});
    return pattern + "/" + nameOf(path);
}

void OutputSet::write(const std::string& path, const std::function<void(const std::string&)>& write) {
    const std::string staged = stage(path);
    try {
        write(staged);
    } catch (const std::exception& e) {
        std::string message = e.what();
        for (const auto& f : folders_)
            for (size_t at = message.find(f.temporary); at != std::string::npos; at = message.find(f.temporary, at))
                message.replace(at, f.temporary.size(), f.destination);
        throw std::runtime_error(message);
    }
}

void OutputSet::commit() {
    struct Move {
        std::string to, replaced;  // replaced: where the file it replaced waits, or ""
    };
    std::vector<Move> done;
    try {
        for (const auto& f : folders_) {
            const std::string aside = f.temporary + "/" + kReplaced;
            for (const auto& name : entries(f.temporary)) {
                if (name == kReplaced) continue;
                const std::string from = f.temporary + "/" + name, to = f.destination + "/" + name;
                Move m{to, ""};
                if (isRegularFile(to)) {
                    if (!existsAtAll(aside) && ::mkdir(aside.c_str(), 0700) != 0)
                        throw std::runtime_error("cannot write '" + to + "': " + std::strerror(errno));
                    m.replaced = aside + "/" + name;
                    if (std::rename(to.c_str(), m.replaced.c_str()) != 0)
                        throw std::runtime_error("cannot replace '" + to + "': " + std::strerror(errno));
                } else if (existsAtAll(to)) {
                    throw std::runtime_error("cannot write '" + to + "': something that is not a file is in the way");
                }
                if (std::rename(from.c_str(), to.c_str()) != 0) {
                    const int error = errno;
                    if (!m.replaced.empty()) std::rename(m.replaced.c_str(), to.c_str());
                    throw std::runtime_error("cannot write '" + to + "': " + std::strerror(error));
                }
                done.push_back(m);
            }
        }
    } catch (...) {
        for (auto m = done.rbegin(); m != done.rend(); ++m) {
            std::remove(m->to.c_str());
            if (!m->replaced.empty()) std::rename(m->replaced.c_str(), m->to.c_str());
        }
        discard();
        committed_ = true;  // discarded already
        throw;
    }
    committed_ = true;
    discard();  // the replaced files and the empty temporary folders
    createdFolders_.clear();
}

void OutputSet::discard() noexcept {
    for (const auto& f : folders_) {
        const std::string aside = f.temporary + "/" + kReplaced;
        for (const auto& name : entries(aside)) std::remove((aside + "/" + name).c_str());
        ::rmdir(aside.c_str());
        for (const auto& name : entries(f.temporary)) std::remove((f.temporary + "/" + name).c_str());
        ::rmdir(f.temporary.c_str());
    }
    folders_.clear();
    if (!committed_)
        for (auto d = createdFolders_.rbegin(); d != createdFolders_.rend(); ++d) ::rmdir(d->c_str());
    createdFolders_.clear();
}

std::string formatExact(double value) {
    char buf[40];
    std::snprintf(buf, sizeof buf, "%.17g", value);
    return buf;
}

}  // namespace sinew
