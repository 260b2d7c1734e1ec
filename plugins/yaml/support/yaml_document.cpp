#include "yaml_document.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <streambuf>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

namespace sinew::yaml {

// ---- Node -----------------------------------------------------------------

bool Node::IsNull() const { return !doc_ || doc_->nodes_[index_].kind() == Document::Kind::Null; }
bool Node::IsScalar() const { return doc_ && doc_->nodes_[index_].kind() == Document::Kind::Scalar; }
bool Node::IsSequence() const { return doc_ && doc_->nodes_[index_].kind() == Document::Kind::Sequence; }
bool Node::IsMap() const { return doc_ && doc_->nodes_[index_].kind() == Document::Kind::Map; }
bool Node::IsQuoted() const { return IsScalar() && doc_->nodes_[index_].quoted(); }

std::string_view Node::Text() const {
    if (!IsScalar()) return {};
    const auto& e = doc_->nodes_[index_];
    if (e.count() == 0) return {};
    const char* chunk = doc_->text_[e.begin >> Document::kTextChunkBits].get();
    return std::string_view(chunk + (e.begin & ((1u << Document::kTextChunkBits) - 1)), e.count());
}

YAML::Mark Node::Mark() const {
    if (!doc_ || doc_->nodes_[index_].line < 0) return YAML::Mark::null_mark();
    YAML::Mark m;
    m.line = doc_->nodes_[index_].line;
    return m;
}

size_t Node::size() const { return IsSequence() || IsMap() ? doc_->nodes_[index_].count() : 0; }

Node Node::item(size_t i) const {
    return IsSequence() && i < size() ? Node(doc_, doc_->children_[doc_->nodes_[index_].begin + i]) : Node();
}
Node Node::key(size_t i) const {
    return IsMap() && i < size() ? Node(doc_, doc_->children_[doc_->nodes_[index_].begin + 2 * i]) : Node();
}
Node Node::value(size_t i) const {
    return IsMap() && i < size() ? Node(doc_, doc_->children_[doc_->nodes_[index_].begin + 2 * i + 1]) : Node();
}

// ---- reading ----------------------------------------------------------------

namespace {

// Passes the file's bytes to yaml-cpp in chunks and stops at the first byte
// that is not text. yaml-cpp does not refuse them: it turned "kn<NUL>ee" into
// "kn<ESC>e", silently. YAML 1.2 (5.1) allows tab, LF and CR of the C0
// controls, and not DEL. A UTF-16 or UTF-32 file (its byte order mark) is
// refused too: its NUL bytes are not characters, and nobody means it.
class TextOnly : public std::streambuf {
public:
    TextOnly(std::istream& source, const std::string& kind) : source_(source), kind_(kind) {}

    bool bad() const { return bad_; }
    const DocumentProblem& problem() const { return problem_; }

protected:
    int_type underflow() override {
        if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
        if (bad_ || !source_) return traits_type::eof();
        source_.read(buffer_, sizeof buffer_);
        const std::streamsize n = source_.gcount();
        if (n <= 0) return traits_type::eof();
        std::streamsize good = 0;
        if (first_) {
            first_ = false;
            const auto b = [&](std::streamsize i) { return i < n ? static_cast<unsigned char>(buffer_[i]) : 0x100; };
            if ((b(0) == 0xFE && b(1) == 0xFF) || (b(0) == 0xFF && b(1) == 0xFE) ||
                (b(0) == 0 && b(1) == 0 && b(2) == 0xFE && b(3) == 0xFF)) {
                fail(0, "the file is UTF-16 or UTF-32 text; " + kind_ + " is UTF-8 (save it as UTF-8)");
                return traits_type::eof();
            }
        }
        for (; good < n; ++good) {
            const unsigned char c = static_cast<unsigned char>(buffer_[good]);
            if (c == '\n') {
                ++line_;
            } else if ((c < 0x20 && c != '\t' && c != '\r') || c == 0x7F) {
                char what[64];
                std::snprintf(what, sizeof what, "a control character (byte 0x%02X)", c);
                fail(line_, std::string(c == 0 ? "a NUL byte" : what) +
                                " in the file; " + kind_ + " is text (write it as an escape in double quotes if it is meant)");
                break;
            }
        }
        if (good == 0) return traits_type::eof();
        setg(buffer_, buffer_, buffer_ + good);
        return traits_type::to_int_type(*gptr());
    }

private:
    void fail(int line, std::string message) {
        bad_ = true;
        problem_.mark = YAML::Mark();
        problem_.mark.line = line;
        problem_.message = std::move(message);
    }

    std::istream& source_;
    const std::string& kind_;
    char buffer_[1 << 16];
    int line_ = 0;
    bool first_ = true;
    bool bad_ = false;
    DocumentProblem problem_;
};

// A problem that ends the reading: thrown from the event handler through yaml-cpp.
struct Stop {
    DocumentProblem problem;
};

}  // namespace

class DocumentBuilder : public YAML::EventHandler {
public:
    // What is read through aliases may weigh as much as the file itself and
    // this much more: room for any sensible sharing, nothing like an
    // exponential expansion. A node weighs 1, and a scalar 1 more for each 16
    // bytes of its text, since whatever reads it copies the text each time.
    static constexpr uint64_t kAliasAllowance = 100000;
    static constexpr size_t kBytesPerWeight = 16;

    explicit DocumentBuilder(Document& d) : d_(d) {}

    void OnDocumentStart(const YAML::Mark& mark) override {
        if (++documents_ > 1)
            throw Stop{{mark, "a second YAML document (after '---'); " + d_.kind_ + " holds one document"}};
    }
    void OnDocumentEnd() override {}

    void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
        leaf(mark, Document::Kind::Null, false, anchor, {});
    }
    void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  const std::string& value) override {
        // "!" is yaml-cpp's tag for a quoted scalar ('...', "...").
        leaf(mark, Document::Kind::Scalar, tag == "!", anchor, value);
    }
    void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
        if (anchor >= anchors_.size() || !anchors_[anchor].defined) throw Stop{{mark, "an alias to no anchor"}};
        const Anchor& a = anchors_[anchor];
        if (a.open) throw Stop{{mark, "an alias inside the node its anchor names: the YAML would be infinite"}};
        // What reads the tree recurses through the alias as through the node itself.
        if (stack_.size() + a.height > static_cast<size_t>(Document::kMaxNesting))
            throw Stop{{mark, "lists and maps nested more than " + std::to_string(Document::kMaxNesting) +
                                  " deep (through an alias)"}};
        aliased_ += a.expanded;
        if (aliased_ > weight_ + kAliasAllowance)
            throw Stop{{mark, "aliases expand the file " + std::to_string(aliased_ / std::max<uint64_t>(weight_, 1)) +
                                  " times over (more than its size and 100000 nodes or 1.6 MB of text); write "
                                  "the values out instead"}};
        attach(a.node, a.expanded, a.height);
    }
    void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                         YAML::EmitterStyle::value) override {
        open(mark, Document::Kind::Sequence, anchor);
    }
    void OnSequenceEnd() override { close(); }
    void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                    YAML::EmitterStyle::value) override {
        open(mark, Document::Kind::Map, anchor);
    }
    void OnMapEnd() override { close(); }

private:
    struct Frame {
        uint32_t node;
        YAML::anchor_t anchor;
        size_t firstPending;
        uint64_t expanded;  ///< nodes below, counting an alias as what it names
        YAML::Mark mark;
        size_t height;      ///< levels of lists and maps below, likewise
    };
    struct Anchor {
        uint32_t node = 0;
        uint64_t expanded = 0;
        size_t height = 0;
        bool defined = false;
        bool open = false;
    };

    uint32_t add(const YAML::Mark& mark, Document::Kind kind, bool quoted) {
        if (d_.nodes_.size() >= std::numeric_limits<uint32_t>::max())
            throw Stop{{mark, "more than 4 billion YAML nodes"}};
        d_.nodes_.push_back({mark.is_null() ? -1 : mark.line, 0, kindBits(kind, quoted)});
        return static_cast<uint32_t>(d_.nodes_.size() - 1);
    }

    static uint32_t kindBits(Document::Kind kind, bool quoted) {
        return static_cast<uint32_t>(kind) << 30 | static_cast<uint32_t>(quoted) << Document::kCountBits;
    }

    void setCount(Document::Entry& e, size_t count, const YAML::Mark& mark) {
        if (count >= (size_t(1) << Document::kCountBits))
            throw Stop{{mark, "a list, map or text of more than " + std::to_string((1u << Document::kCountBits) - 1) +
                                  " items or bytes"}};
        e.kindAndCount |= static_cast<uint32_t>(count);
    }

    // Where `text` will be kept: a place in the last chunk, or a new chunk.
    uint32_t store(const std::string& text, const YAML::Mark& mark) {
        constexpr size_t kChunk = size_t(1) << Document::kTextChunkBits;
        auto& chunks = d_.text_;
        if (chunks.empty() || d_.textUsed_ + text.size() > kChunk) {
            if (chunks.size() >= (size_t(1) << (32 - Document::kTextChunkBits)))
                throw Stop{{mark, "more than 4 GB of text"}};
            chunks.emplace_back(new char[std::max(kChunk, text.size())]);
            d_.textUsed_ = 0;
        }
        const uint32_t at = static_cast<uint32_t>((chunks.size() - 1) << Document::kTextChunkBits | d_.textUsed_);
        std::copy(text.begin(), text.end(), chunks.back().get() + d_.textUsed_);
        // A text larger than a chunk fills its own.
        d_.textUsed_ = text.size() > kChunk ? kChunk : d_.textUsed_ + text.size();
        return at;
    }

    void define(YAML::anchor_t anchor, uint32_t node, uint64_t expanded, bool open) {
        if (anchor == YAML::NullAnchor) return;
        if (anchor >= anchors_.size()) anchors_.resize(anchor + 1);
        anchors_[anchor] = {node, expanded, 0, true, open};
    }

    void leaf(const YAML::Mark& mark, Document::Kind kind, bool quoted, YAML::anchor_t anchor,
              const std::string& text) {
        const uint32_t node = add(mark, kind, quoted);
        if (!text.empty()) {
            setCount(d_.nodes_[node], text.size(), mark);
            d_.nodes_[node].begin = store(text, mark);
        }
        const uint64_t weight = 1 + text.size() / kBytesPerWeight;
        weight_ += weight;
        define(anchor, node, weight, false);
        attach(node, weight, 0);
    }

    void open(const YAML::Mark& mark, Document::Kind kind, YAML::anchor_t anchor) {
        // Thrown here, yaml-cpp's recursive descent never goes deeper either.
        if (stack_.size() >= static_cast<size_t>(Document::kMaxNesting))
            throw Stop{{mark, "lists and maps nested more than " + std::to_string(Document::kMaxNesting) +
                                  " deep"}};
        const uint32_t node = add(mark, kind, false);
        ++weight_;
        define(anchor, node, 0, true);
        stack_.push_back({node, anchor, pending_.size(), 0, mark, 0});
    }

    void close() {
        const Frame f = stack_.back();
        stack_.pop_back();
        Document::Entry& e = d_.nodes_[f.node];
        const size_t n = pending_.size() - f.firstPending;
        if (d_.children_.size() + n > std::numeric_limits<uint32_t>::max())
            throw Stop{{f.mark, "more than 4 billion YAML nodes"}};
        e.begin = static_cast<uint32_t>(d_.children_.size());
        setCount(e, e.kind() == Document::Kind::Map ? n / 2 : n, f.mark);
        for (size_t i = f.firstPending; i < pending_.size(); ++i) d_.children_.push_back(pending_[i]);
        pending_.resize(f.firstPending);
        if (f.anchor != YAML::NullAnchor) anchors_[f.anchor] = {f.node, f.expanded + 1, f.height + 1, true, false};
        attach(f.node, f.expanded + 1, f.height + 1);
    }

    void attach(uint32_t node, uint64_t expanded, size_t height) {
        if (stack_.empty()) {
            d_.root_ = node;
            return;
        }
        pending_.push_back(node);
        stack_.back().expanded += expanded;
        stack_.back().height = std::max(stack_.back().height, height);
    }

    Document& d_;
    int documents_ = 0;
    std::vector<Frame> stack_;
    std::vector<uint32_t> pending_;
    std::vector<Anchor> anchors_;
    uint64_t aliased_ = 0;  ///< weight read through aliases
    uint64_t weight_ = 0;   ///< weight of the file's own nodes
};

bool Document::parse(std::istream& in, DocumentProblem& problem) {
    nodes_.clear();
    text_.clear();
    textUsed_ = 0;
    children_.clear();
    root_ = 0;
    TextOnly filter(in, kind_);
    std::istream text(&filter);
    DocumentBuilder builder(*this);
    try {
        YAML::Parser parser(text);
        // The second call finds a second document, if any: the builder stops there.
        if (parser.HandleNextDocument(builder)) parser.HandleNextDocument(builder);
    } catch (const Stop& s) {
        problem = s.problem;
        return false;
    } catch (const YAML::Exception&) {
        // A stop at a bad byte may leave the YAML unfinished: the byte is the problem.
        if (!filter.bad()) throw;
    }
    if (filter.bad()) {
        problem = filter.problem();
        return false;
    }
    return true;
}

bool Document::load(const std::string& path, DocumentProblem& problem) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw YAML::BadFile(path);
    return parse(in, problem);
}

bool Document::loadText(const std::string& text, DocumentProblem& problem) {
    std::istringstream in(text);
    return parse(in, problem);
}

}  // namespace sinew::yaml
