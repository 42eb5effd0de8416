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
// A probe on all cores that loses time against one thread is followed by a
// run on one thread at least long enough that the loss is this share of it.
constexpr double kMaxProbeShare = 0.02;
// A phase on all cores this many steps' time (and a window) behind one
// thread's pace is far behind whatever its steps were: a step that costs a
// dozen others but was not flagged irregular is not yet a busy core.
constexpr double kSpikeSteps = 10.0;
// Irregular steps (step_done) are left out of the timing while they are
// fewer than this share of all steps.
constexpr double kIrregularShare = 0.25;
// (the probe on all cores starts right after the one on one thread, so its
// first step is skipped too; see step_done)
}  // namespace

void ThreadPolicy::choose(int threads) {
    skip_next_ = threads != max_threads_;  // (the run continues on what the probe ended on otherwise)
    // the same answer again: probe half as often; a new one: soon again
    run_windows_ = threads == chosen_ ? std::min(kMaxRunWindows, 2 * run_windows_) : kMinRunWindows;
    if (phase_ == Phase::ProbeAll && threads == 1) {
        // what the probe on all cores lost against one thread (beside a busy
        // core a single step can wait 16 ms or more): the run until the next
        // probe is long enough that probing costs at most kMaxProbeShare of it
        const double lost = phase_seconds_ - phase_one_thread_;
        const double window_seconds = one_per_step_ * double(window_);
        if (lost > 0.0 && window_seconds > 0.0)
            run_windows_ = std::max(run_windows_, long(std::min(double(kMaxRunWindows),
                                                                lost / (kMaxProbeShare * window_seconds))));
    }
    chosen_ = threads;
    begin_phase(Phase::Run);
    window_start_ = 0.0;
    windows_behind_ = 0;
}

void ThreadPolicy::start_probe() {
    // a run on one thread just timed hundreds of steps on one thread: the
    // probe's own few dozen count only where they are faster (one thread's
    // steps are slowed now and then when the scheduler puts it beside the busy
    // program: 4.5 ms a step against 0.67 for 26 steps, seen in a probe)
    one_in_run_ = phase_ == Phase::Run && chosen_ == 1 && done_ >= kMinProbeSteps ? elapsed_ / double(done_) : 0.0;
    skip_next_ = chosen_ != 1;
    begin_phase(Phase::ProbeOne);
}

void ThreadPolicy::probe_now() {
    run_windows_ = kMinRunWindows;  // (whatever the probe finds, look again soon)
    start_probe();
}

void ThreadPolicy::begin_phase(Phase phase) {
    phase_ = phase;
    done_ = 0;
    elapsed_ = 0.0;
    phase_seconds_ = 0.0;
    phase_one_thread_ = 0.0;
}

void ThreadPolicy::step_done(double seconds, bool irregular) {
    if (max_threads_ == 1) return;
    ++steps_;
    irregular_steps_ += irregular;
    // The first step after a change of thread count pays for waking threads
    // and moving data between caches: it is not counted (a run that changes
    // rarely pays it rarely).
    if (skip_next_) {
        skip_next_ = false;
        return;
    }
    // (while irregular steps are rare; when they are a large share of all, as
    // in a flow that rebuilds its list every few steps, they are the pace)
    const bool rare = irregular && kIrregularShare * double(steps_) > double(irregular_steps_);
    const bool on_all = threads() == max_threads_;
    if (rare && !on_all) irregular_one_ = irregular_one_ > 0.0 ? 0.75 * irregular_one_ + 0.25 * seconds : seconds;
    // Every step, irregular or not, counts toward how far behind one thread's
    // pace a phase on all cores is: a step beside a busy core can wait a whole
    // time slice of the scheduler (a rebuild 20-45 ms against 4-12 ms), and
    // more than a window behind is enough to know, at any step.
    if (on_all) {  // (a probe on one thread is not on all)
        phase_seconds_ += seconds;
        phase_one_thread_ += rare ? (irregular_one_ > 0.0 ? irregular_one_ : seconds) : one_per_step_;
        if (phase_seconds_ > kFarBehind * phase_one_thread_ + kWindowSeconds + kSpikeSteps * one_per_step_) {
            if (phase_ == Phase::ProbeAll) return choose(1);
            return probe_now();
        }
    }
    if (rare) return;
    ++done_;
    elapsed_ += seconds;
    switch (phase_) {
        case Phase::ProbeOne:
            // (the window, or what fits in kMaxProbeSeconds: the first probe
            // does not know yet how long a step takes)
            if (done_ < probe_window_ && elapsed_ < kMaxProbeSeconds) return;
            if (!warmed_up_) {
                // a run's first steps are not its pace (the first list, caches
                // still cold: up to twice a later step): time the next window
                warmed_up_ = true;
                done_ = 0;
                elapsed_ = 0.0;
                return;
            }
            one_per_step_ = elapsed_ / double(done_);
            if (one_in_run_ > 0.0) one_per_step_ = std::min(one_per_step_, one_in_run_);
            // windows of about kWindowSeconds (at least 8 steps)
            window_ = std::clamp(long(kWindowSeconds / std::max(one_per_step_, 1e-9)), 8L, 1L << 20);
            probe_window_ =
                std::max(window_, std::min(kMinProbeSteps, long(kMaxProbeSeconds / std::max(one_per_step_, 1e-9))));
            skip_next_ = max_threads_ != 1;
            begin_phase(Phase::ProbeAll);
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
                if (windows_behind_ >= 2) return probe_now();
            }
            if (done_ >= run_windows_ * window_) start_probe();
            return;
    }
}

}  // namespace pb
