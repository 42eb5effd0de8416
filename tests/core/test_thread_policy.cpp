// The thread policy (core/thread_policy.hpp) against step times it is fed:
// it must pick all cores when they are faster, one thread when a busy core
// makes them slower, and the probing must cost little either way.
#include "core/thread_policy.hpp"

#include <doctest/doctest.h>

#include <functional>

namespace {
// Runs the policy over `steps` steps whose time is step_time(threads); returns
// the total time and the steps taken on all cores.
struct Outcome {
    double seconds = 0.0;
    long steps_on_all = 0;
};
// irregular(k): whether step k is flagged irregular (a rebuild) to the policy
Outcome simulate(pb::ThreadPolicy& policy, long steps, const std::function<double(int)>& step_time,
                 const std::function<bool(long)>& irregular = {}) {
    Outcome out;
    for (long k = 0; k < steps; ++k) {
        const int threads = policy.threads();
        const double t = step_time(threads);
        out.seconds += t;
        out.steps_on_all += threads == policy.max_threads();
        policy.step_done(t, irregular && irregular(k));
    }
    return out;
}
// Step times with a neighbour-list rebuild every 22 steps, 18 steps' cost
// (the gas of 10^5 at dt = 1e-3: 0.5 ms a step on one thread); all cores
// take `all` times one thread's time.
bool is_rebuild(long k) { return k % 22 == 21; }
std::function<double(int)> with_rebuilds(double all) {
    return [all, k = 0L](int t) mutable {
        const double one = is_rebuild(k++) ? 9e-3 : 0.5e-3;
        return t == 1 ? one : all * one;
    };
}
}  // namespace

TEST_CASE("thread policy: all cores on a quiet machine, one thread beside a busy core") {
    constexpr long kSteps = 200000;
    constexpr double kOne = 1e-3;  // s per step on one thread
    SUBCASE("quiet: two threads 1.8x faster") {
        pb::ThreadPolicy policy(2);
        const Outcome o = simulate(policy, kSteps, [](int t) { return t == 1 ? kOne : kOne / 1.8; });
        // nearly every step on both cores; the one-thread probes cost < 2 %
        CHECK(o.steps_on_all > 0.97 * kSteps);
        CHECK(o.seconds < 1.02 * kSteps * kOne / 1.8);
    }
    SUBCASE("busy: two threads 7x slower (waiting at barriers for a core another program holds)") {
        pb::ThreadPolicy policy(2);
        const Outcome o = simulate(policy, kSteps, [](int t) { return t == 1 ? kOne : 7.0 * kOne; });
        // never below 0.95x one thread: the probes on both cores are cut short
        CHECK(o.seconds < kSteps * kOne / 0.95);
        CHECK(o.steps_on_all < 0.01 * kSteps);
    }
    SUBCASE("a core frees up: the policy comes back to both") {
        pb::ThreadPolicy policy(2);
        simulate(policy, kSteps, [](int t) { return t == 1 ? kOne : 7.0 * kOne; });
        const Outcome o = simulate(policy, kSteps, [](int t) { return t == 1 ? kOne : kOne / 1.8; });
        CHECK(o.steps_on_all > 0.9 * kSteps);
    }
    SUBCASE("a core turns busy after a long quiet stretch: one thread within a few windows") {
        // quiet for long enough that the probes have grown rare (thousands of
        // steps apart), then another program takes a core: the policy notices
        // its steps on both cores falling behind one thread's pace at once
        // instead of at the next probe
        pb::ThreadPolicy policy(2);
        simulate(policy, kSteps, [](int t) { return t == 1 ? kOne : kOne / 1.8; });
        auto busy = [](int t) { return t == 1 ? kOne : 7.0 * kOne; };
        // the window under way, two windows of 8 steps behind, the probe's
        // one-thread window, half its window on all cores (16 steps) and its
        // untimed first step
        const Outcome first = simulate(policy, 100, busy);
        CHECK(first.steps_on_all <= 8 + 16 + 16 + 1);
        // the later probes, each cut short, cost less and less
        const long busy_steps = 2000;
        const Outcome o = simulate(policy, busy_steps - 100, busy);
        CHECK(first.seconds + o.seconds < busy_steps * kOne / 0.8);
        // and back to both cores once it is free again
        CHECK(simulate(policy, kSteps, [](int t) { return t == 1 ? kOne : kOne / 1.8; }).steps_on_all > 0.9 * kSteps);
    }
    SUBCASE("a step time that wanders does not keep it probing") {
        // a bed whose step grows slowly (particles fed in): both cores stay chosen
        pb::ThreadPolicy policy(2);
        long k = 0;
        const Outcome o = simulate(policy, kSteps, [&](int t) {
            const double grow = 1.0 + 2.0 * double(k++) / double(kSteps);  // 3x slower by the end
            return (t == 1 ? kOne : kOne / 1.8) * grow;
        });
        CHECK(o.steps_on_all > 0.97 * kSteps);
    }
    SUBCASE("a neighbour-list rebuild every 22 steps does not decide a probe") {
        // the gas of 10^5 at dt = 1e-3: a step of 0.5 ms on one thread, a
        // rebuild of 9 ms every 22 steps, both 1.6x faster on two threads; a
        // probe window of 8 steps holds a rebuild or not, by chance
        pb::ThreadPolicy flagged(2), unflagged(2);
        CHECK(simulate(flagged, kSteps, with_rebuilds(1.0 / 1.6), is_rebuild).steps_on_all > 0.95 * kSteps);
        CHECK(simulate(unflagged, kSteps, with_rebuilds(1.0 / 1.6)).steps_on_all > 0.95 * kSteps);
    }
    SUBCASE("busy, with rebuilds: still one thread") {
        pb::ThreadPolicy flagged(2), unflagged(2);
        CHECK(simulate(flagged, kSteps, with_rebuilds(5.0), is_rebuild).steps_on_all < 0.02 * kSteps);
        CHECK(simulate(unflagged, kSteps, with_rebuilds(5.0)).steps_on_all < 0.02 * kSteps);
    }
    SUBCASE("busy: a flagged rebuild that waits a time slice is not left out") {
        // beside a busy core, a rebuild on two threads waited 20-45 ms
        // against 4-12 ms on one (measured): the probe on all cores is cut
        // at that step, and the loss spaces the next probe out
        pb::ThreadPolicy policy(2);
        const Outcome o = simulate(
            policy, kSteps,
            [k = 0L](int t) mutable {
                const bool rebuild = is_rebuild(k++);
                if (t == 1) return rebuild ? 9e-3 : 0.7e-3;
                return rebuild ? 40e-3 : 0.65e-3;  // the plain steps barely behind
            },
            is_rebuild);
        const double one_thread = kSteps * (21 * 0.7e-3 + 9e-3) / 22;
        CHECK(o.seconds < one_thread / 0.97);
    }
    SUBCASE("busy and erratic: a probe that happened to be fast does not hold all cores for long") {
        // beside a busy core the steps on two threads are fast for a while,
        // then wait a time slice: most of the time, several times one thread
        pb::ThreadPolicy policy(2);
        const Outcome o = simulate(policy, kSteps, [k = 0L](int t) mutable {
            ++k;
            if (t == 1) return kOne;
            return (k / 40) % 3 == 0 ? 0.6 * kOne : 4.0 * kOne;
        });
        CHECK(o.seconds < kSteps * kOne / 0.95);
    }
    SUBCASE("a second core that barely helps is not worth its risk") {
        pb::ThreadPolicy policy(2);
        const Outcome o = simulate(policy, kSteps, [](int t) { return t == 1 ? kOne : 0.99 * kOne; });
        CHECK(o.steps_on_all < 0.05 * kSteps);
    }
    SUBCASE("one core: nothing to choose") {
        pb::ThreadPolicy policy(1);
        CHECK(simulate(policy, 1000, [](int) { return kOne; }).steps_on_all == 1000);
    }
}
