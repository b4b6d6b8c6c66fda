// The pthread helpers (src/engines/threads.hpp) and what the parallel engines do
// when a thread cannot be started: every thread already started is joined, then
// std::system_error is thrown, and nothing is left running.
#include <gtest/gtest.h>

#include <pthread.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <memory>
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

// The process's thread count once the runtime's own helpers exist: ThreadSanitizer
// starts a background thread at the first pthread_create, so start and join one
// thread before taking the count a test compares against.
int baseline_threads() {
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
// the workers that started and finished.
std::atomic<int> g_calls{0};
std::atomic<int> g_started{0};
std::atomic<int> g_finished{0};
int g_fail_on = 0;

struct Wrapped {
    void* (*start)(void*);
    void* arg;
};

void* counting_start(void* raw) {
    const std::unique_ptr<Wrapped> w(static_cast<Wrapped*>(raw));
    // Slow enough that a thread not joined before the throw would still be running.
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    void* result = w->start(w->arg);
    g_finished.fetch_add(1);
    return result;
}

int failing_create(pthread_t* thread, const pthread_attr_t* attr, void* (*start)(void*), void* arg) {
    if (g_calls.fetch_add(1) + 1 == g_fail_on) return EAGAIN;
    auto* w = new Wrapped{start, arg};
    const int rc = pthread_create(thread, attr, &counting_start, w);
    if (rc != 0) {
        delete w;
        return rc;
    }
    g_started.fetch_add(1);
    return 0;
}

// Installs failing_create for one test and restores pthread_create afterwards.
class InjectedCreate {
public:
    explicit InjectedCreate(int fail_on) {
        g_calls = 0;
        g_started = 0;
        g_finished = 0;
        g_fail_on = fail_on;
        set_thread_create_for_testing(&failing_create);
    }
    ~InjectedCreate() { set_thread_create_for_testing(nullptr); }
    InjectedCreate(const InjectedCreate&) = delete;
    InjectedCreate& operator=(const InjectedCreate&) = delete;
};

// ---- run_on_threads --------------------------------------------------------------

TEST(RunOnThreads, RunsEveryIndexExactlyOnce) {
    for (std::size_t count : {0u, 1u, 2u, 5u, 33u}) {
        std::vector<std::atomic<int>> runs(count);
        run_on_threads(count, [&](std::size_t i) { runs.at(i).fetch_add(1); });
        for (std::size_t i = 0; i < count; ++i) EXPECT_EQ(runs[i].load(), 1) << "index " << i << " of " << count;
    }
}

TEST(RunOnThreads, EachIndexOnItsOwnThread) {
    // count threads are started: all of them are alive at once when each waits for
    // the others (a barrier of 4; with fewer threads this would never finish, so
    // the wait is bounded and its failure reported).
    constexpr std::size_t count = 4;
    std::atomic<int> arrived{0};
    std::atomic<bool> all_met{true};
    run_on_threads(count, [&](std::size_t) {
        arrived.fetch_add(1);
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
        while (arrived.load() < static_cast<int>(count)) {
            if (std::chrono::steady_clock::now() > deadline) {
                all_met = false;
                return;
            }
            std::this_thread::yield();
        }
    });
    EXPECT_TRUE(all_met.load());
}

TEST(RunOnThreads, WorkerExceptionIsRethrownAfterAllJoins) {
    // Workers 2 and 4 throw; the others sleep first, then count themselves done.
    // The first exception in index order (worker 2's) comes out, and only after
    // every other worker has finished.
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

TEST(RunOnThreads, FailedStartJoinsTheStartedThreadsAndThrows) {
    const int before = baseline_threads();
    {
        // 5 threads wanted, the 3rd start fails: threads 1 and 2 ran and were joined.
        InjectedCreate inject(3);
        std::atomic<int> ran{0};
        try {
            run_on_threads(5, [&](std::size_t) { ran.fetch_add(1); });
            FAIL() << "no exception";
        } catch (const std::system_error& e) {
            EXPECT_EQ(e.code().value(), EAGAIN);
            EXPECT_EQ(g_started.load(), 2);
            EXPECT_EQ(g_finished.load(), 2);  // both already joined when the error came out
            EXPECT_EQ(ran.load(), 2);
            EXPECT_NE(std::string(e.what()).find("thread 3 of 5"), std::string::npos) << e.what();
        }
    }
    EXPECT_EQ(process_threads_settled(before), before);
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
    int threads_wanted;  // what the engine starts: min(max_threads, lights or width)
    int fail_on;
};

TEST(EngineThreadFailure, RenderThrowsSystemErrorWithEveryStartedThreadJoined) {
    // 6 lights, 10 columns, max_threads 8: the lights engine starts min(8, 6) = 6
    // threads, the columns engine min(8, 10) = 8. Fail each at the first, a middle
    // and the last start.
    const Image scene = white(10, 7);
    const std::vector<Light> lights = some_lights(6, 10, 7);
    const int before = baseline_threads();
    const FailureCase cases[] = {{Engine::lights, 6, 1},  {Engine::lights, 6, 3},  {Engine::lights, 6, 6},
                                 {Engine::columns, 8, 1}, {Engine::columns, 8, 4}, {Engine::columns, 8, 8}};
    for (const FailureCase& c : cases) {
        SCOPED_TRACE(std::string(engine_name(c.engine)) + ", start " + std::to_string(c.fail_on) + " fails");
        InjectedCreate inject(c.fail_on);
        EXPECT_THROW(render(scene, lights, {.engine = c.engine, .max_threads = 8}), std::system_error);
        EXPECT_EQ(g_calls.load(), c.fail_on);          // it stopped starting threads at the failure
        EXPECT_EQ(g_started.load(), c.fail_on - 1);
        EXPECT_EQ(g_finished.load(), c.fail_on - 1);   // every started worker had finished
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
        EXPECT_EQ(g_started.load(), engine == Engine::lights ? 6 : 8);
        EXPECT_EQ(g_finished.load(), g_started.load());
    }
}

TEST(EngineThreadFailure, HookIsRestoredAndRenderingWorksAfterwards) {
    {
        InjectedCreate inject(1);
        EXPECT_THROW(render(white(4, 4), some_lights(2, 4, 4), {.engine = Engine::columns, .max_threads = 4}),
                     std::system_error);
    }
    // After the guard, pthread_create is back: no call reaches the injected function.
    g_calls = 0;
    const Image scene = white(4, 4);
    const std::vector<Light> lights = some_lights(2, 4, 4);
    EXPECT_TRUE(testing::same_image(raycast_sequential(scene, lights), raycast_parallel_columns(scene, lights, 4)));
    EXPECT_EQ(g_calls.load(), 0);
}

}  // namespace
}  // namespace raycaster::detail
