#include "signals.hpp"

#include <atomic>
#include <cstdlib>

namespace pb {

namespace {

std::atomic<studies::Cancellation*> g_target{nullptr};
std::atomic<bool> g_second_exits{false};

extern "C" void on_stop_signal(int sig) {
    studies::Cancellation* target = g_target.load();
    if (!target) return;
    if (target->cancelled() && g_second_exits.load()) std::_Exit(128 + sig);
    target->cancel(sig);
}

}  // namespace

CancelOnSignal::CancelOnSignal(studies::Cancellation& cancel, bool second_signal_exits) {
    g_second_exits = second_signal_exits;
    g_target = &cancel;
    // a handler of ours also takes a SIGINT that a non-interactive shell's `&` set to be ignored
    struct sigaction sa {};
    sa.sa_handler = on_stop_signal;
    sa.sa_flags = SA_RESTART;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
}

CancelOnSignal::~CancelOnSignal() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
    g_target = nullptr;
}

int exit_code_for_signal(int reason) { return reason == SIGTERM ? 128 + SIGTERM : 128 + SIGINT; }

}  // namespace pb
