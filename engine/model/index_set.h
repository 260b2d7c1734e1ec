// A set of small non-negative indices (coordinates, followers) as a dynamic
// bitset: O(1) membership and a walk over the members alone, in increasing
// order. It replaced the 64-bit masks of Model::Impl::dependsOn and
// followersMoving, which capped a model at 64 independent coordinates and 64
// followers (example-robot-data's tiago_dual has more).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace sinew {

class IndexSet {
public:
    IndexSet() = default;
    /// An empty set with room for indices below `size` (more grow it).
    explicit IndexSet(int size) : words_((static_cast<size_t>(size) + 63) / 64, 0) {}

    void insert(int i) {
        const size_t w = static_cast<size_t>(i) / 64;
        if (w >= words_.size()) words_.resize(w + 1, 0);
        words_[w] |= uint64_t(1) << (i % 64);
    }
    bool contains(int i) const {
        const size_t w = static_cast<size_t>(i) / 64;
        return w < words_.size() && ((words_[w] >> (i % 64)) & 1);
    }
    bool empty() const {
        for (uint64_t w : words_)
            if (w) return false;
        return true;
    }

    /// Walks the members in increasing order.
    class const_iterator {
    public:
        int operator*() const { return static_cast<int>(word_ * 64) + __builtin_ctzll(bits_); }
        const_iterator& operator++() {
            bits_ &= bits_ - 1;
            skipEmptyWords();
            return *this;
        }
        bool operator!=(const const_iterator& o) const { return word_ != o.word_ || bits_ != o.bits_; }
        bool operator==(const const_iterator& o) const { return !(*this != o); }

    private:
        friend class IndexSet;
        const_iterator(const std::vector<uint64_t>& words, size_t word) : words_(&words), word_(word) {
            bits_ = word_ < words.size() ? words[word_] : 0;
            skipEmptyWords();
        }
        void skipEmptyWords() {
            while (!bits_ && word_ < words_->size()) {
                ++word_;
                bits_ = word_ < words_->size() ? (*words_)[word_] : 0;
            }
        }
        const std::vector<uint64_t>* words_;
        size_t word_;
        uint64_t bits_ = 0;
    };
    const_iterator begin() const { return const_iterator(words_, 0); }
    const_iterator end() const { return const_iterator(words_, words_.size()); }

private:
    std::vector<uint64_t> words_;
};

}  // namespace sinew
