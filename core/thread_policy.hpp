// How many threads the particle loops use when the caller leaves it to the
// simulation (Simulation::set_threads(kAutoThreads), the default of `run`).
//
// The result is the same bit for bit with any number of threads
// (parallel.hpp), so the count is free to change from one step to the next;
// only the speed depends on it. On a quiet machine all cores win. While
// another program holds a core (a sweep, a build, a second simulation), a
// step on all cores waits at every barrier for a thread that is not running
// and can be many times slower than one thread. No static rule knows which
// case holds, so the policy measures: every so often it times a window of
// steps on one thread and a window on all, and runs on the faster until the
// next probe. A probe on all cores that falls behind one thread's pace is cut
// short (at the very step that puts it a window and ten steps behind: beside a
// busy core one step can wait a 16 ms time slice), what it lost spaces the
// next probe out, and probes that keep giving the same answer grow rarer, so
// probing costs a few per cent at first and well under one per cent after. While it
// runs on all cores, a stretch of steps well behind one thread's pace at the
// last probe starts a probe at once (a core taken after a long quiet run).
// Steps that rebuild the neighbour list cost many others and come every few
// dozen steps: a window holds one or not by chance, so while they are rare
// they are not timed at all, and windows compare the steps that are alike.
#pragma once

#include <cstdint>

namespace pb {

constexpr int kAutoThreads = 0;

class ThreadPolicy {
public:
    explicit ThreadPolicy(int max_threads = 1) : max_threads_(max_threads < 1 ? 1 : max_threads) {}
    int max_threads() const { return max_threads_; }
    // Threads for the next step.
    int threads() const { return phase_ == Phase::ProbeOne ? 1 : phase_ == Phase::ProbeAll ? max_threads_ : chosen_; }
    // The step just taken at threads() took this long (wall-clock seconds);
    // irregular: it did a rare piece of work the others do not (a neighbour
    // list rebuilt), so it is left out of the timing while such steps are rare.
    void step_done(double seconds, bool irregular = false);

private:
    enum class Phase : std::int8_t { ProbeOne, ProbeAll, Run };
    void choose(int threads);
    void start_probe();
    // a run on all cores fell behind one thread's pace: probe at once
    void probe_now();
    void begin_phase(Phase phase);

    int max_threads_ = 1;
    int chosen_ = 1;
    Phase phase_ = Phase::ProbeOne;
    bool skip_next_ = false;     // the next step follows a change of thread count: not timed
    long window_ = 8;            // steps per window (grown until a window lasts about kWindowSeconds)
    static constexpr long kMinProbeSteps = 32;  // (why: thread_policy.cpp)
    long probe_window_ = kMinProbeSteps;  // steps per probe window: window_, or kMinProbeSteps within kMaxProbeSeconds
    long done_ = 0;              // steps of the current phase so far
    double elapsed_ = 0.0;       // s, wall time of the current phase so far
    double one_per_step_ = 0.0;  // s, a step on one thread in the last probe
    long run_windows_ = 16;      // windows between probes (doubles while the answer holds)
    double window_start_ = 0.0;  // s, elapsed_ where the run's current window began
    int windows_behind_ = 0;     // windows in a row behind one thread's pace (Run on all cores)
    double phase_seconds_ = 0.0;     // s, every step of the phase on all cores, irregular ones too
    double phase_one_thread_ = 0.0;  // s, what those steps would have taken on one thread
    double one_in_run_ = 0.0;        // s, a step in the run on one thread before this probe (0: none)
    double irregular_one_ = 0.0;     // s, an irregular step on one thread (a running mean; 0: none seen)
    bool warmed_up_ = false;     // the run's first window on one thread was left untimed
    long steps_ = 0;             // steps seen in all, and how many were irregular
    long irregular_steps_ = 0;
};

}  // namespace pb
