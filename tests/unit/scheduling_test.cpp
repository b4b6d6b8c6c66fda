// The engines' scheduling, seen through a recording kernel: a Kernel that lights
// nothing but logs every call. Over column chunks {0, 1, 5, wider than the image}
// x threads {1, 2, 3, 7, more than the items} x lights {0, 1, 8, 17}, each engine
// must give every (light, pixel of its reach) exactly one light() call, build each
// light's plan at most once (once when it reaches any pixel), hand every call the
// plan of its own light while it is alive, release every plan, and shade every
// reached pixel exactly once, after all of its lights were added. Then: a worker's
// exception comes out naming the thread's share.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <memory>
#include <mutex>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

#include "engines/engines.hpp"
#include "engines/threads.hpp"

namespace raycaster {
namespace {

using detail::Box;
using detail::LightBuffer;
using detail::LightSetup;
using detail::PreparedLight;

constexpr int kWidth = 23, kHeight = 9;  // odd sizes: no split comes out even

// A buffer of counts: how many lights were added to each pixel.
class CountBuffer final : public LightBuffer {
public:
    explicit CountBuffer(Box box) : LightBuffer(box), cells_(static_cast<std::size_t>(box.area()), 0) {}
    int& at(int x, int y) { return cells_[offset(x, y)]; }
    int at(int x, int y) const { return cells_[offset(x, y)]; }

private:
    std::vector<int> cells_;
};

class RecordingKernel;

// A plan that tells the kernel when it is released.
struct RecordingSetup final : LightSetup {
    RecordingSetup(const RecordingKernel& k, std::size_t i) : kernel(k), index(i) {}
    ~RecordingSetup() override;
    const RecordingKernel& kernel;
    std::size_t index;
};

class RecordingKernel : public detail::Kernel {
public:
    // rows_by_one_thread: check that each row of the output is shaded by one thread
    // (every engine but the column engine's chunks).
    RecordingKernel(const std::vector<PreparedLight>& lights, std::vector<Box> reaches, bool rows_by_one_thread = true)
        : lights_(lights),
          reaches_(std::move(reaches)),
          rows_by_one_thread_(rows_by_one_thread),
          lit_(lights.size() * kWidth * kHeight, 0),
          shaded_(kWidth * kHeight, 0),
          built_(lights.size(), 0),
          released_(lights.size(), 0) {}

    std::unique_ptr<LightBuffer> make_buffer(Box box, Image&, detail::Summing summing) const override {
        std::lock_guard<std::mutex> lock(mutex_);
        summings_.push_back(summing);
        return std::make_unique<CountBuffer>(box);
    }
    Box reach(const PreparedLight& light) const override { return reaches_[index(light)]; }
    // How each buffer asked for was to sum, in the order asked.
    std::vector<detail::Summing> summings() const {
        std::lock_guard<std::mutex> lock(mutex_);
        return summings_;
    }

    std::unique_ptr<const LightSetup> plan(const PreparedLight& light, RenderStats&) const override {
        const std::size_t i = index(light);
        std::lock_guard<std::mutex> lock(mutex_);
        ++built_[i];
        return std::make_unique<RecordingSetup>(*this, i);
    }

    void light(const PreparedLight& light, Box region, LightBuffer& buf, RenderStats& stats) const override {
        add(index(light), region, buf, stats);
        std::lock_guard<std::mutex> lock(mutex_);
        ++calls_without_plan_;
    }

    void light(const PreparedLight& light, const LightSetup* plan, Box region, LightBuffer& buf,
               RenderStats& stats) const override {
        const std::size_t i = index(light);
        {
            std::lock_guard<std::mutex> lock(mutex_);
            const auto* mine = dynamic_cast<const RecordingSetup*>(plan);
            if (!mine || mine->index != i || released_[i] != 0) {
                errors_.push_back("light " + std::to_string(i) + " was given " +
                                  (!mine ? std::string("no plan")
                                         : mine->index != i ? "light " + std::to_string(mine->index) + "'s plan"
                                                            : std::string("its released plan")));
            }
        }
        add(i, region, buf, stats);
    }

    void shade(const LightBuffer& buf, Box region, Image& out) const override {
        const auto& counts = static_cast<const CountBuffer&>(buf);
        std::lock_guard<std::mutex> lock(mutex_);
        for (int y = region.y0; y < region.y1; ++y) {
            // Each row of the output is written by one thread (the column engine
            // shades a band of rows across its blocks; parallel_columns.cpp).
            std::thread::id& by = row_shaded_by_[static_cast<std::size_t>(y)];
            if (by == std::thread::id{}) by = std::this_thread::get_id();
            if (rows_by_one_thread_ && by != std::this_thread::get_id()) {
                errors_.push_back("row " + std::to_string(y) + " shaded by two threads");
            }
            for (int x = region.x0; x < region.x1; ++x) {
                ++shaded_[static_cast<std::size_t>(y * kWidth + x)];
                const int want = lights_covering(x, y);
                if (counts.at(x, y) != want) {
                    errors_.push_back("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") shaded with " +
                                      std::to_string(counts.at(x, y)) + " of its " + std::to_string(want) +
                                      " lights added");
                }
                out.at(x, y) = Color{static_cast<std::uint8_t>(counts.at(x, y)), 0, 0};
            }
        }
    }

    void released(std::size_t i) const {
        std::lock_guard<std::mutex> lock(mutex_);
        ++released_[i];
    }

    // The checks, after a render.
    void expect_complete(const std::string& what, bool plans) const {
        SCOPED_TRACE(what);
        for (const std::string& e : errors_) ADD_FAILURE() << e;
        for (std::size_t i = 0; i < lights_.size(); ++i) {
            for (int y = 0; y < kHeight; ++y) {
                for (int x = 0; x < kWidth; ++x) {
                    const int want = inside(reaches_[i], x, y) ? 1 : 0;
                    ASSERT_EQ(lit_[(i * kHeight + static_cast<std::size_t>(y)) * kWidth + static_cast<std::size_t>(x)],
                              want)
                        << "light " << i << ", pixel (" << x << ", " << y << "): light() calls covering it";
                }
            }
            const bool reaches_any = !reaches_[i].empty();
            if (plans) {
                EXPECT_LE(built_[i], 1) << "light " << i << ": plans built";
                if (reaches_any) EXPECT_EQ(built_[i], 1) << "light " << i << ": plans built";
            } else {
                EXPECT_EQ(built_[i], 0) << "light " << i << ": the sequential engine builds no plans";
            }
            EXPECT_EQ(released_[i], built_[i]) << "light " << i << ": plans released";
        }
        if (plans) EXPECT_EQ(calls_without_plan_, 0) << "every call of a parallel engine passes a plan";
        for (int y = 0; y < kHeight; ++y) {
            for (int x = 0; x < kWidth; ++x) {
                ASSERT_EQ(shaded_[static_cast<std::size_t>(y * kWidth + x)], lights_covering(x, y) > 0 ? 1 : 0)
                    << "pixel (" << x << ", " << y << "): times shaded";
            }
        }
    }

protected:
    std::size_t index(const PreparedLight& light) const { return static_cast<std::size_t>(&light - lights_.data()); }

private:
    static bool inside(Box b, int x, int y) { return x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1; }
    int lights_covering(int x, int y) const {
        int n = 0;
        for (const Box& b : reaches_) n += inside(b, x, y);
        return n;
    }

    // The engine's buffer cells are written without this kernel's lock: keeping
    // them apart between threads is the engine's job (a tsan run checks it).
    void add(std::size_t i, Box region, LightBuffer& buf, RenderStats& stats) const {
        const Box box = region.intersect(reaches_[i]);
        auto& counts = static_cast<CountBuffer&>(buf);
        const Box held = buf.box();
        if (box.empty()) return;
        if (box.intersect(held).area() != box.area()) {
            std::lock_guard<std::mutex> lock(mutex_);
            errors_.push_back("light " + std::to_string(i) + ": region outside the buffer");
            return;
        }
        for (int y = box.y0; y < box.y1; ++y) {
            for (int x = box.x0; x < box.x1; ++x) ++counts.at(x, y);
        }
        stats.pairs_considered += static_cast<std::uint64_t>(box.area());
        std::lock_guard<std::mutex> lock(mutex_);
        for (int y = box.y0; y < box.y1; ++y) {
            for (int x = box.x0; x < box.x1; ++x) {
                ++lit_[(i * kHeight + static_cast<std::size_t>(y)) * kWidth + static_cast<std::size_t>(x)];
            }
        }
    }

    const std::vector<PreparedLight>& lights_;
    std::vector<Box> reaches_;
    bool rows_by_one_thread_;
    mutable std::mutex mutex_;
    mutable std::vector<int> lit_;  // light() calls covering (light, pixel)
    mutable std::vector<int> shaded_;
    mutable std::vector<int> built_, released_;
    mutable int calls_without_plan_ = 0;
    mutable std::vector<std::string> errors_;
    mutable std::vector<detail::Summing> summings_;
    mutable std::vector<std::thread::id> row_shaded_by_ = std::vector<std::thread::id>(kHeight);
};

RecordingSetup::~RecordingSetup() { kernel.released(index); }

// n lights with reaches of every kind: the whole image, a box inside it, one
// column, one row, a single pixel, none.
struct Lights {
    std::vector<PreparedLight> prepared;
    std::vector<Box> reaches;
};

Lights make_lights(std::size_t n) {
    std::mt19937 rng(static_cast<unsigned>(n) + 11);
    std::uniform_int_distribution<int> px(0, kWidth - 1), py(0, kHeight - 1);
    Lights l;
    for (std::size_t i = 0; i < n; ++i) {
        PreparedLight p;
        p.light.position = {px(rng), py(rng)};
        l.prepared.push_back(p);
        const int x0 = px(rng), y0 = py(rng);
        const int x1 = std::uniform_int_distribution<int>(x0 + 1, kWidth)(rng);
        const int y1 = std::uniform_int_distribution<int>(y0 + 1, kHeight)(rng);
        switch (i % 6) {
            case 0: l.reaches.push_back({0, 0, kWidth, kHeight}); break;
            case 1: l.reaches.push_back({x0, y0, x1, y1}); break;
            case 2: l.reaches.push_back({x0, 0, x0 + 1, kHeight}); break;
            case 3: l.reaches.push_back({0, y0, kWidth, y0 + 1}); break;
            case 4: l.reaches.push_back({x0, y0, x0 + 1, y0 + 1}); break;
            default: l.reaches.push_back({}); break;
        }
    }
    return l;
}

Image run(Engine engine, const detail::RenderJob& job, RenderStats& stats) {
    switch (engine) {
        case Engine::sequential: return detail::run_sequential(job, stats);
        case Engine::lights: return detail::run_parallel_lights(job, stats);
        case Engine::columns: return detail::run_parallel_columns(job, stats);
    }
    return {};
}

TEST(Scheduling, RecordingKernelSeesEveryPieceOnceEveryPlanOnceEveryPixelShadedOnce) {
    int renders = 0;
    for (const std::size_t n : {0u, 1u, 8u, 17u}) {
        const Lights lights = make_lights(n);
        const int many = static_cast<int>(std::max<std::size_t>(n, kWidth)) + 2;  // more than lights and columns
        for (const int threads : {1, 2, 3, 7, many}) {
            for (const int chunk : {0, 1, 5, kWidth + 4}) {
                for (const Engine engine : {Engine::sequential, Engine::lights, Engine::columns}) {
                    // The chunk matters to the columns engine only, the threads not to sequential.
                    if (engine != Engine::columns && chunk != 0) continue;
                    if (engine == Engine::sequential && threads != 1) continue;
                    const std::string what = std::string(engine_name(engine)) + ", " + std::to_string(n) +
                                             " lights, " + std::to_string(threads) + " threads, chunk " +
                                             std::to_string(chunk);
                    const RecordingKernel kernel(lights.prepared, lights.reaches,
                                                 engine != Engine::columns || chunk == 0);
                    const detail::RenderJob job{.kernel = kernel,
                                                .image = {0, 0, kWidth, kHeight},
                                                .lights = lights.prepared,
                                                .max_threads = threads,
                                                .column_chunk = chunk};
                    RenderStats stats;
                    const Image out = run(engine, job, stats);
                    ++renders;
                    kernel.expect_complete(what, engine != Engine::sequential);
                    std::uint64_t reached = 0;
                    for (const Box& b : lights.reaches) reached += static_cast<std::uint64_t>(b.area());
                    EXPECT_EQ(stats.pairs_considered, reached) << what;
                    const int items = engine == Engine::lights ? static_cast<int>(n)
                                      : chunk > 0              ? (kWidth + chunk - 1) / chunk
                                                               : kWidth;
                    const int started = engine == Engine::sequential ? 0 : std::min(threads, items);
                    EXPECT_EQ(stats.threads, started) << what;
                    if (engine == Engine::columns) {
                        EXPECT_EQ(stats.column_pieces, chunk > 0 ? items : started) << what;
                    }
                    // Threads writing the columns of a row each keep their own cells
                    // (kernel.hpp, Summing); one thread, or the light engine's bands
                    // of whole rows, sum into the output.
                    const std::vector<detail::Summing> summings = kernel.summings();
                    const std::size_t buffers =
                        engine != Engine::columns ? 1 : static_cast<std::size_t>(stats.column_pieces);
                    EXPECT_EQ(summings.size(), buffers) << what << ": buffers made";
                    const bool apart = engine == Engine::columns && started > 1;
                    for (const detail::Summing summing : summings) {
                        EXPECT_EQ(summing, apart ? detail::Summing::apart : detail::Summing::in_output) << what;
                    }
                    if (::testing::Test::HasFatalFailure()) return;
                }
            }
        }
    }
    EXPECT_EQ(renders, 4 * (1 + 5 + 5 * 4));
}

// ---- A worker's exception names the thread's share ------------------------------

// Throws std::runtime_error from light() for light `bad` on any region holding
// column `column` (or any region, when column < 0).
class ThrowingKernel final : public RecordingKernel {
public:
    ThrowingKernel(const std::vector<PreparedLight>& lights, std::vector<Box> reaches, std::size_t bad, int column)
        : RecordingKernel(lights, std::move(reaches)), bad_(bad), column_(column) {}
    void light(const PreparedLight& light, const LightSetup* plan, Box region, LightBuffer& buf,
               RenderStats& stats) const override {
        if (index(light) == bad_ && (column_ < 0 || (region.x0 <= column_ && column_ < region.x1))) {
            throw std::runtime_error("kernel failed on light " + std::to_string(bad_));
        }
        RecordingKernel::light(light, plan, region, buf, stats);
    }

private:
    std::size_t bad_;
    int column_;
};

std::string message_of(Engine engine, int threads, int chunk, std::size_t lights, std::size_t bad, int column) {
    const std::vector<PreparedLight> prepared(lights);
    const ThrowingKernel kernel(prepared, std::vector<Box>(lights, Box{0, 0, kWidth, kHeight}), bad, column);
    const detail::RenderJob job{.kernel = kernel,
                                .image = {0, 0, kWidth, kHeight},
                                .lights = prepared,
                                .max_threads = threads,
                                .column_chunk = chunk};
    RenderStats stats;
    try {
        run(engine, job, stats);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "(nothing thrown)";
}

TEST(Scheduling, LightEngineExceptionNamesTheThreadAndItsLights) {
    // 8 lights on 2 threads: thread 0 has lights 0-3, thread 1 lights 4-7.
    EXPECT_EQ(message_of(Engine::lights, 2, 0, 8, 5, -1),
              "light engine, thread 1 of 2 (lights 4-7): kernel failed on light 5");
    // 8 on 3: 0-2, 3-5, 6-7 (the first 8 % 3 = 2 threads take one more).
    EXPECT_EQ(message_of(Engine::lights, 3, 0, 8, 5, -1),
              "light engine, thread 1 of 3 (lights 3-5): kernel failed on light 5");
    EXPECT_EQ(message_of(Engine::lights, 3, 0, 8, 7, -1),
              "light engine, thread 2 of 3 (lights 6-7): kernel failed on light 7");
    // 3 lights on 3 threads: one each.
    EXPECT_EQ(message_of(Engine::lights, 3, 0, 3, 0, -1),
              "light engine, thread 0 of 3 (light 0): kernel failed on light 0");
}

// ---- The column engine shares out the bands of a block that is behind -----------

// Lights every region at once, except the left block's bands (x0 == 0), which take
// 50 ms each on the thread that made the kernel (the caller, whose share is the left
// block) and 250 ms on any other; logs which thread lit each band of the left
// block, and whether its plan was still alive when the band was done.
class SlowLeftKernel final : public detail::Kernel {
public:
    // Two blocks of 128 columns, each 4 bands of 128 rows (16,384 / 128 = 128).
    static constexpr int kColumns = 256, kRows = 512, kBandRows = 128;
    struct Plan final : LightSetup {
        explicit Plan(std::atomic<bool>& r) : released(r) {}
        ~Plan() override { released = true; }
        std::atomic<bool>& released;
    };
    std::unique_ptr<LightBuffer> make_buffer(Box box, Image&, detail::Summing) const override {
        return std::make_unique<CountBuffer>(box);
    }
    Box reach(const PreparedLight&) const override { return {.x0 = 0, .y0 = 0, .x1 = kColumns, .y1 = kRows}; }
    std::unique_ptr<const LightSetup> plan(const PreparedLight&, RenderStats&) const override {
        return std::make_unique<Plan>(released_);
    }
    void light(const PreparedLight&, Box, LightBuffer&, RenderStats&) const override {
        ADD_FAILURE() << "the column engine passes a plan";
    }
    void light(const PreparedLight&, const LightSetup*, Box region, LightBuffer& buf, RenderStats&) const override {
        auto& counts = static_cast<CountBuffer&>(buf);
        for (int y = region.y0; y < region.y1; ++y) {
            for (int x = region.x0; x < region.x1; ++x) ++counts.at(x, y);
        }
        if (region.x0 != 0) return;
        const bool mine = std::this_thread::get_id() == maker_;
        std::this_thread::sleep_for(std::chrono::milliseconds(mine ? 50 : 250));
        const std::lock_guard<std::mutex> lock(mutex_);
        left_bands_.emplace(region.y0, std::this_thread::get_id());
        if (released_) released_while_lit_ = true;
    }
    void shade(const LightBuffer& buf, Box region, Image& out) const override {
        const auto& counts = static_cast<const CountBuffer&>(buf);
        for (int y = region.y0; y < region.y1; ++y) {
            for (int x = region.x0; x < region.x1; ++x) {
                out.at(x, y) = Color{static_cast<std::uint8_t>(counts.at(x, y)), 0, 0};
            }
        }
    }
    // Band (by its first row) -> the thread that lit it.
    std::multimap<int, std::thread::id> left_bands() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return left_bands_;
    }
    bool released() const { return released_; }
    bool released_while_lit() const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return released_while_lit_;
    }

private:
    std::thread::id maker_ = std::this_thread::get_id();
    mutable std::mutex mutex_;
    mutable std::multimap<int, std::thread::id> left_bands_;
    mutable std::atomic<bool> released_{false};
    mutable bool released_while_lit_ = false;
};

TEST(Scheduling, ColumnsEngineSharesTheBandsOfABlockThatIsBehind) {
    // 256 x 512 on 2 threads: blocks of columns 0-127 and 128-255, each 4 bands of
    // 128 rows. The right block is done at once; its thread then takes bands of the
    // left block's last pass, so the left block's 4 bands are lit by both threads,
    // each band once, and every pixel is lit and shaded once. The other thread's
    // band takes 250 ms against 50 for each of the caller's: the caller has lit its
    // three bands 100 ms before that band is done, and must keep the plan until then.
    const std::vector<PreparedLight> lights(1);
    const SlowLeftKernel kernel;
    const detail::RenderJob job{.kernel = kernel,
                                .image = {.x0 = 0, .y0 = 0, .x1 = SlowLeftKernel::kColumns,
                                          .y1 = SlowLeftKernel::kRows},
                                .lights = lights,
                                .max_threads = 2,
                                .column_chunk = 0};
    RenderStats stats;
    const Image out = detail::run_parallel_columns(job, stats);
    const auto bands = kernel.left_bands();
    ASSERT_EQ(bands.size(), 4u);
    std::vector<std::thread::id> by;
    for (int y0 = 0; y0 < SlowLeftKernel::kRows; y0 += SlowLeftKernel::kBandRows) {
        ASSERT_EQ(bands.count(y0), 1u) << "band at row " << y0;
        by.push_back(bands.find(y0)->second);
    }
    std::sort(by.begin(), by.end());
    EXPECT_NE(by.front(), by.back()) << "the left block's bands were all lit by one thread";
    EXPECT_TRUE(kernel.released()) << "the plan is released at the end";
    EXPECT_FALSE(kernel.released_while_lit()) << "the plan was released while another thread lit a band with it";
    for (int y = 0; y < SlowLeftKernel::kRows; ++y) {
        for (int x = 0; x < SlowLeftKernel::kColumns; ++x) ASSERT_EQ(out.at(x, y), (Color{1, 0, 0})) << x << ", " << y;
    }
}

// Two lights over two blocks, where the left block (the caller's) must light its
// lights in two passes: the other thread holds light 1's plan, which takes 60 ms
// to make, while the caller's first pass lights light 0 over the left block (4
// bands of 30 ms). Light 0's plan is not made before light 1's has begun, so
// that the caller always finds light 1 held. The right block's bands take no
// time. Logs which thread lit each of the left block's bands, by light.
class TwoPassKernel final : public detail::Kernel {
public:
    static constexpr int kColumns = 256, kRows = 512;  // two blocks of 128 columns, 4 bands of 128 rows
    explicit TwoPassKernel(const std::vector<PreparedLight>& lights) : lights_(lights) {}
    struct Plan final : LightSetup {
        explicit Plan(std::size_t i) : index(i) {}
        std::size_t index;
    };
    std::unique_ptr<LightBuffer> make_buffer(Box box, Image&, detail::Summing) const override {
        return std::make_unique<CountBuffer>(box);
    }
    Box reach(const PreparedLight&) const override { return {.x0 = 0, .y0 = 0, .x1 = kColumns, .y1 = kRows}; }
    std::unique_ptr<const LightSetup> plan(const PreparedLight& light, RenderStats&) const override {
        const auto index = static_cast<std::size_t>(&light - lights_.data());
        if (index == 1) {
            light1_begun_ = true;
            std::this_thread::sleep_for(std::chrono::milliseconds(60));
        } else {
            const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
            while (!light1_begun_ && std::chrono::steady_clock::now() < give_up) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
            EXPECT_TRUE(light1_begun_) << "light 1's plan was not begun within 10 s";
        }
        return std::make_unique<Plan>(index);
    }
    void light(const PreparedLight&, Box, LightBuffer&, RenderStats&) const override {
        ADD_FAILURE() << "the column engine passes a plan";
    }
    void light(const PreparedLight&, const LightSetup* plan, Box region, LightBuffer& buf,
               RenderStats&) const override {
        auto& counts = static_cast<CountBuffer&>(buf);
        for (int y = region.y0; y < region.y1; ++y) {
            for (int x = region.x0; x < region.x1; ++x) ++counts.at(x, y);
        }
        if (region.x0 != 0) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
        const std::lock_guard<std::mutex> lock(mutex_);
        left_[static_cast<const Plan*>(plan)->index].emplace(region.y0, std::this_thread::get_id());
    }
    void shade(const LightBuffer& buf, Box region, Image& out) const override {
        const auto& counts = static_cast<const CountBuffer&>(buf);
        for (int y = region.y0; y < region.y1; ++y) {
            for (int x = region.x0; x < region.x1; ++x) {
                out.at(x, y) = Color{static_cast<std::uint8_t>(counts.at(x, y)), 0, 0};
            }
        }
    }
    // Light i's bands of the left block (by first row) -> the thread that lit it.
    std::multimap<int, std::thread::id> left(std::size_t i) const {
        const std::lock_guard<std::mutex> lock(mutex_);
        return left_[i];
    }

private:
    const std::vector<PreparedLight>& lights_;
    mutable std::atomic<bool> light1_begun_{false};
    mutable std::mutex mutex_;
    mutable std::multimap<int, std::thread::id> left_[2];
};

TEST(Scheduling, ColumnsEngineWaitsForALastPassThatOpensLater) {
    // The right block is done at about 60 ms; the left block's last pass (light 1)
    // opens at about 140 ms. The right block's thread waits for it and takes some of
    // its bands, instead of leaving the caller to light all four alone. (With one
    // core the engine does not wait: a waiting thread would keep the core.)
    if (detail::core_count() < 2) GTEST_SKIP() << "one core: the column engine's threads do not wait";
    const std::vector<PreparedLight> lights(2);
    const TwoPassKernel kernel(lights);
    const detail::RenderJob job{.kernel = kernel,
                                .image = {.x0 = 0, .y0 = 0, .x1 = TwoPassKernel::kColumns,
                                          .y1 = TwoPassKernel::kRows},
                                .lights = lights,
                                .max_threads = 2,
                                .column_chunk = 0};
    RenderStats stats;
    const Image out = detail::run_parallel_columns(job, stats);
    const std::thread::id caller = std::this_thread::get_id();
    const auto by_caller = [&](const std::multimap<int, std::thread::id>& bands) {
        return std::count_if(bands.begin(), bands.end(), [&](const auto& b) { return b.second == caller; });
    };
    // The setting: light 0 in a first pass of the caller's own, light 1 in the last.
    const auto first = kernel.left(0), last = kernel.left(1);
    ASSERT_EQ(first.size(), 4u);
    ASSERT_EQ(by_caller(first), 4) << "light 0 was not lit in a first pass of the caller's own";
    ASSERT_EQ(last.size(), 4u);
    EXPECT_LT(by_caller(last), 4) << "the other thread left before the left block's last pass opened";
    for (int y = 0; y < TwoPassKernel::kRows; ++y) {
        for (int x = 0; x < TwoPassKernel::kColumns; ++x) ASSERT_EQ(out.at(x, y), (Color{2, 0, 0})) << x << ", " << y;
    }
}

TEST(Scheduling, ColumnsEngineExceptionNamesTheThreadAndItsColumns) {
    // 23 columns in 3 blocks: 0-7, 8-15, 16-22. Light 1 fails on column 10's block.
    EXPECT_EQ(message_of(Engine::columns, 3, 0, 4, 1, 10),
              "columns engine, thread 1 of 3 (columns 8-15): kernel failed on light 1");
    EXPECT_EQ(message_of(Engine::columns, 3, 0, 4, 1, 22),
              "columns engine, thread 2 of 3 (columns 16-22): kernel failed on light 1");
    // Chunks of 5: column 10 is in the chunk of columns 10-14, taken by whichever
    // of the 2 threads asked for it.
    const std::string m = message_of(Engine::columns, 2, 5, 4, 1, 10);
    EXPECT_TRUE(m == "columns engine, thread 0 of 2 (chunk of columns 10-14): kernel failed on light 1" ||
                m == "columns engine, thread 1 of 2 (chunk of columns 10-14): kernel failed on light 1")
        << m;
    // Chunks of 1: column 22 alone.
    const std::string one = message_of(Engine::columns, 2, 1, 4, 1, 22);
    EXPECT_NE(one.find(" of 2 (chunk of column 22): kernel failed on light 1"), std::string::npos) << one;
}

TEST(Scheduling, RethrowNamingKeepsTheKindOfError) {
    const auto thrown = [](auto error) { return std::make_exception_ptr(error); };
    try {
        detail::rethrow_naming(thrown(std::invalid_argument("bad")), "share");
    } catch (const std::invalid_argument& e) {
        EXPECT_STREQ(e.what(), "share: bad");
    }
    try {
        detail::rethrow_naming(thrown(std::out_of_range("far")), "share");
    } catch (const std::out_of_range& e) {
        EXPECT_STREQ(e.what(), "share: far");
    }
    try {
        detail::rethrow_naming(thrown(std::bad_alloc()), "share");
    } catch (const std::bad_alloc& e) {
        EXPECT_EQ(std::string(e.what()), std::string("share: ") + std::bad_alloc().what());
    }
    try {
        detail::rethrow_naming(thrown(std::system_error(EAGAIN, std::generic_category(), "start")), "share");
    } catch (const std::system_error& e) {
        EXPECT_EQ(e.code().value(), EAGAIN);
        EXPECT_EQ(std::string(e.what()).rfind("share: start", 0), 0u) << e.what();
    }
    try {
        detail::rethrow_naming(std::make_exception_ptr(42), "share");
    } catch (int v) {
        EXPECT_EQ(v, 42) << "not a std::exception: rethrown as it was";
    }
}

TEST(Scheduling, RunOnThreadsNamesTheShareOfTheFirstFailingWorker) {
    try {
        detail::run_on_threads(
            4,
            [](std::size_t i) {
                if (i >= 2) throw std::runtime_error("worker " + std::to_string(i));
            },
            [](std::size_t i) { return "share " + std::to_string(i); });
        FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
        EXPECT_STREQ(e.what(), "share 2: worker 2");
    }
    // The caller's own share (and a lone share, run on no other thread) is named the same way.
    for (const std::size_t count : {1u, 3u}) {
        try {
            detail::run_on_threads(
                count, [](std::size_t i) { throw std::out_of_range("worker " + std::to_string(i)); },
                [](std::size_t i) { return "share " + std::to_string(i); });
            FAIL() << "no exception";
        } catch (const std::out_of_range& e) {
            EXPECT_STREQ(e.what(), "share 0: worker 0") << count << " shares";
        }
    }
}

}  // namespace
}  // namespace raycaster
