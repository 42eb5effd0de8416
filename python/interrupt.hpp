// Long work from Python: the GIL released, Ctrl-C honoured. Python runs its
// signal handlers (SIGINT -> KeyboardInterrupt) only on the main thread and
// only when asked with the GIL held, so C++ that runs for long must ask now and
// then; these helpers do, and stop the work at a step boundary when a handler
// raised.
#pragma once

#include "studies/executor.hpp"

#include <pybind11/pybind11.h>

#include <chrono>
#include <csignal>
#include <exception>
#include <future>
#include <optional>
#include <utility>

namespace pb::python {

namespace py = pybind11;

// Asks Python's signal handlers (takes the GIL for it). Empty when none
// raised; else the exception they raised (KeyboardInterrupt for Ctrl-C),
// fetched, to be thrown once the work has stopped.
inline std::optional<py::error_already_set> pending_python_exception() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return std::nullopt;
    return py::error_already_set();
}

// Runs work(cancel) on its own thread while the calling thread, with the GIL
// released, waits and asks the signal handlers every 20 ms. When a handler
// raises, the cancellation is set (the studies' runs stop at their next step
// boundary and keep their checkpoints), the work is waited for, and the
// handler's exception is thrown; otherwise whatever work returned or threw.
template <class Work>
auto run_interruptibly(Work&& work) -> decltype(work(std::declval<const studies::Cancellation&>())) {
    studies::Cancellation cancel;
    std::optional<py::error_already_set> raised;
    auto future = std::async(std::launch::async, [&] { return work(cancel); });
    {
        py::gil_scoped_release released;
        while (future.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready) {
            if (raised) continue;
            raised = pending_python_exception();
            if (raised) cancel.cancel(SIGINT);
        }
    }
    if (raised) {
        try {
            future.get();
        } catch (...) {  // the interruption is what the caller asked about
        }
        throw std::move(*raised);
    }
    return future.get();
}

}  // namespace pb::python
