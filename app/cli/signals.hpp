// The one place the program handles signals: while a CancelOnSignal lives,
// SIGINT and SIGTERM cancel the given Cancellation with the signal number, and
// the runs watching it stop at their next step boundary.
#pragma once

#include "studies/executor.hpp"

#include <csignal>

namespace pb {

class CancelOnSignal {
public:
    // second_signal_exits: a second signal while cancelled ends the process at
    // once (exit 128 + signal), for when stopping takes too long.
    explicit CancelOnSignal(studies::Cancellation& cancel, bool second_signal_exits = false);
    ~CancelOnSignal();
    CancelOnSignal(const CancelOnSignal&) = delete;
    CancelOnSignal& operator=(const CancelOnSignal&) = delete;

private:
    struct sigaction old_int_ {}, old_term_ {};
};

// The exit code for a run or study stopped by `reason` (a signal number): 130 or 143.
int exit_code_for_signal(int reason);

}  // namespace pb
