// The one executor of the studies: a pool of threads running numbered tasks,
// with cancellation. A cancelled executor starts no new task; tasks in flight
// see the same flag (a run passes it to the run loop's should_stop hook) and
// stop at their next step boundary.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>

namespace pb::studies {

// Set from anywhere (another thread, a signal handler: a lock-free atomic
// store), read by the executor and the runs. The reason is a free number; the
// command line uses the signal number.
class Cancellation {
public:
    void cancel(int reason) { reason_.store(reason == 0 ? -1 : reason); }
    bool cancelled() const { return reason_.load() != 0; }
    int reason() const { return reason_.load(); }
    void reset() { reason_.store(0); }

private:
    std::atomic<int> reason_{0};
};

class Executor {
public:
    // jobs: threads at most (<= 0: all cores).
    explicit Executor(int jobs, const Cancellation* cancel = nullptr);
    int jobs() const { return jobs_; }

    // Runs task(i) for i = 0 .. count-1, in that order of starting, on
    // min(jobs, count) threads. on_done(i) follows each task, one at a time
    // (under a lock: for progress). on_tick() runs on the calling thread about
    // every tick_ms while it waits. Returns how many tasks were started; the
    // first exception a task throws is rethrown after all threads stopped.
    std::size_t run(std::size_t count, const std::function<void(std::size_t)>& task,
                    const std::function<void(std::size_t)>& on_done = {},
                    const std::function<void()>& on_tick = {}, int tick_ms = 250);

private:
    int jobs_;
    const Cancellation* cancel_;
};

}  // namespace pb::studies
