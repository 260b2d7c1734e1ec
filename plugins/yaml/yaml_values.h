// Typed values of a model file (text, numbers, lists, functions) read from a
// yaml-cpp tree. Each problem is recorded with its file and line and reading
// goes on, so that one load reports all of them.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "file_units.h"
#include "spec/model_error.h"

namespace sinew::yamlmodel {

/// A value in the file with what is needed to report on it.
struct Value {
    YAML::Node node;
    YAML::Mark mark;     ///< the value's, or its key's when the value is empty (an empty value has no line of its own)
    std::string path;    ///< "range", "translation1.function.x[3]": for messages
    YAML::Mark keyMark;  ///< the key's (the item's, in a list): a block map's own mark is its first entry's line
};

/// The same value as the root of a named element, whose messages start from
/// the element's name rather than from the list it is in.
Value ownElement(const Value& v);

/// The problems of one file.
class Problems {
public:
    Problems(std::string file, std::vector<Diagnostic>& out) : file_(std::move(file)), out_(out) {}
    const std::string& file() const { return file_; }
    SourceLocation loc(const YAML::Mark& m) const { return {file_, m.is_null() ? 0 : m.line + 1}; }
    void add(const YAML::Mark& m, const std::string& element, const std::string& message) {
        out_.push_back({loc(m), element, message});
    }
    /// Problems found in another file (a skeleton, an include), kept with their own locations.
    void addFound(const std::vector<Diagnostic>& found) { out_.insert(out_.end(), found.begin(), found.end()); }

private:
    std::string file_;
    std::vector<Diagnostic>& out_;
};

/// "'abc'", "a list", "nothing": what the file has where something else was expected.
std::string describe(const YAML::Node& n);
/// The text under `key` in `map`, or "" (to name an element before reading it).
std::string peekText(const YAML::Node& map, const char* key);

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

/// One YAML map's entries, in file order, checked against the keys allowed
/// there (unknown and duplicate keys are problems). Looking keys up, rather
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
};

}  // namespace sinew::yamlmodel
