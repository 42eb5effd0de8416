// Data-parallel loops over particles (OpenMP). Every loop run this way writes
// only its own particles' entries, or partial results per fixed chunk that are
// combined in chunk order, so the result is the same bit for bit with any
// number of threads.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace pb {

// Below this many items a loop runs on one thread: starting threads costs
// microseconds, more than the work.
constexpr std::size_t kParallelMin = 4096;

// Threads available (all cores unless limited).
inline int hardware_threads() {
#ifdef _OPENMP
    return std::max(1, omp_get_num_procs());
#else
    return 1;
#endif
}

// body(begin, end, worker) on contiguous ranges covering [0, n), worker =
// 0 .. workers-1 in range order; in parallel from min_items on (a loop whose
// items cost more than a particle's update starts sooner).
template <class Body>
void parallel_ranges(std::size_t n, int threads, Body&& body, std::size_t min_items = kParallelMin) {
    const int workers = n >= min_items ? std::max(1, threads) : 1;
    if (workers == 1) {
        body(std::size_t(0), n, 0);
        return;
    }
#ifdef _OPENMP
#pragma omp parallel num_threads(workers)
    {
        const int w = omp_get_thread_num();
        const int count = omp_get_num_threads();
        const std::size_t begin = n * w / count, end = n * (w + 1) / count;
        body(begin, end, w);
    }
#else
    body(std::size_t(0), n, 0);
#endif
}

// first() and second() side by side on two workers (one after the other
// on one): two serial jobs that share nothing they write.
template <class First, class Second>
void side_by_side(int threads, First&& first, Second&& second) {
    parallel_ranges(2, std::min(threads, 2), [&](std::size_t begin, std::size_t end, int) {
        for (std::size_t job = begin; job < end; ++job) job == 0 ? first() : second();
    }, 0);
}

// One vector for each worker of a loop, each on a cache line of its own: a
// worker's push_back writes its vector's end pointer, and two workers'
// pointers on one line would send that line from core to core at every push
// (a list rebuild's thousands of candidates, a bed's wall contacts).
template <class T>
class PerWorker {
public:
    void resize(std::size_t workers) { slots_.resize(workers); }
    std::vector<T>& operator[](std::size_t w) { return slots_[w].items; }
    const std::vector<T>& operator[](std::size_t w) const { return slots_[w].items; }
    std::size_t total() const {
        std::size_t n = 0;
        for (const Slot& s : slots_) n += s.items.size();
        return n;
    }
    // out = every worker's items, in worker order; the workers' vectors are
    // emptied. Each worker copies its own items (still in its core's cache)
    // to their place in out, where the next loops over them will read them,
    // instead of one core pulling every other core's items through its
    // cache. out is resized, not cleared first, so its elements are
    // constructed only where it grows. Fewer than min_items in all are
    // copied by one worker: a region costs more than copying them, and
    // beside a busy core far more.
    void copy_into(std::vector<T>& out, int threads, std::size_t min_items = kParallelMin) {
        std::vector<std::size_t> offset(slots_.size() + 1, 0);
        std::size_t filled = 0;
        for (std::size_t k = 0; k < slots_.size(); ++k) {
            offset[k + 1] = offset[k] + slots_[k].items.size();
            filled += !slots_[k].items.empty();
        }
        out.resize(offset.back());
        auto copy = [&](std::size_t first, std::size_t last, int) {
            for (std::size_t k = first; k < last; ++k) {
                std::copy(slots_[k].items.begin(), slots_[k].items.end(), out.begin() + std::ptrdiff_t(offset[k]));
                slots_[k].items.clear();
            }
        };
        // one worker per slot, the slots in worker order (a lone filled slot:
        // no region)
        if (filled > 1 && offset.back() >= min_items) parallel_ranges(slots_.size(), threads, copy, 0);
        else copy(0, slots_.size(), 0);
    }

private:
    struct alignas(64) Slot {
        std::vector<T> items;
    };
    std::vector<Slot> slots_;
};

// A barrier for the workers of one parallel region, between the phases of a
// colouring (parallel_passes): OpenMP's costs ~1.3 us on the 2-core machine, and a dense bed's
// step has a hundred or more of them (ten colours, ten passes), as much as
// the passes' work. The last to arrive starts the next generation; the others
// spin on it, and yield once they have spun for longer than a phase lasts
// (a worker whose core is busy elsewhere then costs its partner little).
class PhaseBarrier {
public:
    // workers: how many wait at this barrier (the same for every caller)
    void wait(int workers) {
        const unsigned generation = generation_.load(std::memory_order_acquire);
        if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == workers) {
            arrived_.store(0, std::memory_order_relaxed);
            generation_.fetch_add(1, std::memory_order_release);
            return;
        }
        for (int spin = 0; generation_.load(std::memory_order_acquire) == generation; ++spin) {
            if (spin < kSpins) pause();
            else std::this_thread::yield();
        }
    }

private:
    static constexpr int kSpins = 4000;
    static void pause() {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
    }
    alignas(64) std::atomic<int> arrived_{0};
    alignas(64) std::atomic<unsigned> generation_{0};
};

// body(begin, end, worker) over the phases of a colouring, pass after pass:
// phase c is the range [starts[c], starts[c + 1]), split among the workers,
// and every worker finishes phase c before any starts c + 1 (a barrier after
// each phase). For work whose items within a phase are independent
// (contacts of one colour share no particle), so the result does not depend
// on the number of workers. After each pass, after_pass(pass) runs on one
// worker while the others wait and says whether another pass follows (at
// most `passes` in all). All passes are one parallel region: a dense bed's
// step has ten velocity passes and four overlap passes, and a region costs
// ~3 us to start on the 2-core machine, ten times a barrier. Returns the
// passes run. The same sequence on one worker.
template <class Body, class AfterPass>
int parallel_passes(const std::vector<std::int32_t>& starts, int threads, int passes, Body&& body,
                    AfterPass&& after_pass) {
    const std::size_t phases = starts.empty() ? 0 : starts.size() - 1;
    const int workers = std::max(1, threads);
    auto one_worker = [&] {
        int run = 0;
        for (bool more = passes > 0; more;) {
            for (std::size_t c = 0; c < phases; ++c) body(std::size_t(starts[c]), std::size_t(starts[c + 1]), 0);
            more = after_pass(run++) && run < passes;
        }
        return run;
    };
    if (workers == 1 || phases == 0) return one_worker();
#ifdef _OPENMP
    int run = 0;
    PhaseBarrier barrier;
    bool more = passes > 0;
#pragma omp parallel num_threads(workers)
    {
        const int w = omp_get_thread_num();
        const int count = omp_get_num_threads();  // (the region may have fewer threads than asked)
        for (int pass = 0; more; ++pass) {
            for (std::size_t c = 0; c < phases; ++c) {
                const std::size_t first = std::size_t(starts[c]), n = std::size_t(starts[c + 1]) - first;
                body(first + n * w / count, first + n * (w + 1) / count, w);
                barrier.wait(count);
            }
            if (w == 0) {
                more = after_pass(pass) && pass + 1 < passes;
                run = pass + 1;
            }
            barrier.wait(count);  // (every worker reads more only after it was set)
        }
    }
    return run;
#else
    return one_worker();
#endif
}

template <class Body>
void parallel_for(std::size_t n, int threads, Body&& body) {
    parallel_ranges(n, threads, [&](std::size_t begin, std::size_t end, int) {
        for (std::size_t i = begin; i < end; ++i) body(i);
    });
}

}  // namespace pb
