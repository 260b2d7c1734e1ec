// A Sinew YAML file (a model, a surgery plan) as a compact tree, built from
// yaml-cpp's event parser. Both readers go through here, so both refuse the same
// hostile input the same way.
//
// YAML::Load's node tree costs hundreds of bytes per node (a node, its data
// and a shared memory holder, each allocated apart), so a 50 MB file of
// landmarks took gigabytes. Here a node is 12 bytes in one array, the
// scalars' text is in one buffer, and the children are indices in a third:
// about two and a half times the file. Building it is also where a hostile file is stopped before
// it costs memory, time or stack:
// - bytes that are not text (NUL, other control characters, UTF-16), which
//   yaml-cpp would silently mangle;
// - a second document after `---`;
// - nesting deeper than kMaxNesting (checked as the events arrive, so that
//   yaml-cpp's recursive parser never goes deeper either);
// - an alias inside the node it names (a cycle), and aliases that would
//   expand the file far beyond its size (the "billion laughs"): an alias is
//   kept as a second reference to the node, never copied, but everything that
//   reads the tree walks it, so the expanded size is bounded too.
#pragma once

#include <cstddef>
#include <iosfwd>
#include <memory>
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <yaml-cpp/mark.h>

namespace sinew::yaml {

class Document;

/// A handle on one node of a Document (cheap to copy; valid while the Document lives).
class Node {
public:
    Node() = default;

    bool IsNull() const;
    bool IsScalar() const;
    bool IsSequence() const;
    bool IsMap() const;
    /// A quoted scalar ('...' or "..."), which stays text even when it reads as a number.
    bool IsQuoted() const;
    /// The scalar's text ("" for anything else).
    std::string_view Text() const;
    std::string Scalar() const { return std::string(Text()); }
    /// Where the node starts (a block map: its first key).
    YAML::Mark Mark() const;
    /// Items of a sequence, entries of a map, else 0.
    size_t size() const;
    /// The i-th item of a sequence.
    Node item(size_t i) const;
    /// The i-th key and value of a map, in file order.
    Node key(size_t i) const;
    Node value(size_t i) const;

private:
    friend class Document;
    Node(const Document* doc, uint32_t index) : doc_(doc), index_(index) {}
    const Document* doc_ = nullptr;
    uint32_t index_ = 0;
};

/// A problem found while reading the YAML itself, with its line.
struct DocumentProblem {
    YAML::Mark mark;
    std::string message;
};

class Document {
public:
    /// @param kind what the file is, for messages: "a model file", "a surgery plan".
    explicit Document(std::string kind = "a model file") : kind_(std::move(kind)) {}

    /// How deep collections may nest. A model's deepest legitimate nesting is
    /// about ten (muscles > muscle > path > point > moving > x > multiplier ...).
    static constexpr int kMaxNesting = 100;

    /// Reads `path`. Returns false (leaving `problem`) for a file that is not
    /// one YAML document of text; throws YAML::BadFile when it cannot be opened
    /// and YAML::ParserException for malformed YAML.
    bool load(const std::string& path, DocumentProblem& problem);
    /// The same for YAML text held in memory (a plan a browser sends).
    bool loadText(const std::string& text, DocumentProblem& problem);

    /// The document's root; a null node for an empty file.
    Node root() const { return nodes_.size() == 0 ? Node() : Node(this, root_); }

private:
    friend class Node;
    friend class DocumentBuilder;
    enum class Kind : uint8_t { Null, Scalar, Sequence, Map };
    static constexpr uint32_t kCountBits = 29;  ///< the top 3 bits of `kindAndCount` hold the kind and quotes
    struct Entry {
        int32_t line;           ///< 0-based, -1 when unknown
        uint32_t begin;         ///< Scalar: textChunk << kTextChunkBits | offset; Sequence, Map: first child
        uint32_t kindAndCount;  ///< count: Scalar: length; Sequence: items; Map: entries (2 children each)
        Kind kind() const { return static_cast<Kind>(kindAndCount >> 30); }
        bool quoted() const { return (kindAndCount >> kCountBits) & 1; }
        uint32_t count() const { return kindAndCount & ((1u << kCountBits) - 1); }
    };

    // Grows in fixed chunks rather than by doubling, so that a large file never
    // holds twice its nodes while a vector moves (nor a half-empty array after).
    template <class T>
    class Chunked {
    public:
        static constexpr size_t kBits = 16;
        size_t size() const { return size_; }
        T& operator[](size_t i) { return chunks_[i >> kBits][i & ((size_t(1) << kBits) - 1)]; }
        const T& operator[](size_t i) const { return chunks_[i >> kBits][i & ((size_t(1) << kBits) - 1)]; }
        void push_back(const T& value) {
            if ((size_ >> kBits) == chunks_.size()) chunks_.emplace_back(new T[size_t(1) << kBits]);
            (*this)[size_++] = value;
        }
        void clear() {
            chunks_.clear();
            size_ = 0;
        }

    private:
        std::vector<std::unique_ptr<T[]>> chunks_;
        size_t size_ = 0;
    };

    // Scalars' text, each kept whole within one chunk.
    static constexpr uint32_t kTextChunkBits = 20;
    bool parse(std::istream& in, DocumentProblem& problem);

    std::string kind_;
    Chunked<Entry> nodes_;
    std::vector<std::unique_ptr<char[]>> text_;
    size_t textUsed_ = 0;  ///< in the last chunk of text_
    Chunked<uint32_t> children_;
    uint32_t root_ = 0;
};

}  // namespace sinew::yaml
