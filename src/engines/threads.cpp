#include "engines/threads.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cerrno>
#include <cstdint>
#include <exception>
#include <memory>
#include <new>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <utility>
#include <vector>

namespace raycaster::detail {
namespace {

ThreadCreateFn g_create = nullptr;

struct Call;

// How long a thread spins before it sleeps: a worker whose share is done, waiting
// for its next call, and a caller whose own share is done, waiting for its
// workers. Waking a sleeping thread costs 35-70 us on a VM whose other core went
// idle (measured here: the wake-up IPI and the idle vCPU's return), against
// renders of 0.2-3 ms, so a pool of sleepers cannot give two threads their
// speedup; OpenMP's and TBB's workers spin the same way, and longer. A call with
// more threads than cores does not spin at all: there a spinner takes a core
// from a thread with work (measured under ctest -j2 on 2 cores: the engines'
// agreement test, which runs up to dozens of threads, took 23.6 s when every call
// spun and 14.5 s when only calls of up to 2 threads do).
constexpr std::chrono::microseconds kWorkerSpin{1000};
constexpr std::chrono::microseconds kCallerSpin{2000};

// Whether a call of `count` threads spins: no more threads than cores.
bool spins(std::size_t count) { return count <= core_count(); }

// A pool thread: `call` and `quit` are atomics that a spinning worker polls, set
// under g_mutex; the rest but `thread` is guarded by g_mutex.
struct Worker {
    pthread_t thread{};
    pthread_cond_t wake = PTHREAD_COND_INITIALIZER;  // signalled when a sleeping worker gets `call`, `quit` or `warm`
    std::atomic<Call*> call{nullptr};  // the call whose share it runs; nullptr while idle; set under g_mutex
    std::size_t index = 0;             // which share of `call`, written before `call`
    std::atomic<bool> quit{false};     // set (under g_mutex) only while idle: return from worker_main
    bool sleeping = false;             // in pthread_cond_wait on `wake`; guarded by g_mutex
    bool warm = false;                 // woken to spin for a call about to come; guarded by g_mutex
    bool spin = true;                  // spin for the next call (its last call had no more threads than cores)
    Worker* next = nullptr;            // the next in a list: parked, or about to be joined

    ~Worker() { pthread_cond_destroy(&wake); }
};

// One run_on_threads call, on its caller's stack.
struct Call {
    const std::function<void(std::size_t)>& work;
    std::vector<std::exception_ptr>& errors;  // one per share, each written only by the thread running it
    // Workers still in work(i): changed under g_mutex, read without it while the
    // caller spins (the caller then takes g_mutex before the Call goes away).
    std::atomic<std::size_t> running{0};
    bool spin = true;                                // spins(the call's thread count)
    int caller_cpu = -1;                             // where the caller was when it handed out the shares
    bool waiting = false;                            // the caller sleeps on `done`; guarded by g_mutex
    pthread_cond_t done = PTHREAD_COND_INITIALIZER;  // signalled, under g_mutex, when running reaches 0

    ~Call() { pthread_cond_destroy(&done); }
};

// The pool itself is plain data that is never destroyed, so that a call made
// from a static destructor, even one that runs after g_closer's, still finds a
// working mutex (it then parks nothing).
constinit pthread_mutex_t g_mutex = PTHREAD_MUTEX_INITIALIZER;
constinit Worker* g_parked = nullptr;  // idle workers, the most recently used first
constinit std::size_t g_parked_count = 0;
constinit bool g_closed = false;  // set at exit: workers are joined instead of parked
// Parked workers of a parent process, in a forked child: their threads were not
// copied, so they are never joined or freed (destroying a condition variable the
// parent's thread waited on may block); kept reachable for leak checkers.
constinit Worker* g_lost_in_fork = nullptr;
// Workers moved off their caller's CPU (move_off), for pool_moves().
constinit std::atomic<std::uint64_t> g_moves{0};

// The worker's next call, or nullptr when it is to quit: spins a while, then
// sleeps until a call, quit or warm comes (warm: spin again).
Call* next_call(Worker& self) {
    const auto ready = [&] {
        return self.call.load(std::memory_order_acquire) != nullptr || self.quit.load(std::memory_order_acquire);
    };
    while (!spin_until(ready, self.spin ? kWorkerSpin : std::chrono::microseconds{0})) {
        pthread_mutex_lock(&g_mutex);
        bool warmed = false;
        while (!ready() && !warmed) {
            self.sleeping = true;
            pthread_cond_wait(&self.wake, &g_mutex);
            self.sleeping = false;
            warmed = std::exchange(self.warm, false);
        }
        self.spin = self.spin || warmed;
        pthread_mutex_unlock(&g_mutex);
    }
    return self.call.load(std::memory_order_acquire);
}

// Moves the calling thread off `cpu` when it may run elsewhere: sets its affinity
// to the others for a moment (Linux moves a thread that leaves its own CPU's set
// at once) and gives it back. Returns whether it moved.
//
// Why: a worker is started on its creator's CPU, and Linux may wake one there, and
// a spinning worker and its caller on one CPU share it for milliseconds before the
// balancer moves one of them. Building the obstacle map of large.png on two
// threads, 256 calls in a row of 400 found both shares on one CPU, at 120 us a
// build against 14 us on one thread (a loop, AMD EPYC, 2 vCPUs, 2026-12-22).
bool move_off(int cpu) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (cpu < 0 || cpu >= CPU_SETSIZE || sched_getaffinity(0, sizeof allowed, &allowed) != 0 ||
        !CPU_ISSET(cpu, &allowed) || CPU_COUNT(&allowed) < 2) {
        return false;
    }
    cpu_set_t others = allowed;
    CPU_CLR(cpu, &others);
    const bool moved = sched_setaffinity(0, sizeof others, &others) == 0;
    sched_setaffinity(0, sizeof allowed, &allowed);  // free to move again; it stays where it is now
    return moved;
}

void* worker_main(void* arg) {
    Worker& self = *static_cast<Worker*>(arg);
    while (Call* call = next_call(self)) {
        const std::size_t i = self.index;
        // A call of no more threads than cores has a core for each: not the caller's.
        if (call->spin && sched_getcpu() == call->caller_cpu && move_off(call->caller_cpu)) {
            g_moves.fetch_add(1, std::memory_order_relaxed);
        }
        try {
            call->work(i);
        } catch (...) {
            call->errors[i] = std::current_exception();
        }
        pthread_mutex_lock(&g_mutex);
        self.spin = call->spin;
        self.call.store(nullptr, std::memory_order_relaxed);
        if (call->running.fetch_sub(1, std::memory_order_acq_rel) == 1 && call->waiting) {
            pthread_cond_signal(&call->done);
        }
        pthread_mutex_unlock(&g_mutex);
    }
    return nullptr;
}

// Tells every worker of `list` (idle, with quit set under g_mutex) to return,
// then joins and frees them: all are woken before the first join, so that they
// wind down together.
void join_all(Worker* list) noexcept {
    for (Worker* w = list; w; w = w->next) pthread_cond_signal(&w->wake);
    while (list) {
        Worker* w = list;
        list = w->next;
        pthread_join(w->thread, nullptr);
        delete w;
    }
}

// Takes every parked worker out of the pool, marked to quit; the caller holds g_mutex.
Worker* unpark_all_locked() noexcept {
    Worker* list = g_parked;
    for (Worker* w = list; w; w = w->next) w->quit.store(true, std::memory_order_release);
    g_parked = nullptr;
    g_parked_count = 0;
    return list;
}

// Parks the idle workers of `crew` while there is room; returns the others,
// marked to quit, for join_all. The caller holds g_mutex.
Worker* park_locked(const std::vector<Worker*>& crew, std::size_t limit) noexcept {
    Worker* leaving = nullptr;
    for (Worker* w : crew) {
        if (!g_closed && g_parked_count < limit) {
            w->next = g_parked;
            g_parked = w;
            ++g_parked_count;
        } else {
            w->quit.store(true, std::memory_order_release);
            w->next = leaving;
            leaving = w;
        }
    }
    return leaving;
}

void park(const std::vector<Worker*>& crew) noexcept {
    if (crew.empty()) return;
    const std::size_t limit = parked_thread_limit();
    pthread_mutex_lock(&g_mutex);
    Worker* leaving = park_locked(crew, limit);
    pthread_mutex_unlock(&g_mutex);
    join_all(leaving);
}

// fork() copies only the forking thread. The handlers hold g_mutex across the
// fork, so the child's copy of the pool is not caught half-changed, and the
// child forgets the parked workers its copy names.
void before_fork() { pthread_mutex_lock(&g_mutex); }
void after_fork_in_parent() { pthread_mutex_unlock(&g_mutex); }
void after_fork_in_child() {
    while (g_parked) {
        Worker* w = g_parked;
        g_parked = w->next;
        w->next = g_lost_in_fork;
        g_lost_in_fork = w;
    }
    g_parked_count = 0;
    pthread_mutex_unlock(&g_mutex);  // held by this thread since before_fork
}

// The workers for shares 1 to count - 1 of a call: parked ones first, then new
// ones. If one cannot be started, those taken are parked again and
// std::system_error is thrown, before any of them was given work.
std::vector<Worker*> take_workers(std::size_t count) {
    std::vector<Worker*> crew;
    if (count <= 1) return crew;
    crew.reserve(count - 1);
    pthread_mutex_lock(&g_mutex);
    while (crew.size() < count - 1 && g_parked) {
        Worker* w = g_parked;
        g_parked = w->next;
        --g_parked_count;
        crew.push_back(w);
    }
    pthread_mutex_unlock(&g_mutex);
    if (crew.size() == count - 1) return crew;

    // Registered before the first worker exists: until then a fork has nothing to fix.
    static const int atfork = pthread_atfork(&before_fork, &after_fork_in_parent, &after_fork_in_child);
    (void)atfork;  // fails only for want of memory, and then a child just keeps stale entries
    const ThreadCreateFn create = g_create ? g_create : &pthread_create;
    while (crew.size() < count - 1) {
        int failure = 0;
        try {
            auto w = std::make_unique<Worker>();
            failure = create(&w->thread, nullptr, &worker_main, w.get());
            if (failure == 0) {
                crew.push_back(w.release());  // reserved: cannot throw
                continue;
            }
        } catch (...) {
            park(crew);
            throw;
        }
        const std::size_t failed = crew.size() + 1;  // the share the worker was for
        park(crew);
        throw std::system_error(failure, std::generic_category(),
                                "could not start thread " + std::to_string(failed) + " of " + std::to_string(count) +
                                    " (no work was run)");
    }
    return crew;
}

// Joins the parked workers at exit (the destructor of the static g_closer), and
// has every later call join its workers too. A worker busy in a call then
// (another thread still rendering while main returns) is its call's to join.
struct PoolCloser {
    ~PoolCloser() {
        pthread_mutex_lock(&g_mutex);
        g_closed = true;
        Worker* list = unpark_all_locked();
        pthread_mutex_unlock(&g_mutex);
        join_all(list);
    }
};
PoolCloser g_closer;

}  // namespace

void set_thread_create_for_testing(ThreadCreateFn create) { g_create = create; }

std::size_t core_count() {
    static const std::size_t cores = std::max(1u, std::thread::hardware_concurrency());
    return cores;
}

std::size_t parked_thread_limit() {
    static const std::size_t limit = std::max<std::size_t>(2, core_count());
    return limit;
}

void warm_pooled_threads(std::size_t count) {
    if (!spins(count + 1)) return;  // a call that will not spin
    pthread_mutex_lock(&g_mutex);
    for (Worker* w = g_parked; w && count > 0; w = w->next, --count) {
        if (!w->sleeping) continue;
        w->warm = true;
        pthread_cond_signal(&w->wake);
    }
    pthread_mutex_unlock(&g_mutex);
}

std::uint64_t pool_moves() { return g_moves.load(std::memory_order_relaxed); }

std::size_t release_pooled_threads_for_testing() {
    pthread_mutex_lock(&g_mutex);
    const std::size_t n = g_parked_count;
    Worker* list = unpark_all_locked();
    pthread_mutex_unlock(&g_mutex);
    join_all(list);
    return n;
}

namespace {

// A bad_alloc that says where it happened.
class NamedBadAlloc final : public std::bad_alloc {
public:
    explicit NamedBadAlloc(std::string what) : what_(std::move(what)) {}
    const char* what() const noexcept override { return what_.c_str(); }

private:
    std::string what_;
};

}  // namespace

void rethrow_naming(const std::exception_ptr& error, const std::string& prefix) {
    try {
        std::rethrow_exception(error);
    } catch (const std::bad_alloc& e) {
        throw NamedBadAlloc(prefix + ": " + e.what());
    } catch (const std::system_error& e) {
        // what() already holds the code's message; keep the code, not a second copy.
        throw std::system_error(e.code(), prefix + ": " + e.what());
    } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(prefix + ": " + e.what());
    } catch (const std::out_of_range& e) {
        throw std::out_of_range(prefix + ": " + e.what());
    } catch (const std::length_error& e) {
        throw std::length_error(prefix + ": " + e.what());
    } catch (const std::domain_error& e) {
        throw std::domain_error(prefix + ": " + e.what());
    } catch (const std::logic_error& e) {
        throw std::logic_error(prefix + ": " + e.what());
    } catch (const std::range_error& e) {
        throw std::range_error(prefix + ": " + e.what());
    } catch (const std::overflow_error& e) {
        throw std::overflow_error(prefix + ": " + e.what());
    } catch (const std::underflow_error& e) {
        throw std::underflow_error(prefix + ": " + e.what());
    } catch (const std::exception& e) {
        throw std::runtime_error(prefix + ": " + e.what());
    }
    // Not reached: anything that is not a std::exception (no message to extend)
    // left the try block unchanged. Said again for [[noreturn]].
    std::rethrow_exception(error);
}

void run_on_threads(std::size_t count, const std::function<void(std::size_t)>& work,
                    const std::function<std::string(std::size_t)>& share) {
    if (count == 0) return;
    std::vector<std::exception_ptr> errors(count);
    const std::vector<Worker*> crew = take_workers(count);  // throws before any work runs
    if (crew.empty()) {
        try {
            work(0);
        } catch (...) {
            errors[0] = std::current_exception();
        }
    } else {
        Call call{.work = work, .errors = errors, .running = {}, .spin = spins(count), .caller_cpu = sched_getcpu()};
        pthread_mutex_lock(&g_mutex);
        call.running.store(crew.size(), std::memory_order_relaxed);
        for (std::size_t k = 0; k < crew.size(); ++k) {
            crew[k]->index = k + 1;
            crew[k]->call.store(&call, std::memory_order_release);
            if (crew[k]->sleeping) pthread_cond_signal(&crew[k]->wake);  // a spinning one sees `call`
        }
        pthread_mutex_unlock(&g_mutex);
        try {
            work(0);
        } catch (...) {
            errors[0] = std::current_exception();
        }
        const std::size_t limit = parked_thread_limit();
        const auto finished = [&call] { return call.running.load(std::memory_order_acquire) == 0; };
        if (call.spin) spin_until(finished, kCallerSpin);
        pthread_mutex_lock(&g_mutex);
        call.waiting = true;
        while (!finished()) pthread_cond_wait(&call.done, &g_mutex);
        Worker* leaving = park_locked(crew, limit);
        pthread_mutex_unlock(&g_mutex);
        join_all(leaving);
    }
    for (std::size_t i = 0; i < count; ++i) {
        if (!errors[i]) continue;
        if (share) rethrow_naming(errors[i], share(i));
        std::rethrow_exception(errors[i]);
    }
}

}  // namespace raycaster::detail
