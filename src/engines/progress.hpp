// RenderOptions::progress for the threaded engines: threads count the pieces of
// work they finish (a sweep over a band, a light over a column piece) and the
// fraction done goes to the callback, one thread at a time, under a lock. A
// thread that finds the lock taken does not wait: a later piece reports a larger
// fraction anyway. Nothing here runs per pixel.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <functional>

#include "engines/threads.hpp"

namespace raycaster::detail {

class ProgressCounter {
public:
    // `report` may be empty (then advance() only returns); total >= 1.
    ProgressCounter(const std::function<void(double)>& report, std::size_t total)
        : report_(report), total_(total > 0 ? total : 1) {}

    // Thread-safe: one more piece of the total is done. The fraction reported is
    // read under the lock, so reports never decrease; the piece that completes
    // the total waits for the lock, so the last report is 1.
    void advance() {
        if (!report_) return;
        const std::size_t done = done_.fetch_add(1, std::memory_order_relaxed) + 1;
        const auto report = [&] {
            const std::size_t now = std::min(done_.load(std::memory_order_relaxed), total_);
            report_(static_cast<double>(now) / static_cast<double>(total_));
        };
        if (done >= total_) {
            PthreadMutex::Lock lock(mutex_);
            report();
            return;
        }
        PthreadMutex::Lock lock(mutex_, std::try_to_lock);
        if (lock.owns()) report();
    }

private:
    const std::function<void(double)>& report_;
    std::size_t total_;
    std::atomic<std::size_t> done_{0};
    PthreadMutex mutex_;
};

}  // namespace raycaster::detail
