#include "thread_policy.hpp"

#include <algorithm>

namespace pb {

namespace {
// A probe window lasts at least this long, so that timer resolution and one
// scheduler tick do not decide it.
constexpr double kWindowSeconds = 2e-3;
// All cores must beat one thread by this margin to be chosen (below it the
// second thread only adds the risk of waiting for a busy core).
constexpr double kMargin = 0.95;
constexpr long kMinRunWindows = 16, kMaxRunWindows = 1024;
// A probe window has at least kMinProbeSteps steps: a neighbour-list rebuild, a
// step that costs as much as a dozen or more others, comes every 20-50 steps
// in a moving gas, and in a window of 8 steps it is there or not by chance
// (one thread timed without one, all cores with one: all cores lose).
// Over 32 steps the windows hold one or two. Steps so long that 32 of them
// take more than kMaxProbeSeconds keep the shorter window: a probe that
// long is a large part of a short run (and of a bench's repeat).
constexpr double kMaxProbeSeconds = 25e-3;
// Running on all cores, a window more than kBehind times one thread's pace
// is behind (Phase::Run); a probe on all cores kFarBehind after its first
// window is cut short (waiting for a busy core costs several times a step:
// two threads ran 2.7-7x slower than one beside a busy core).
constexpr double kFarBehind = 2.0;
constexpr double kBehind = 1.25;
// (the probe on all cores starts right after the one on one thread, so its
// first step is skipped too; see step_done)
}  // namespace

void ThreadPolicy::choose(int threads) {
    skip_next_ = threads != max_threads_;  // (the run continues on what the probe ended on otherwise)
    // the same answer again: probe half as often; a new one: soon again
    run_windows_ = threads == chosen_ ? std::min(kMaxRunWindows, 2 * run_windows_) : kMinRunWindows;
    chosen_ = threads;
    phase_ = Phase::Run;
    done_ = 0;
    elapsed_ = 0.0;
    window_start_ = 0.0;
    windows_behind_ = 0;
}

void ThreadPolicy::start_probe() {
    skip_next_ = chosen_ != 1;
    phase_ = Phase::ProbeOne;
    done_ = 0;
    elapsed_ = 0.0;
}

void ThreadPolicy::step_done(double seconds) {
    if (max_threads_ == 1) return;
    // The first step after a change of thread count pays for waking threads
    // and moving data between caches: it is not counted (a run that changes
    // rarely pays it rarely).
    if (skip_next_) {
        skip_next_ = false;
        return;
    }
    ++done_;
    elapsed_ += seconds;
    switch (phase_) {
        case Phase::ProbeOne:
            if (done_ < probe_window_) return;
            one_per_step_ = elapsed_ / double(done_);
            // windows of about kWindowSeconds (at least 8 steps)
            window_ = std::clamp(long(kWindowSeconds / std::max(one_per_step_, 1e-9)), 8L, 1L << 20);
            probe_window_ =
                std::max(window_, std::min(kMinProbeSteps, long(kMaxProbeSeconds / std::max(one_per_step_, 1e-9))));
            phase_ = Phase::ProbeAll;
            skip_next_ = max_threads_ != 1;
            done_ = 0;
            elapsed_ = 0.0;
            return;
        case Phase::ProbeAll: {
            // behind one thread's pace already (a core is busy): cut short,
            // after a short window if far behind (a rebuild in it is not that
            // much), after half the probe if behind at all
            const double one_thread_time = one_per_step_ * double(done_);
            const bool behind = (done_ >= window_ && elapsed_ > kFarBehind * one_thread_time) ||
                                (2 * done_ >= probe_window_ && elapsed_ > one_thread_time);
            if (behind && elapsed_ > 0.5 * kWindowSeconds) return choose(1);
            if (done_ < probe_window_) return;
            return choose(elapsed_ < kMargin * one_thread_time ? max_threads_ : 1);
        }
        case Phase::Run:
            // On all cores, each window is held to the pace one thread had at
            // the last probe: two windows in a row behind it (one alone may
            // hold a neighbour-list rebuild, a step several times the others)
            // mean another program has taken a core since, and the next probe
            // could be thousands of steps away (probes grow rare on a quiet
            // machine). Probe now.
            if (chosen_ != 1 && done_ % window_ == 0) {
                const bool behind = elapsed_ - window_start_ > kBehind * one_per_step_ * double(window_);
                windows_behind_ = behind ? windows_behind_ + 1 : 0;
                window_start_ = elapsed_;
                if (windows_behind_ >= 2) {
                    run_windows_ = kMinRunWindows;  // (whatever the probe finds, look again soon)
                    return start_probe();
                }
            }
            if (done_ >= run_windows_ * window_) start_probe();
            return;
    }
}

}  // namespace pb
