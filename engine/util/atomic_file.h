// Writing outputs so that nothing is ever half-written.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace sinew {

/// Calls `write` on a stream to a temporary file next to `path`, then renames it
/// over `path`. If `write` throws or the stream fails, the temporary file is
/// removed, `path` is untouched and the error propagates (std::runtime_error
/// naming the path for I/O failures).
void writeFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write);

/// A set of output files that appear together or not at all (a command that
/// writes several files must not leave some behind when a later one fails).
/// Each file is written, under its own name, into a temporary folder made in
/// its destination folder; commit() moves them into place, putting any file
/// they replace aside until all have moved. If commit() fails, or the set is
/// destroyed without it, the temporary folders are removed, replaced files
/// are restored and folders made by createFolder() are removed again.
class OutputSet {
public:
    OutputSet() = default;
    ~OutputSet();
    OutputSet(const OutputSet&) = delete;
    OutputSet& operator=(const OutputSet&) = delete;

    /// Makes `folder` and its missing parents, as mkdir -p; each folder made is
    /// removed again on failure. Throws std::runtime_error naming the one that
    /// could not be made.
    void createFolder(const std::string& folder);
    /// Where to write the file that is to end up at `path`: the same name in
    /// the set's temporary folder for path's folder. Files written beside it
    /// (a writer that writes a family of files) are moved too. Throws
    /// std::runtime_error naming the folder if it cannot hold the set.
    std::string stage(const std::string& path);
    /// Calls `write` with stage(path); an exception from it comes out as
    /// std::runtime_error with the temporary folders in its message replaced
    /// by the folders the files are for (the user never sees the staging).
    void write(const std::string& path, const std::function<void(const std::string& staged)>& write);
    /// Moves every staged file into place (in name order). Throws
    /// std::runtime_error naming the file that could not be moved, after
    /// undoing the moves before it.
    void commit();

private:
    struct Folder {
        std::string destination, temporary;
    };
    void discard() noexcept;
    std::vector<Folder> folders_;
    std::vector<std::string> createdFolders_;
    bool committed_ = false;
};

/// Formats a double with 17 significant digits, so that it reads back identically.
std::string formatExact(double value);

}  // namespace sinew
