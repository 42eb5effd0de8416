// The event-driven stepper's queue: one slot per particle holding the time of
// its next event (infinity: none), and the earliest of all slots in O(1).
//
// A tournament tree (a complete binary tree over a power of two of leaves,
// each inner node holding the earlier of its two children): replacing a slot
// walks from its leaf towards the root and stops as soon as a node keeps its
// winner, so a particle predicting again never leaves an old entry behind
// (no stale events, no clean-up) and the queue never holds more than one entry
// per particle. Ties in time go to the lower particle index -- the order
// (time, particle) the stepper has always processed its events in.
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
        leaves_ = 1;
        while (leaves_ < n) leaves_ *= 2;
        node_.assign(2 * leaves_, Node{kNone, 0});
        for (std::size_t k = 0; k < leaves_; ++k) node_[leaves_ + k].i = static_cast<std::int32_t>(k);
        for (std::size_t k = leaves_ - 1; k >= 1; --k) node_[k] = earlier(node_[2 * k], node_[2 * k + 1]);
        size_ = n;
    }

    std::size_t size() const { return size_; }
    // Slot i's time: t (a NaN counts as none).
    void set(std::size_t i, double t) {
        std::size_t k = leaves_ + i;
        node_[k].t = t < kNone ? t : kNone;
        for (k /= 2; k >= 1; k /= 2) {
            const Node w = earlier(node_[2 * k], node_[2 * k + 1]);
            if (w.i == node_[k].i && w.t == node_[k].t) break;  // the rest of the path is unchanged
            node_[k] = w;
        }
    }
    double time(std::size_t i) const { return node_[leaves_ + i].t; }
    // The slot with the earliest time (the lowest index among equal times) and
    // that time; kNone when every slot is empty.
    std::size_t top() const { return static_cast<std::size_t>(node_[1].i); }
    double top_time() const { return node_[1].t; }

    std::size_t memory_bytes() const { return node_.capacity() * sizeof(Node); }

private:
    struct Node {
        double t;
        std::int32_t i;
    };
    static Node earlier(const Node& a, const Node& b) {
        return b.t < a.t || (b.t == a.t && b.i < a.i) ? b : a;
    }

    std::size_t leaves_ = 1, size_ = 0;
    std::vector<Node> node_ = std::vector<Node>(2, Node{kNone, 0});  // [1] the root, leaves from leaves_
};

}  // namespace pb
