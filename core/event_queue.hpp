// The event-driven stepper's queue: one slot per particle holding the time of
// its next event (infinity: none), and the earliest of all slots in O(1).
//
// A tournament tree of fan-out 4: the leaves are the slots' times (8 bytes
// each, four to half a cache line), each inner node holds the earliest
// (time, slot) of its four children. Replacing a slot walks from its leaf
// towards the root and stops as soon as a node keeps its winner, so a particle
// predicting again never leaves an old entry behind (no stale events, no
// clean-up) and the queue never holds more than one entry per particle. Ties
// in time go to the lower particle index -- the order (time, particle) the
// stepper has always processed its events in: children are scanned in index
// order and only a strictly earlier time displaces the winner so far.
//
// (The binary tree of the third session held 16-byte nodes over a power of
// two of leaves, 512 kB for 10^4 particles, 14 levels; this one is 130 kB and
// 7 levels, each level's four children in one cache line.)
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

namespace pb {

class EventQueue {
public:
    static constexpr double kNone = std::numeric_limits<double>::infinity();

    // n empty slots
    void reset(std::size_t n) {
        size_ = n;
        leaf_.assign(round_up(n > 0 ? n : 1), kNone);
        offset_.clear();
        std::size_t count = leaf_.size() / kFan, total = 0;
        for (;;) {
            offset_.push_back(total);
            total += count == 1 ? 1 : round_up(count);
            if (count == 1) break;
            count = (count + kFan - 1) / kFan;
        }
        // padding nodes hold the largest index: they never win a tie
        node_.assign(total, Node{kNone, std::numeric_limits<std::int32_t>::max()});
        count = leaf_.size() / kFan;
        for (std::size_t k = 0; k < count; ++k) node_[k] = leaf_winner(k);
        for (std::size_t level = 1; level < offset_.size(); ++level) {
            count = (count + kFan - 1) / kFan;
            for (std::size_t k = 0; k < count; ++k) node_[offset_[level] + k] = node_winner(level - 1, k);
        }
    }

    std::size_t size() const { return size_; }
    // Slot i's time: t (a NaN counts as none).
    void set(std::size_t i, double t) {
        leaf_[i] = t < kNone ? t : kNone;
        std::size_t k = i / kFan;
        Node w = leaf_winner(k);
        Node* at = &node_[k];
        if (same(*at, w)) return;  // the rest of the path is unchanged
        *at = w;
        for (std::size_t level = 1; level < offset_.size(); ++level) {
            const std::size_t parent = k / kFan;
            w = node_winner(level - 1, parent);
            at = &node_[offset_[level] + parent];
            if (same(*at, w)) return;
            *at = w;
            k = parent;
        }
    }
    double time(std::size_t i) const { return leaf_[i]; }
    // The slot with the earliest time (the lowest index among equal times) and
    // that time; kNone when every slot is empty.
    std::size_t top() const { return static_cast<std::size_t>(node_.back().i); }
    double top_time() const { return node_.back().t; }

    std::size_t memory_bytes() const {
        return leaf_.capacity() * sizeof(double) + node_.capacity() * sizeof(Node) +
               offset_.capacity() * sizeof(std::size_t);
    }

private:
    static constexpr std::size_t kFan = 4;
    struct Node {
        double t;
        std::int32_t i;
    };
    static std::size_t round_up(std::size_t n) { return (n + kFan - 1) / kFan * kFan; }
    static bool same(const Node& a, const Node& b) { return a.i == b.i && a.t == b.t; }
    // The earlier of two (the first if equal), without a branch: the times
    // of an event queue are in no predictable order.
    static Node earlier(const Node& a, const Node& b) {
        const bool later = b.t < a.t;
        return Node{later ? b.t : a.t, later ? b.i : a.i};
    }
    // the earliest of leaves 4k .. 4k+3 (the first of equal times): 0 against
    // 1, 2 against 3, then the two winners
    Node leaf_winner(std::size_t k) const {
        const double* t = &leaf_[kFan * k];
        const auto base = static_cast<std::int32_t>(kFan * k);
        const Node a = earlier(Node{t[0], base}, Node{t[1], base + 1});
        const Node b = earlier(Node{t[2], base + 2}, Node{t[3], base + 3});
        return earlier(a, b);
    }
    // the earliest of the children 4k .. 4k+3 of a level's nodes
    Node node_winner(std::size_t level, std::size_t k) const {
        const Node* c = &node_[offset_[level] + kFan * k];
        return earlier(earlier(c[0], c[1]), earlier(c[2], c[3]));
    }

    std::size_t size_ = 0;
    std::vector<double> leaf_ = std::vector<double>(kFan, kNone);  // the slots' times, padded to a multiple of 4
    std::vector<Node> node_ = std::vector<Node>(1, Node{kNone, 0});  // level by level, the root last
    std::vector<std::size_t> offset_ = std::vector<std::size_t>(1, 0);  // where each level starts in node_
};

}  // namespace pb
