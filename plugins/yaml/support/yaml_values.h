// Typed values of a Sinew YAML file (text, numbers, lists, functions) read from
// its YAML tree (yaml_document.h), for the model reader and the surgery plan
// reader alike. Each problem is recorded with its file and line and reading
// goes on, so that one load reports all of them.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "spec/model_error.h"
#include "spec/model_spec.h"
#include "units.h"
#include "yaml_document.h"

namespace sinew::yaml {

/// A value in the file with what is needed to report on it.
struct Value {
    Node node;
    YAML::Mark mark;     ///< the value's, or its key's when the value is empty (an empty value has no line of its own)
    std::string path;    ///< "range", "translation1.function.x[3]": for messages
    YAML::Mark keyMark;  ///< the key's (the item's, in a list): a block map's own mark is its first entry's line
};

/// The same value as the root of a named element, whose messages start from
/// the element's name rather than from the list it is in.
Value ownElement(const Value& v);

/// The problems found in reading one model file and the files it names: the
/// first kMaxReportedProblems in line order (this file's first), and a count
/// of the others, so that a file with millions of errors costs no memory.
class Found {
public:
    explicit Found(std::string file) : file_(std::move(file)) {}
    void add(Diagnostic d);
    void addUnreported(size_t n) { unreported_ += n; }
    /// Whether a problem was found on this 1-based line of this file (kept or not).
    bool hasLine(int line) const { return line > 0 && static_cast<size_t>(line) < lines_.size() && lines_[line]; }
    bool empty() const { return kept_.empty() && unreported_ == 0; }
    /// Throws the problems kept, in line order, with the count of the others.
    [[noreturn]] void raise();

private:
    bool before(const Diagnostic& a, size_t aOrder, const Diagnostic& b, size_t bOrder) const;
    std::string file_;
    std::vector<std::pair<size_t, Diagnostic>> kept_;  ///< a max-heap on (order key, arrival)
    size_t arrivals_ = 0, unreported_ = 0;
    std::vector<bool> lines_;
};

/// The problems of one file.
class Problems {
public:
    Problems(std::string file, Found& out) : file_(std::move(file)), out_(out) {}
    const std::string& file() const { return file_; }
    SourceLocation loc(const YAML::Mark& m) const { return {file_, m.is_null() ? 0 : m.line + 1}; }
    void add(const YAML::Mark& m, const std::string& element, const std::string& message) {
        out_.add({loc(m), element, message});
    }
    void add(const SourceLocation& where, const std::string& element, const std::string& message) {
        out_.add({where, element, message});
    }
    /// Problems found in another file (a skeleton, an include), kept with their own locations.
    void addFound(const ModelError& e) {
        for (const auto& d : e.diagnostics()) out_.add(d);
        out_.addUnreported(e.unreported());
    }

private:
    std::string file_;
    Found& out_;
};

/// The name of `names` nearest to a misspelt `name` (at most two edits, and
/// fewer than half its letters), or "" when none is that near.
std::string nearestName(const std::string& name, const std::vector<std::string>& names);

/// "'abc'", "a list", "nothing": what the file has where something else was expected.
std::string describe(const Node& n);
/// The value under the first `key` of `map`, or nothing (also when `map` is not a map).
std::optional<Node> valueOf(const Node& map, std::string_view key);
/// The text under `key` in `map`, or "" (to name an element before reading it).
std::string peekText(const Node& map, const char* key);

// Each parse reports its own problem on `element` and returns false.
bool parse(Problems& problems, const Value& v, const std::string& element, std::string& out);
bool parse(Problems& problems, const Value& v, const std::string& element, bool& out);
/// A number, converted with `scale` from file units to SI.
bool parse(Problems& problems, const Value& v, const std::string& element, double& out, Scale scale = {});
bool parse(Problems& problems, const Value& v, const std::string& element, std::vector<double>& out,
           Scale scale = {});
bool parse(Problems& problems, const Value& v, const std::string& element, std::vector<std::string>& out);
/// A function map (docs/model-format.md, "Functions"); a multiplier's inner function has the same scales.
bool parse(Problems& problems, const Value& v, const std::string& element, FunctionSpec& out,
           const FunctionScales& scales);
/// A list of exactly `count` numbers.
bool parseNumbers(Problems& problems, const Value& v, const std::string& element, size_t count,
                  std::vector<double>& out, Scale scale);
template <size_t N>
bool parse(Problems& problems, const Value& v, const std::string& element, std::array<double, N>& out,
           Scale scale = {}) {
    std::vector<double> values;
    if (!parseNumbers(problems, v, element, N, values, scale)) return false;
    for (size_t i = 0; i < N; ++i) out[i] = values[i];
    return true;
}

/// The items of a list. Here and in the list parses, an empty value (`muscles:` alone) is an empty list.
std::vector<Value> items(Problems& problems, const Value& list, const std::string& element);
/// The same one at a time, for lists that may be long (a model's landmarks):
/// how many items (0 after reporting a value that is not a list), and the i-th.
size_t itemCount(Problems& problems, const Value& list, const std::string& element);
Value item(const Value& list, size_t i);

/// One YAML map's entries, in file order, checked against the keys allowed
/// there (unknown and duplicate keys are problems; an unknown key near an
/// allowed one says "did you mean"). Looking keys up, rather
/// than walking the map, lets an element read them in the order it needs:
/// a joint's coordinates before the functions whose units depend on them.
class Fields {
public:
    /// An empty `allowed` means any key (a muscle's curves).
    Fields(Problems& problems, const Value& map, std::string element, const std::vector<std::string>& allowed);

    bool ok() const { return ok_; }
    const std::string& element() const { return element_; }
    const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }
    const Value* find(const std::string& key) const;
    /// As find(), and a missing key is a problem.
    const Value* require(const std::string& key) const;

    template <class T, class... Extra>
    void optional(const char* key, T& out, Extra&&... extra) const {
        if (const Value* v = find(key)) parse(problems_, *v, element_, out, std::forward<Extra>(extra)...);
    }
    template <class T, class... Extra>
    void required(const char* key, T& out, Extra&&... extra) const {
        if (const Value* v = require(key)) parse(problems_, *v, element_, out, std::forward<Extra>(extra)...);
    }

private:
    Problems& problems_;
    std::string element_;
    Value map_;
    bool ok_ = false;
    std::vector<std::pair<std::string, Value>> entries_;
    /// Key to entry, for large maps only (a muscle's curves may have any keys): looking
    /// each new key up among the others made a map of n keys cost n^2.
    std::unordered_map<std::string, size_t> index_;
    static constexpr size_t kIndexedFrom = 16;
};

}  // namespace sinew::yaml
