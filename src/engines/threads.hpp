// The engines' only use of threads: a call runs its shares on the calling thread
// and on parked pool workers, started once and reused by later calls.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>  // std::try_to_lock_t
#include <string>
#include <utility>
#include <vector>

namespace raycaster::detail {

using ThreadCreateFn = int (*)(pthread_t*, const pthread_attr_t*, void* (*)(void*), void*);

// Test seam: the function used in place of pthread_create from now on; nullptr
// restores pthread_create. It is called only when a call needs a worker and none
// is parked (release_pooled_threads_for_testing() empties the pool). Not
// thread-safe: set it before rendering.
void set_thread_create_for_testing(ThreadCreateFn create);

// Runs work(i) for every i in [0, count) at once, each on its own thread, and
// returns once every one has finished. work(0) runs on the calling thread,
// work(1) to work(count - 1) on pool workers: count 0 runs nothing and count 1
// uses no other thread. The workers are taken from those parked by earlier
// calls, and started (through pthread_create) only when none is parked; at most
// parked_thread_limit() stay parked after a call, the rest are joined before it
// returns. Any number of threads may call this at once, and work may call it
// again (nested): a call never waits for another call's workers. A worker
// outlives the call: thread_local state that work leaves behind is seen by the
// next call's work on that thread.
//
// Every worker a call needs is there before any work runs: if one cannot be
// started, no work(i) runs at all and std::system_error is thrown with
// pthread_create's code, naming the thread (numbered from 0, the caller, as the
// engines' shares are: "could not start thread 3 of 5"); the workers it had
// already are parked again. If work(i) throws, the first exception (in order of
// i) is rethrown after every work(i) has finished; with `share`, its message is
// prefixed with share(i) and ": " (say "light engine, thread 1 of 2 (lights
// 4-7)"; share is called after every work(i) finished), see rethrow_naming.
//
// Parked workers are joined when the program exits (the static destructors of
// threads.cpp); a call made after that, say from another static destructor,
// still works but parks nothing. fork(): the child holds none of the parent's
// workers (they were not copied), so its first call starts fresh ones; a fork
// from inside work(i) leaves the child waiting for workers it does not have.
void run_on_threads(std::size_t count, const std::function<void(std::size_t)>& work,
                    const std::function<std::string(std::size_t)>& share = {});

// In a call of no more threads than cores, a worker whose share is done spins for
// about a millisecond, ready for the next call, before it sleeps, and a caller
// whose own share is done spins for its workers up to two milliseconds before it
// sleeps (waking a sleeping thread costs tens of microseconds on a VM, against
// calls of a fraction of a millisecond). A call of more threads than cores does
// not spin: there a spinner would keep a core from a thread with work.
//
// Wakes up to `count` parked workers that sleep, so that they are spinning when a
// call of count + 1 threads comes moments later (render() calls it before its
// serial preparation); nothing when such a call would not spin.
void warm_pooled_threads(std::size_t count);

// The most workers left parked between calls: max(2, the core count).
std::size_t parked_thread_limit();

// The cores the system reports (std::thread::hardware_concurrency, at least 1).
// A share that waits for another by spinning should do so only in a call of no
// more threads than this: with more, the spinner takes a core from a thread with
// work (see warm_pooled_threads).
std::size_t core_count();

// How many times, since the program started, a worker found itself on its
// caller's CPU at the start of a call of no more threads than cores and moved to
// another (threads.cpp, move_off). For tests.
std::uint64_t pool_moves();

// Test hook: joins the workers parked now (those busy in a call are left alone)
// and returns how many, so that the next call starts its workers afresh through
// the create seam.
std::size_t release_pooled_threads_for_testing();

// Rethrows `error` with its message prefixed by `prefix` and ": ", keeping its
// kind: std::bad_alloc stays a bad_alloc, std::system_error keeps its code, the
// standard logic and runtime errors keep their type; any other std::exception
// becomes a std::runtime_error, and anything else is rethrown unchanged.
[[noreturn]] void rethrow_naming(const std::exception_ptr& error, const std::string& prefix);

// A pthread mutex held for the lifetime of the guard.
class PthreadMutex {
public:
    PthreadMutex() { pthread_mutex_init(&mutex_, nullptr); }
    ~PthreadMutex() { pthread_mutex_destroy(&mutex_); }
    PthreadMutex(const PthreadMutex&) = delete;
    PthreadMutex& operator=(const PthreadMutex&) = delete;

    class Lock {
    public:
        explicit Lock(PthreadMutex& m) : mutex_(m.mutex_) { pthread_mutex_lock(&mutex_); }
        // Takes the mutex only if no one holds it; owns() says whether it did.
        Lock(PthreadMutex& m, std::try_to_lock_t) : mutex_(m.mutex_), owns_(pthread_mutex_trylock(&mutex_) == 0) {}
        ~Lock() {
            if (owns_) pthread_mutex_unlock(&mutex_);
        }
        Lock(const Lock&) = delete;
        Lock& operator=(const Lock&) = delete;
        bool owns() const { return owns_; }
        // Releases the mutex early (the guard then owns nothing).
        void unlock() {
            if (owns_) pthread_mutex_unlock(&mutex_);
            owns_ = false;
        }

    private:
        pthread_mutex_t& mutex_;
        bool owns_ = true;
    };

private:
    pthread_mutex_t mutex_;
};

// A spinner's pause between polls.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

// A spinner lets other threads run (sched_yield) only once it has spun this long:
// most waits are shorter, and a yield costs them dearly on a VM. Measured here
// (AMD EPYC, 2 vCPUs, 2026-12-17), a sched_yield is a 1.3 us system call, and
// with a yield every 256 polls a pooled worker saw its next call 7 us late, every
// call (a call of two threads that do nothing took 14 us; 1.1-1.8 us without
// the yields).
inline constexpr std::chrono::microseconds kSpinBeforeYield{50};

// Spins until ready() or for `limit`; returns ready(). After kSpinBeforeYield it
// lets other threads run now and then (a spinner must not keep a core from a
// thread that has work). Without a limit it spins until ready(), however long:
// for waits of microseconds on other running threads (the obstacle map's
// bands), where sleeping and being woken would cost more.
template <class Ready>
bool spin_until(Ready&& ready, std::chrono::microseconds limit) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    for (unsigned n = 1;; ++n) {
        if (ready()) return true;
        cpu_relax();
        if (n % 64 == 0) {
            const auto spun = clock::now() - start;
            if (spun >= limit) return ready();
            if (n % 256 == 0 && spun >= kSpinBeforeYield) sched_yield();
        }
    }
}

template <class Ready>
void spin_until(Ready&& ready) {
    using clock = std::chrono::steady_clock;
    const auto start = clock::now();
    bool yielding = false;
    for (unsigned n = 1; !ready(); ++n) {
        cpu_relax();
        if (n % 256 == 0 && (yielding || (yielding = clock::now() - start >= kSpinBeforeYield))) sched_yield();
    }
}

// Calls visit(item, lock) once for every item of `items`, each while holding
// mutex_of(item) (visit may release the lock early): an item whose mutex another
// thread holds is passed over and tried again on the next pass, so that the
// thread works on something else instead of sleeping; when every item left is
// held elsewhere, it waits for the first.
template <class MutexOf, class Visit>
void visit_passing_over_held(std::vector<std::size_t> items, MutexOf&& mutex_of, Visit&& visit) {
    while (!items.empty()) {
        std::vector<std::size_t> held;
        for (const std::size_t item : items) {
            PthreadMutex::Lock lock(mutex_of(item), std::try_to_lock);
            if (!lock.owns()) {
                held.push_back(item);
                continue;
            }
            visit(item, lock);
        }
        if (held.size() == items.size()) {
            PthreadMutex::Lock lock(mutex_of(held.front()));
            visit(held.front(), lock);
            held.erase(held.begin());
        }
        items = std::move(held);
    }
}

}  // namespace raycaster::detail
