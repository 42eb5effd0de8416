#include "studies/executor.hpp"

#include "core/parallel.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pb::studies {

Executor::Executor(int jobs, const Cancellation* cancel)
    : jobs_(jobs > 0 ? jobs : hardware_threads()), cancel_(cancel) {}

std::size_t Executor::run(std::size_t count, const std::function<void(std::size_t)>& task,
                          const std::function<void(std::size_t)>& on_done, const std::function<void()>& on_tick,
                          int tick_ms) {
    if (count == 0) return 0;
    std::mutex mu;
    std::condition_variable cv;
    std::size_t next = 0;
    int running = int(std::min<std::size_t>(std::size_t(jobs_), count));
    std::exception_ptr first_error;

    auto worker = [&] {
        for (;;) {
            std::size_t i;
            {
                std::lock_guard<std::mutex> lock(mu);
                if ((cancel_ && cancel_->cancelled()) || first_error || next >= count) break;
                i = next++;
            }
            try {
                task(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mu);
                if (!first_error) first_error = std::current_exception();
            }
            std::lock_guard<std::mutex> lock(mu);
            if (on_done) on_done(i);
            cv.notify_all();
        }
        std::lock_guard<std::mutex> lock(mu);
        --running;
        cv.notify_all();
    };

    std::vector<std::thread> threads;
    const int n_threads = running;
    for (int j = 0; j < n_threads; ++j) threads.emplace_back(worker);
    {
        std::unique_lock<std::mutex> lock(mu);
        while (running > 0) {
            cv.wait_for(lock, std::chrono::milliseconds(tick_ms));
            if (on_tick) on_tick();
        }
    }
    for (auto& t : threads) t.join();
    if (first_error) std::rethrow_exception(first_error);
    return next;
}

}  // namespace pb::studies
