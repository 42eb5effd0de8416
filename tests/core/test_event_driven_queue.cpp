#include "core/event_queue.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

TEST_CASE("event queue: the earliest slot, ties to the lower index, as a lazily cleaned binary heap gives") {
    // The reference is the stepper's former queue: a binary heap of (t, owner,
    // seq) entries in which an owner's older entries are skipped as stale.
    // Random replacements (times drawn from few values, so that exact ties are
    // common), emptied slots and pops must give the same head every time.
    struct Entry {
        double t;
        std::int32_t i;
        std::uint32_t seq;
    };
    auto later = [](const Entry& a, const Entry& b) {
        if (a.t != b.t) return a.t > b.t;
        if (a.i != b.i) return a.i > b.i;
        return a.seq > b.seq;
    };
    for (const std::size_t n : {1u, 2u, 3u, 17u, 64u, 1000u}) {
        INFO(n);
        std::mt19937_64 rng(n);
        std::uniform_int_distribution<int> tick(0, 40);
        std::uniform_int_distribution<std::size_t> slot(0, n - 1);
        pb::EventQueue queue;
        queue.reset(n);
        CHECK(queue.top_time() == pb::EventQueue::kNone);
        std::vector<Entry> heap;
        std::vector<std::uint32_t> seq(n, 0);
        std::vector<double> time(n, pb::EventQueue::kNone);
        auto reference_top = [&](Entry& out) {
            while (!heap.empty() && heap.front().seq != seq[heap.front().i]) {
                std::pop_heap(heap.begin(), heap.end(), later);
                heap.pop_back();
            }
            if (heap.empty()) return false;
            out = heap.front();
            return true;
        };
        auto set = [&](std::size_t i, double t) {
            ++seq[i];
            time[i] = t;
            queue.set(i, t);
            if (t < pb::EventQueue::kNone) {
                heap.push_back({t, static_cast<std::int32_t>(i), seq[i]});
                std::push_heap(heap.begin(), heap.end(), later);
            }
        };
        double now = 0.0;
        for (int step = 0; step < 20000; ++step) {
            const int what = static_cast<int>(rng() % 10);
            if (what < 6) {
                set(slot(rng), now + 0.25 * tick(rng));  // a new prediction, often tying another
            } else if (what == 6) {
                set(slot(rng), pb::EventQueue::kNone);  // nothing predicted
            } else {
                // process the head: its owner predicts again, later
                Entry top{};
                const bool any = reference_top(top);
                REQUIRE(any == (queue.top_time() < pb::EventQueue::kNone));
                if (!any) continue;
                REQUIRE(queue.top() == static_cast<std::size_t>(top.i));
                REQUIRE(queue.top_time() == top.t);
                now = top.t;
                set(top.i, now + 0.25 * (1 + tick(rng)));
            }
            const std::size_t k = slot(rng);
            REQUIRE(queue.time(k) == time[k]);
        }
    }
}

TEST_CASE("event queue: a NaN time is no event") {
    pb::EventQueue queue;
    queue.reset(3);
    queue.set(1, 2.0);
    queue.set(0, std::numeric_limits<double>::quiet_NaN());
    CHECK(queue.top() == 1);
    CHECK(queue.top_time() == 2.0);
    CHECK(queue.time(0) == pb::EventQueue::kNone);
    queue.set(1, pb::EventQueue::kNone);
    CHECK(queue.top_time() == pb::EventQueue::kNone);
}
