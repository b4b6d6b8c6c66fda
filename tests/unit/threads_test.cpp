// The pthread helpers (src/engines/threads.hpp): run_on_threads' pool of parked
// workers (reused across calls, shared by concurrent and nested calls, bounded),
// and what it and the parallel engines do when a thread cannot be started: no
// work runs, std::system_error is thrown, and no thread is left but the parked.
#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <fstream>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "engines/threads.hpp"
#include "raycaster/render.hpp"
#include "test_support.hpp"

namespace raycaster::detail {
namespace {

// ThreadSanitizer refuses to start threads in the child of a multi-threaded fork.
#if defined(__SANITIZE_THREAD__)
constexpr bool kThreadSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
constexpr bool kThreadSanitizer = true;
#else
constexpr bool kThreadSanitizer = false;
#endif
#else
constexpr bool kThreadSanitizer = false;
#endif

// The number of threads of this process, as the kernel counts them.
int process_threads() {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line)) {
        if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
    }
    ADD_FAILURE() << "/proc/self/status has no Threads: line";
    return -1;
}

// The process's thread count with no pool worker parked, once the runtime's own
// helpers exist: ThreadSanitizer starts a background thread at the first
// pthread_create, so start and join one thread before taking the count a test
// compares against.
int baseline_threads() {
    release_pooled_threads_for_testing();
    pthread_t warm_up;
    if (pthread_create(&warm_up, nullptr, [](void*) -> void* { return nullptr; }, nullptr) == 0) {
        pthread_join(warm_up, nullptr);
    }
    return process_threads();
}

// A joined thread may still be counted for a moment while the kernel finishes
// its exit after waking the joiner; wait (up to 2 s) for the count to settle.
int process_threads_settled(int expected) {
    int n = process_threads();
    for (int i = 0; i < 200 && n != expected; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        n = process_threads();
    }
    return n;
}

// ---- The injected pthread_create -----------------------------------------------
// Fails (with EAGAIN, as pthread_create does when out of resources) on call number
// g_fail_on (1-based); otherwise starts the thread through a wrapper that counts
// the workers that started and those whose start routine returned: started -
// finished is the number of injected workers alive.
std::atomic<int> g_calls{0};
std::atomic<int> g_started{0};
std::atomic<int> g_finished{0};
int g_fail_on = 0;

int live_workers() { return g_started.load() - g_finished.load(); }

struct Wrapped {
    void* (*start)(void*);
    void* arg;
};

void* counting_start(void* raw) {
    const std::unique_ptr<Wrapped> w(static_cast<Wrapped*>(raw));
    void* result = w->start(w->arg);
    g_finished.fetch_add(1);
    return result;
}

int failing_create(pthread_t* thread, const pthread_attr_t* attr, void* (*start)(void*), void* arg) {
    if (g_calls.fetch_add(1) + 1 == g_fail_on) return EAGAIN;
    auto* w = new Wrapped{.start = start, .arg = arg};
    const int rc = pthread_create(thread, attr, &counting_start, w);
    if (rc != 0) {
        delete w;
        return rc;
    }
    g_started.fetch_add(1);
    return 0;
}

// Installs failing_create for one test and restores pthread_create afterwards.
// Both ends empty the pool: the test's calls must start their workers through
// the hook, and none of its workers outlives it to move the counters later.
class InjectedCreate {
public:
    explicit InjectedCreate(int fail_on) {
        release_pooled_threads_for_testing();
        g_calls = 0;
        g_started = 0;
        g_finished = 0;
        g_fail_on = fail_on;
        set_thread_create_for_testing(&failing_create);
    }
    ~InjectedCreate() {
        set_thread_create_for_testing(nullptr);
        release_pooled_threads_for_testing();
    }
    InjectedCreate(const InjectedCreate&) = delete;
    InjectedCreate& operator=(const InjectedCreate&) = delete;
};

// The thread each share of a call ran on.
std::vector<pthread_t> threads_of(std::size_t count) {
    std::vector<pthread_t> seen(count);
    run_on_threads(count, [&](std::size_t i) { seen[i] = pthread_self(); });
    return seen;
}

// Waits, up to 5 s, until `arrived` reaches `all`; false if it never did.
bool meet(std::atomic<int>& arrived, int all) {
    arrived.fetch_add(1);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (arrived.load() < all) {
        if (std::chrono::steady_clock::now() > deadline) return false;
        std::this_thread::yield();
    }
    return true;
}

// ---- run_on_threads --------------------------------------------------------------

TEST(RunOnThreads, RunsEveryIndexExactlyOnce) {
    for (std::size_t count : {0u, 1u, 2u, 5u, 33u}) {
        std::vector<std::atomic<int>> runs(count);
        run_on_threads(count, [&](std::size_t i) { runs.at(i).fetch_add(1); });
        for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i << " of " << count;
    }
}

TEST(RunOnThreads, EachIndexOnItsOwnThread) {
    // The caller and count - 1 workers are alive at once when each waits for the
    // others (a barrier of 4; with fewer threads this would never finish, so the
    // wait is bounded and its failure reported).
    constexpr std::size_t count = 4;
    std::atomic<int> arrived{0};
    std::atomic<bool> all_met{true};
    run_on_threads(count, [&](std::size_t) {
        if (!meet(arrived, count)) all_met = false;
    });
    EXPECT_TRUE(all_met.load());
}

TEST(RunOnThreads, WorkZeroRunsOnTheCallerTheRestOnWorkers) {
    InjectedCreate inject(1000);
    const pthread_t caller = pthread_self();
    // One share: the caller runs it and no thread is started.
    EXPECT_TRUE(pthread_equal(threads_of(1)[0], caller));
    EXPECT_EQ(g_calls.load(), 0);
    // Five shares: share 0 on the caller, shares 1-4 on four threads of their own.
    const std::vector<pthread_t> seen = threads_of(5);
    EXPECT_TRUE(pthread_equal(seen[0], caller));
    for (std::size_t i = 1; i < seen.size(); ++i) {
        EXPECT_FALSE(pthread_equal(seen[i], caller)) << "share " << i;
        for (std::size_t j = 1; j < i; ++j) EXPECT_FALSE(pthread_equal(seen[i], seen[j])) << i << " and " << j;
    }
    EXPECT_EQ(g_calls.load(), 4);
}

TEST(RunOnThreads, WorkersAreReusedAcrossCalls) {
    // Calls of up to parked_thread_limit() + 1 shares keep all their workers
    // parked: after the first call starts them, later calls start none and run on
    // the same threads.
    InjectedCreate inject(1000);
    const std::size_t count = parked_thread_limit() + 1;
    const std::vector<pthread_t> first = threads_of(count);
    EXPECT_EQ(g_calls.load(), static_cast<int>(count - 1));
    EXPECT_EQ(live_workers(), static_cast<int>(count - 1)) << "parked, not joined";
    for (const std::size_t again : {count, std::size_t{2}, count}) {
        SCOPED_TRACE(std::to_string(again) + " shares");
        const std::vector<pthread_t> later = threads_of(again);
        EXPECT_TRUE(pthread_equal(later[0], pthread_self()));
        for (std::size_t i = 1; i < again; ++i) {
            const bool known =
                std::any_of(first.begin() + 1, first.end(), [&](pthread_t t) { return pthread_equal(t, later[i]); });
            EXPECT_TRUE(known) << "share " << i << " ran on a thread the first call did not have";
        }
        EXPECT_EQ(g_calls.load(), static_cast<int>(count - 1)) << "a later call started a thread";
    }
    // The hook: the parked workers are joined, and the next call starts its own.
    EXPECT_EQ(release_pooled_threads_for_testing(), count - 1);
    EXPECT_EQ(live_workers(), 0);
    threads_of(count);
    EXPECT_EQ(g_calls.load(), static_cast<int>(2 * (count - 1)));
}

TEST(RunOnThreads, AWorkerOnItsCallersCpuMovesToAnother) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    ASSERT_EQ(sched_getaffinity(0, sizeof allowed, &allowed), 0);
    if (CPU_COUNT(&allowed) < 2 || core_count() < 2) GTEST_SKIP() << "needs two CPUs";
    int home = 0;
    while (!CPU_ISSET(home, &allowed)) ++home;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(home, &one);
    // The caller keeps to one CPU. In each round the first call puts its worker on
    // that CPU too (the worker pins itself there, then lets itself run anywhere
    // again, and stays until something moves it); the second call must find it on
    // another CPU, moved by the pool as the call began.
    ASSERT_EQ(sched_setaffinity(0, sizeof one, &one), 0);
    struct Restore {
        cpu_set_t mask;
        ~Restore() { sched_setaffinity(0, sizeof mask, &mask); }
    } restore{.mask = allowed};
    const std::uint64_t moves_before = pool_moves();
    constexpr int kRounds = 20;
    int elsewhere = 0;
    for (int round = 0; round < kRounds; ++round) {
        run_on_threads(2, [&](std::size_t i) {
            if (i == 0) return;
            sched_setaffinity(0, sizeof one, &one);
            sched_setaffinity(0, sizeof allowed, &allowed);
        });
        int cpus[2] = {-1, -1};
        run_on_threads(2, [&](std::size_t i) { cpus[i] = sched_getcpu(); });
        EXPECT_EQ(cpus[0], home) << "round " << round << ": the caller";
        elsewhere += cpus[1] != home;
    }
    EXPECT_EQ(elsewhere, kRounds) << "rounds whose worker ran on another CPU than its caller";
    // The scheduler may move a worker first, now and then; the pool moved some.
    EXPECT_GE(pool_moves() - moves_before, std::uint64_t{1}) << "moves counted";
}

TEST(RunOnThreads, MoreWorkersThanTheParkedLimitAreJoinedBeforeTheCallReturns) {
    InjectedCreate inject(1000);
    const std::size_t limit = parked_thread_limit();
    const int before = baseline_threads();
    const std::size_t count = limit + 4;  // limit + 3 workers: 3 more than may stay parked
    std::vector<std::atomic<int>> runs(count);
    run_on_threads(count, [&](std::size_t i) { runs[i].fetch_add(1); });
    for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i;
    EXPECT_EQ(g_started.load(), static_cast<int>(limit + 3));
    EXPECT_EQ(g_finished.load(), 3) << "the extra workers were joined before the call returned";
    EXPECT_EQ(live_workers(), static_cast<int>(limit));
    EXPECT_EQ(process_threads_settled(before + static_cast<int>(limit)), before + static_cast<int>(limit));
    // A second such call finds the parked ones and starts only the 3 extra again.
    run_on_threads(count, [&](std::size_t i) { runs[i].fetch_add(1); });
    EXPECT_EQ(g_calls.load(), static_cast<int>(limit + 6));
    EXPECT_EQ(live_workers(), static_cast<int>(limit));
    EXPECT_EQ(release_pooled_threads_for_testing(), limit);
    EXPECT_EQ(live_workers(), 0);
    EXPECT_EQ(process_threads_settled(before), before);
}

TEST(RunOnThreads, WorkerExceptionIsRethrownAfterEveryShareFinished) {
    // Workers 2 and 4 throw; the other shares (the caller's among them) sleep
    // first, then count themselves done. The first exception in index order
    // (worker 2's) comes out, and only after every other share has finished.
    constexpr std::size_t count = 6;
    std::atomic<int> finished{0};
    try {
        run_on_threads(count, [&](std::size_t i) {
            if (i == 2 || i == 4) throw std::runtime_error("worker " + std::to_string(i));
            std::this_thread::sleep_for(std::chrono::milliseconds(30));
            finished.fetch_add(1);
        });
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "worker 2");
        EXPECT_EQ(finished.load(), 4);
    }
}

TEST(RunOnThreads, AnExceptionLeavesThePoolUsable) {
    // The caller's share and a worker's throw; the workers are parked as after any
    // call, and the next call runs every share on them, starting no thread.
    InjectedCreate inject(1000);
    const auto throwing = [](std::size_t i) {
        if (i != 1) throw std::invalid_argument("share " + std::to_string(i));
    };
    EXPECT_THROW(run_on_threads(3, throwing), std::invalid_argument);
    EXPECT_EQ(g_calls.load(), 2);
    std::vector<std::atomic<int>> runs(3);
    run_on_threads(3, [&](std::size_t i) { runs[i].fetch_add(1); });
    for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i;
    EXPECT_EQ(g_calls.load(), 2);
    EXPECT_EQ(live_workers(), 2);
}

TEST(RunOnThreads, FailedStartRunsNoWorkAndThrows) {
    const int before = baseline_threads();
    {
        // 5 shares want 4 workers; the 3rd start (for share 3) fails. Workers 1 and
        // 2 had started: they are parked, given no work, and nothing ran.
        InjectedCreate inject(3);
        std::atomic<int> ran{0};
        try {
            run_on_threads(5, [&](std::size_t) { ran.fetch_add(1); });
            FAIL() << "no exception";
        } catch (const std::system_error& e) {
            EXPECT_EQ(e.code().value(), EAGAIN);
            EXPECT_NE(std::string(e.what()).find("could not start thread 3 of 5 (no work was run)"),
                      std::string::npos)
                << e.what();
        }
        EXPECT_EQ(g_calls.load(), 3);
        EXPECT_EQ(g_started.load(), 2);
        EXPECT_EQ(ran.load(), 0);
        EXPECT_EQ(live_workers(), std::min(2, static_cast<int>(parked_thread_limit())));
        // Joined, the two workers had still run nothing.
        release_pooled_threads_for_testing();
        EXPECT_EQ(g_finished.load(), 2);
        EXPECT_EQ(ran.load(), 0);
        // The hook fails no more: the same call succeeds.
        run_on_threads(5, [&](std::size_t) { ran.fetch_add(1); });
        EXPECT_EQ(ran.load(), 5);
    }
    EXPECT_EQ(process_threads_settled(before), before);
}

TEST(RunOnThreads, ConcurrentCallsFromFourThreads) {
    // Four user threads each make calls of 1 to 5 shares at once. Every call runs
    // each of its shares once, on threads of its own (no worker serves two calls
    // at a time), and none waits for another.
    constexpr int kUsers = 4, kCalls = 60;
    std::vector<std::string> errors;
    std::mutex errors_mutex;
    std::vector<std::thread> users;
    for (int u = 0; u < kUsers; ++u) {
        users.emplace_back([&, u] {
            for (int c = 0; c < kCalls; ++c) {
                const std::size_t count = static_cast<std::size_t>(1 + (u + c) % 5);
                std::vector<int> runs(count, 0);
                std::vector<pthread_t> seen(count);
                run_on_threads(count, [&](std::size_t i) {
                    ++runs[i];
                    seen[i] = pthread_self();
                });
                bool ok = std::all_of(runs.begin(), runs.end(), [](int n) { return n == 1; });
                for (std::size_t i = 0; i < count; ++i) {
                    for (std::size_t j = 0; j < i; ++j) ok = ok && !pthread_equal(seen[i], seen[j]);
                }
                if (!ok) {
                    const std::lock_guard<std::mutex> lock(errors_mutex);
                    errors.push_back("user " + std::to_string(u) + ", call " + std::to_string(c));
                }
            }
        });
    }
    for (std::thread& t : users) t.join();
    for (const std::string& e : errors) ADD_FAILURE() << e << ": a share ran twice, never, or beside another";
}

TEST(RunOnThreads, NestedCallsGetWorkersOfTheirOwn) {
    // Each of 3 outer shares makes a call of 3 inner shares, and all 9 inner shares
    // wait for one another: 9 threads at once, the 3 outer ones among them, so the
    // inner calls took workers no one else held (with a worker waiting for a call
    // that waits for it, this would never finish; the wait is bounded).
    std::atomic<int> arrived{0};
    std::atomic<bool> all_met{true};
    std::atomic<int> inner_runs{0};
    run_on_threads(3, [&](std::size_t) {
        run_on_threads(3, [&](std::size_t) {
            inner_runs.fetch_add(1);
            if (!meet(arrived, 9)) all_met = false;
        });
    });
    EXPECT_EQ(inner_runs.load(), 9);
    EXPECT_TRUE(all_met.load());
}

TEST(RunOnThreads, ForkedChildStartsWorkersOfItsOwn) {
    if (kThreadSanitizer) GTEST_SKIP() << "ThreadSanitizer starts no thread in the child of a multi-threaded fork";
    // The parent has 2 parked workers. fork() copies only the calling thread, so
    // the child must start 2 workers of its own (through the hook, copied with
    // it) instead of handing its shares to threads it does not have and waiting
    // forever; an alarm turns such a wait into a failure.
    InjectedCreate inject(1000);
    threads_of(3);
    ASSERT_EQ(live_workers(), 2);
    const pid_t child = fork();
    ASSERT_NE(child, -1) << "fork failed";
    if (child == 0) {
        alarm(10);
        std::atomic<int> ran{0};
        run_on_threads(3, [&](std::size_t) { ran.fetch_add(1); });
        _exit(ran.load() == 3 && g_calls.load() == 4 ? 0 : 1);
    }
    int status = 0;
    ASSERT_EQ(waitpid(child, &status, 0), child);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
        << (WIFSIGNALED(status) ? "the child was killed by signal " + std::to_string(WTERMSIG(status))
                                : "the child exited with " + std::to_string(WEXITSTATUS(status)));
    // The parent's workers are still its own, and still parked.
    threads_of(3);
    EXPECT_EQ(g_calls.load(), 2);
}

// ---- The engines when pthread_create fails -----------------------------------------

Image white(int w, int h) { return Image(w, h, kWhite); }

std::vector<Light> some_lights(int n, int width, int height) {
    std::vector<Light> lights;
    for (int i = 0; i < n; ++i) {
        lights.push_back({Color{static_cast<std::uint8_t>(40 * i), 200, 90}, 30.0 + i,
                          PixelLocation{(3 * i) % width, (5 * i) % height}});
    }
    return lights;
}

struct FailureCase {
    Engine engine;
    int workers_wanted;  // what the engine starts: min(max_threads, lights or width) - 1, the caller being one
    int fail_on;
};

TEST(EngineThreadFailure, RenderThrowsSystemErrorHavingRunNoWork) {
    // 6 lights, 10 columns, max_threads 8: the lights engine runs min(8, 6) = 6
    // shares on the caller and 5 workers, the columns engine min(8, 10) = 8 on the
    // caller and 7. Fail each at the first, a middle and the last start. The
    // progress callback, called once per piece done, proves no piece was.
    const Image scene = white(10, 7);
    const std::vector<Light> lights = some_lights(6, 10, 7);
    const int before = baseline_threads();
    const FailureCase cases[] = {{.engine = Engine::lights, .workers_wanted = 5, .fail_on = 1},
                                 {.engine = Engine::lights, .workers_wanted = 5, .fail_on = 3},
                                 {.engine = Engine::lights, .workers_wanted = 5, .fail_on = 5},
                                 {.engine = Engine::columns, .workers_wanted = 7, .fail_on = 1},
                                 {.engine = Engine::columns, .workers_wanted = 7, .fail_on = 4},
                                 {.engine = Engine::columns, .workers_wanted = 7, .fail_on = 7}};
    for (const FailureCase& c : cases) {
        SCOPED_TRACE(std::string(engine_name(c.engine)) + ", start " + std::to_string(c.fail_on) + " of " +
                     std::to_string(c.workers_wanted) + " fails");
        InjectedCreate inject(c.fail_on);
        std::atomic<int> pieces{0};
        const RenderOptions options{.engine = c.engine,
                                    .max_threads = 8,
                                    .progress = [&](double) { pieces.fetch_add(1); }};
        EXPECT_THROW(render(scene, lights, options), std::system_error);
        EXPECT_EQ(pieces.load(), 0) << "a piece was done";
        EXPECT_EQ(g_calls.load(), c.fail_on);  // it stopped starting threads at the failure
        EXPECT_EQ(g_started.load(), c.fail_on - 1);
        // Those started are parked (up to the limit) or were joined.
        EXPECT_EQ(live_workers(), std::min(c.fail_on - 1, static_cast<int>(parked_thread_limit())));
        release_pooled_threads_for_testing();
        EXPECT_EQ(g_finished.load(), c.fail_on - 1);
        EXPECT_EQ(process_threads_settled(before), before);
    }
}

TEST(EngineThreadFailure, HookThatNeverFailsGivesTheSequentialImage) {
    // The injected function on a call number never reached: the render succeeds,
    // through the wrapper, and equals the sequential one.
    const Image scene = white(10, 7);
    const std::vector<Light> lights = some_lights(6, 10, 7);
    const Image expected = raycast_sequential(scene, lights);
    for (Engine engine : {Engine::lights, Engine::columns}) {
        InjectedCreate inject(1000);
        EXPECT_TRUE(testing::same_image(expected, render(scene, lights, {.engine = engine, .max_threads = 8})))
            << engine_name(engine);
        const int workers = engine == Engine::lights ? 5 : 7;
        EXPECT_EQ(g_started.load(), workers);
        EXPECT_EQ(live_workers(), std::min(workers, static_cast<int>(parked_thread_limit())));
    }
}

TEST(EngineThreadFailure, HookIsRestoredAndRenderingWorksAfterwards) {
    {
        InjectedCreate inject(1);
        EXPECT_THROW(render(white(4, 4), some_lights(2, 4, 4), {.engine = Engine::columns, .max_threads = 4}),
                     std::system_error);
    }
    // After the guard, pthread_create is back: the render starts its 3 workers
    // (the guard left none parked) and no call reaches the injected function.
    g_calls = 0;
    const Image scene = white(4, 4);
    const std::vector<Light> lights = some_lights(2, 4, 4);
    EXPECT_TRUE(testing::same_image(raycast_sequential(scene, lights), raycast_parallel_columns(scene, lights, 4)));
    EXPECT_EQ(g_calls.load(), 0);
    EXPECT_EQ(release_pooled_threads_for_testing(), std::min<std::size_t>(3, parked_thread_limit()));
}

}  // namespace
}  // namespace raycaster::detail
