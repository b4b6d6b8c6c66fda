// The engines agree with each other and with a straightforward re-implementation
// of the model written here from the rules of issue 2 (not from the library's
// kernel): a few thousand small random scenes, every engine, several thread
// counts, with and without pruning. Also: the argument checks of render() and
// small renders worked out by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <sys/resource.h>

#include "raycaster/render.hpp"
#include "test_support.hpp"

namespace raycaster {
namespace {

// ---- The model, written out plainly from the rules ------------------------------

namespace model {

bool solid(const Image& scene, int x, int y) {  // rule 1
    const Color c = scene.at(x, y);
    return c.r + c.g + c.b < 10;
}

bool near(int ax, int ay, int bx, int by) { return std::abs(ax - bx) <= 1 && std::abs(ay - by) <= 1; }

double round_half_away(double v) { return v < 0 ? -std::floor(-v + 0.5) : std::floor(v + 0.5); }

// Rule 8 with rules 6 and 7 written inline.
bool sees(const Image& scene, int lx, int ly, int px, int py) {
    if (near(lx, ly, px, py)) return true;
    const double eps = 1e-8;
    double dx, dy;  // rule 6
    if (lx == px) {
        dx = 0;
        dy = py < ly ? -1 : 1;
    } else if (ly == py) {
        dx = px < lx ? -1 : 1;
        dy = 0;
    } else {
        const double t = std::atan2((py + 0.5) - (ly + 0.5), (px + 0.5) - (lx + 0.5));
        dx = std::cos(t);
        dy = std::sin(t);
    }
    double x = lx, y = ly;
    for (int guard = 0; guard < 1000; ++guard) {
        // Rule 7, a-f.
        const int sx = dx < 0 ? -1 : 1;
        const int sy = dy < 0 ? -1 : 1;
        const double ax = std::fabs(x - round_half_away(x)) < eps ? x + sx * 2 * eps : x;
        const double ay = std::fabs(y - round_half_away(y)) < eps ? y + sy * 2 * eps : y;
        const int bx = static_cast<int>(dx < 0 ? std::floor(ax) : std::ceil(ax));
        const int by = static_cast<int>(dy < 0 ? std::floor(ay) : std::ceil(ay));
        const double gx = bx - ax, gy = by - ay;
        int cx, cy;
        if (std::fabs(dx) < eps) {
            y = by;
            cx = static_cast<int>(std::trunc(x));
            cy = by;
        } else if (std::fabs(dy) < eps) {
            x = bx;
            cx = bx;
            cy = static_cast<int>(std::trunc(y));
        } else if (std::fabs(gx / dx) < std::fabs(gy / dy)) {
            x = bx;
            y += dy * std::fabs(gx / dx);
            cx = bx;
            if (std::fabs(y - round_half_away(y)) < 8 * eps) {
                y = by;
                cy = by;
            } else {
                cy = by - sy;
            }
        } else {
            x += dx * std::fabs(gy / dy);
            y = by;
            cy = by;
            if (std::fabs(x - round_half_away(x)) < 8 * eps) {
                x = bx;
                cx = bx;
            } else {
                cx = bx - sx;
            }
        }
        if (near(cx, cy, px, py)) return true;
        // Cells outside the scene are open; the walk stays in the box of L and P anyway.
        if (cx >= 0 && cy >= 0 && cx < scene.width() && cy < scene.height() && solid(scene, cx, cy)) return false;
    }
    ADD_FAILURE() << "model walk from (" << lx << ", " << ly << ") to (" << px << ", " << py << ") ran away";
    return false;
}

Image render(const Image& scene, const std::vector<Light>& lights) {
    Image out(scene.width(), scene.height());
    for (int py = 0; py < scene.height(); ++py) {
        for (int px = 0; px < scene.width(); ++px) {
            if (solid(scene, px, py)) continue;  // rule 5: black
            int sum[3] = {0, 0, 0};
            for (const Light& l : lights) {
                if (!sees(scene, l.position.x, l.position.y, px, py)) continue;
                const std::int64_t ddx = px - l.position.x, ddy = py - l.position.y;
                const std::int64_t d2 = ddx * ddx + ddy * ddy;  // rule 2
                const float k = static_cast<float>(std::exp(-static_cast<double>(d2) / l.strength));
                const std::uint8_t c[3] = {l.color.r, l.color.g, l.color.b};
                for (int ch = 0; ch < 3; ++ch) {
                    float v = static_cast<float>(c[ch]) * k;
                    if (v > 255.0f) v = 255.0f;
                    sum[ch] = std::min(sum[ch] + static_cast<int>(static_cast<std::uint8_t>(v)), 255);  // rule 3
                }
            }
            const Color s = scene.at(px, py);
            const std::uint8_t sc[3] = {s.r, s.g, s.b};
            std::uint8_t o[3];
            for (int ch = 0; ch < 3; ++ch) {  // rule 4, one float operation at a time
                float v = static_cast<float>(sum[ch]) / 255.0f;
                v = v * static_cast<float>(sc[ch]);
                v = v / 255.0f;
                if (v < 0.0f) v = 0.0f;
                if (v > 1.0f) v = 1.0f;
                const float scaled = 255.0f * v;
                o[ch] = static_cast<std::uint8_t>(scaled);
            }
            out.at(px, py) = {o[0], o[1], o[2]};
        }
    }
    return out;
}

}  // namespace model

// ---- Random scenes -----------------------------------------------------------------

struct Scene {
    Image image;
    std::vector<Light> lights;
    std::string name;
};

Scene random_scene(std::mt19937& rng, int index) {
    std::uniform_int_distribution<int> size(1, 24), byte(0, 255), low(0, 5), lights_n(0, 6), mode(0, 3);
    std::uniform_real_distribution<double> unit(0.0, 1.0), log_strength(std::log(0.25), std::log(1e5));
    const int w = size(rng), h = size(rng);
    const double density = unit(rng) * 0.6;
    Image image(w, h);
    for (Color& c : image.pixels()) {
        if (unit(rng) < density) {
            // Solid: mostly black, sometimes dark colours just under the threshold.
            c = unit(rng) < 0.5 ? kBlack : Color{static_cast<std::uint8_t>(low(rng)), static_cast<std::uint8_t>(low(rng)),
                                                 static_cast<std::uint8_t>(low(rng) % 4)};
        } else {
            switch (mode(rng)) {
                case 0: c = kWhite; break;
                case 1: c = Color{4, 3, 3}; break;  // sum 10: the darkest open colour
                default:
                    c = Color{static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
                              static_cast<std::uint8_t>(byte(rng))};
                    if (is_obstacle(c)) c.r = 10;
            }
        }
    }
    std::vector<Light> lights(static_cast<std::size_t>(lights_n(rng)));
    std::uniform_int_distribution<int> lx(0, w - 1), ly(0, h - 1);
    for (Light& l : lights) {
        l.position = {lx(rng), ly(rng)};  // may land on a solid pixel: allowed
        l.color = {static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
                   static_cast<std::uint8_t>(byte(rng))};
        if (unit(rng) < 0.2) l.color = kWhite;
        l.strength = std::exp(log_strength(rng));
    }
    std::string name = "scene " + std::to_string(index) + " (" + std::to_string(w) + "x" + std::to_string(h) +
                       ", " + std::to_string(lights.size()) + " lights)";
    return {std::move(image), std::move(lights), std::move(name)};
}

// ---- What each path must have done, from RenderStats ------------------------------

// The pruned path accounts for every pair it considers (culled by radius, or lit or
// shadowed by the sweep, the few that the sweep leaves to the course walk among
// them), considers no more pairs than the image holds, and walks nothing else.
::testing::AssertionResult pruned_accounts(const RenderStats& st, const Image& scene, std::size_t lights) {
    const std::uint64_t all = static_cast<std::uint64_t>(scene.width()) * scene.height() * lights;
    const std::uint64_t decided = st.culled_by_radius + st.lit + st.shadowed;
    if (st.pairs_considered == decided && st.pairs_considered <= all && st.walks <= st.lit + st.shadowed &&
        st.adjacent == 0 && st.obstacle_pixels == 0) {
        return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure() << "pruned path: pairs " << st.pairs_considered << " (image: " << all
                                         << "), accounted " << decided << " (culled " << st.culled_by_radius
                                         << ", lit " << st.lit << ", shadowed " << st.shadowed << "), walks "
                                         << st.walks;
}

// The columns engine's pieces: one block per thread started, or every chunk of
// `chunk` columns once (ceil(width / chunk)), with min(max_threads, pieces) threads.
::testing::AssertionResult ran_pieces(const RenderStats& st, int width, int max_threads, int chunk) {
    const int pieces = chunk == 0 ? std::min(max_threads, width) : (width + chunk - 1) / chunk;
    const int threads = std::min(max_threads, pieces);
    if (st.column_pieces == pieces && st.threads == threads) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "columns engine, chunk " << chunk << ": expected " << pieces
                                         << " pieces on " << threads << " threads, got " << st.column_pieces << " on "
                                         << st.threads;
}

// Adds b's pair counters to a.
void add_pairs(RenderStats& a, const RenderStats& b) {
    a.culled_by_radius += b.culled_by_radius;
    a.lit += b.lit;
    a.shadowed += b.shadowed;
    a.walks += b.walks;
    a.sweep_cells += b.sweep_cells;
    a.sweep_runs += b.sweep_runs;
}

TEST(EngineAgreement, RandomScenesAllEnginesMatchTheModel) {
    std::mt19937 rng(20261212);
    constexpr int kScenes = 2500;
    int lit_pixels = 0;  // so that the test cannot pass on all-black images alone
    RenderStats pruned_total;  // so that the pruned runs are shown to take every shortcut somewhere
    for (int n = 0; n < kScenes; ++n) {
        const Scene s = random_scene(rng, n);
        SCOPED_TRACE(s.name);
        const Image expected = model::render(s.image, s.lights);
        for (const Color c : expected.pixels()) lit_pixels += c != kBlack;
        const int width = s.image.width();
        const auto check = [&](const RenderOptions& o, const std::string& what) {
            RenderStats st;
            const Image got = render(s.image, s.lights, o, &st);
            if (!testing::same_image(expected, got))
                return ::testing::AssertionFailure() << what << ": " << testing::same_image(expected, got).message();
            const auto path =
                o.prune ? pruned_accounts(st, s.image, s.lights.size()) : testing::walked_every_pair(st, s.image, s.lights);
            if (!path) return ::testing::AssertionFailure() << what << ": " << path.message();
            if (o.engine == Engine::columns) {
                const auto pieces = ran_pieces(st, width, o.max_threads, o.column_chunk);
                if (!pieces) return ::testing::AssertionFailure() << what << ": " << pieces.message();
            }
            if (o.prune) add_pairs(pruned_total, st);
            return ::testing::AssertionSuccess();
        };

        ASSERT_TRUE(check({.engine = Engine::sequential, .max_threads = 1, .prune = true}, "sequential, prune"));
        ASSERT_TRUE(check({.engine = Engine::sequential, .max_threads = 1, .prune = false}, "sequential, no prune"));
        // Thread counts 1, 2, 3, 7 and more than both the lights and the columns.
        // Every tenth scene runs them all; the others one each, in turn, so that
        // every count meets hundreds of scenes and the sweep stays quick (starting
        // threads, not rendering, is what costs time here). The columns engine
        // runs in blocks and, in turn, in chunks of 1, 2 and 5 columns.
        const int many = std::max(static_cast<int>(s.lights.size()), width) + 3;
        const int counts[] = {1, 2, 3, 7, many};
        const int chunk = std::array<int, 3>{1, 2, 5}[static_cast<std::size_t>(n % 3)];
        for (int c = 0; c < 5; ++c) {
            if (n % 10 != 0 && c != n % 5) continue;
            const int threads = counts[c];
            for (bool prune : {true, false}) {
                const std::string tail = std::to_string(threads) + " threads, prune " + std::to_string(prune);
                ASSERT_TRUE(
                    check({.engine = Engine::lights, .max_threads = threads, .prune = prune}, "lights, " + tail));
                ASSERT_TRUE(
                    check({.engine = Engine::columns, .max_threads = threads, .column_chunk = 0, .prune = prune},
                          "columns in blocks, " + tail));
                ASSERT_TRUE(
                    check({.engine = Engine::columns, .max_threads = threads, .column_chunk = chunk, .prune = prune},
                          "columns in chunks of " + std::to_string(chunk) + ", " + tail));
            }
        }
    }
    EXPECT_GT(lit_pixels, 10000);
    // The pruned path culled, swept (obstacles cut its windows), lit and shadowed.
    EXPECT_GT(pruned_total.culled_by_radius, 0u);
    EXPECT_GT(pruned_total.sweep_cells, 0u);
    EXPECT_GT(pruned_total.sweep_runs, 0u);
    EXPECT_GT(pruned_total.lit, 0u);
    EXPECT_GT(pruned_total.shadowed, 0u);
}

TEST(EngineAgreement, ManyLightsTakeSeveralSweepsOfTheBands) {
    // The light engine sweeps the bands once per group of 8 of a thread's lights:
    // with 17 to 40 lights one thread makes 3 to 5 sweeps, two threads 2 or 3 each.
    std::mt19937 rng(77);
    std::uniform_int_distribution<int> lights_n(17, 40), byte(0, 255);
    std::uniform_real_distribution<double> log_strength(std::log(0.5), std::log(2000.0));
    int lit_pixels = 0;
    for (int n = 0; n < 60; ++n) {
        Scene s = random_scene(rng, n);
        std::uniform_int_distribution<int> lx(0, s.image.width() - 1), ly(0, s.image.height() - 1);
        s.lights.resize(static_cast<std::size_t>(lights_n(rng)));
        for (Light& l : s.lights) {
            l.position = {lx(rng), ly(rng)};
            l.color = {static_cast<std::uint8_t>(byte(rng)), static_cast<std::uint8_t>(byte(rng)),
                       static_cast<std::uint8_t>(byte(rng))};
            l.strength = std::exp(log_strength(rng));
        }
        SCOPED_TRACE(s.name + ", made " + std::to_string(s.lights.size()) + " lights");
        const Image expected = model::render(s.image, s.lights);
        for (const Color c : expected.pixels()) lit_pixels += c != kBlack;
        for (const int threads : {1, 2, 3}) {
            ASSERT_TRUE(testing::same_image(
                expected, render(s.image, s.lights, {.engine = Engine::lights, .max_threads = threads})))
                << threads << " threads";
        }
    }
    EXPECT_GT(lit_pixels, 1000);
}

TEST(EngineAgreement, EntryPointsEqualRender) {
    std::mt19937 rng(7);
    for (int n = 0; n < 50; ++n) {
        const Scene s = random_scene(rng, n);
        SCOPED_TRACE(s.name);
        const Image expected = render(s.image, s.lights);
        EXPECT_TRUE(testing::same_image(expected, raycast_sequential(s.image, s.lights)));
        EXPECT_TRUE(testing::same_image(expected, raycast_parallel_lights(s.image, s.lights, 3)));
        EXPECT_TRUE(testing::same_image(expected, raycast_parallel_columns(s.image, s.lights, 3)));
    }
}

// ---- Small renders by hand ---------------------------------------------------------

TEST(HandRender, LightOnItsOwnPixelAndNeighbours) {
    // 3 x 1 white scene, red light (255, 0, 0), strength 1, at (0, 0).
    // (0,0): d^2 = 0, k = 1, contribution (255, 0, 0), shaded by white: (255, 0, 0).
    // (1,0): d^2 = 1, k = float(exp(-1)) = 0.36787945, 255 k = 93.8 -> 93;
    //        shade(93, 255) = 93: (93, 0, 0).
    // (2,0): d^2 = 4, k = float(exp(-4)) = 0.0183156, 255 k = 4.67 -> 4: (4, 0, 0).
    const Image scene(3, 1, kWhite);
    const std::vector<Light> lights{{Color{255, 0, 0}, 1.0, {0, 0}}};
    const Image expected(3, 1, std::vector<Color>{{255, 0, 0}, {93, 0, 0}, {4, 0, 0}});
    for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
        EXPECT_TRUE(testing::same_image(expected, render(scene, lights, {.engine = e, .max_threads = 2})))
            << engine_name(e);
    }
}

TEST(HandRender, LightOnAnObstacleIsBlackThereButLightsTheRest) {
    // 3 x 1: (0,0) solid with the light on it, the rest white. Rule 5: (0,0) black.
    // The light's own cell is never tested, so (1,0) and (2,0) get (93,..) and (4,..)
    // from a white light of strength 1 as above, per channel.
    Image scene(3, 1, kWhite);
    scene.at(0, 0) = kBlack;
    const std::vector<Light> lights{{kWhite, 1.0, {0, 0}}};
    const Image expected(3, 1, std::vector<Color>{kBlack, {93, 93, 93}, {4, 4, 4}});
    for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
        EXPECT_TRUE(testing::same_image(expected, render(scene, lights, {.engine = e, .max_threads = 3})))
            << engine_name(e);
    }
}

TEST(HandRender, WallTwoAwayShadowsAndSceneColourShades) {
    // 5 x 1: light (0,0), white, strength 1e5; (1,0) solid. Pixel (2,0) is next to
    // the wall: its walk enters (1,0), which is in (2,0)'s 3x3 block: lit.
    // Pixel (3,0): the walk enters (1,0) first, two away from (3,0), solid: shadow.
    // (0,0): k = 1, 255, shaded by scene (255, 128, 0) -> (255, 128, 0).
    // (2,0): d^2 = 4, exp(-4e-5) = 0.99996, 255 k = 254.99 -> 254 each channel;
    //        scene (100, 255, 255): floor(254 * 100 / 255) = 99, floor(254 * 255 / 255)
    //        = 254 (rule 4 equals floor(i s / 255): see color_test): (99, 254, 254).
    // (3,0), (4,0): shadow: 0 light -> (0, 0, 0).
    Image scene(5, 1, kWhite);
    scene.at(0, 0) = {255, 128, 0};
    scene.at(1, 0) = kBlack;
    scene.at(2, 0) = {100, 255, 255};
    const std::vector<Light> lights{{kWhite, 1e5, {0, 0}}};
    const Image expected(5, 1, std::vector<Color>{{255, 128, 0}, kBlack, {99, 254, 254}, kBlack, kBlack});
    for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
        for (bool prune : {true, false}) {
            RenderStats st;
            EXPECT_TRUE(testing::same_image(
                expected, render(scene, lights, {.engine = e, .max_threads = 2, .prune = prune}, &st)))
                << engine_name(e) << " prune " << prune;
            if (!prune) EXPECT_TRUE(testing::walked_every_pair(st, scene, lights)) << engine_name(e);
        }
    }
}

TEST(HandRender, TwoLightsSaturate) {
    // 1 x 1 white, two lights on it: (200, 10, 0) and (100, 20, 255), k = 1 each:
    // sum (255, 30, 255), shaded by white: (255, 30, 255).
    const Image scene(1, 1, kWhite);
    const std::vector<Light> lights{{Color{200, 10, 0}, 1.0, {0, 0}}, {Color{100, 20, 255}, 1.0, {0, 0}}};
    for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
        EXPECT_EQ(render(scene, lights, {.engine = e, .max_threads = 2}).at(0, 0), (Color{255, 30, 255}))
            << engine_name(e);
    }
}

// ---- Arguments ------------------------------------------------------------------

TEST(RenderArguments, ThreadCountBelowOneThrowsNamingTheValue) {
    const Image scene(4, 4, kWhite);
    const std::vector<Light> lights{{kWhite, 10.0, {1, 1}}};
    for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
        for (int bad : {0, -1, -37}) {
            try {
                render(scene, lights, {.engine = e, .max_threads = bad});
                ADD_FAILURE() << engine_name(e) << " accepted max_threads " << bad;
            } catch (const std::invalid_argument& ex) {
                EXPECT_NE(std::string(ex.what()).find(std::to_string(bad)), std::string::npos) << ex.what();
                EXPECT_NE(std::string(ex.what()).find("max_threads"), std::string::npos) << ex.what();
            }
        }
    }
    EXPECT_THROW(raycast_parallel_lights(scene, lights, 0), std::invalid_argument);
    EXPECT_THROW(raycast_parallel_columns(scene, lights, -2), std::invalid_argument);
}

TEST(RenderArguments, EmptyImageThrows) {
    const std::vector<Light> none;
    for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
        EXPECT_THROW(render(Image(), none, {.engine = e, .max_threads = 2}), std::invalid_argument) << engine_name(e);
        EXPECT_THROW(render(Image(0, 5), none, {.engine = e, .max_threads = 2}), std::invalid_argument)
            << engine_name(e);
        EXPECT_THROW(render(Image(5, 0), none, {.engine = e, .max_threads = 2}), std::invalid_argument)
            << engine_name(e);
    }
}

TEST(RenderArguments, ZeroLightsGiveAllBlack) {
    Image scene(7, 3, kWhite);
    scene.at(2, 1) = {10, 200, 30};
    const Image black(7, 3, kBlack);
    for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
        for (int threads : {1, 4, 20}) {
            EXPECT_TRUE(testing::same_image(black, render(scene, {}, {.engine = e, .max_threads = threads})))
                << engine_name(e) << ", " << threads << " threads";
        }
    }
}

TEST(RenderArguments, StatsCountThreads) {
    // The lights engine starts min(max_threads, lights), the columns engine
    // min(max_threads, width), the sequential engine none.
    const Image scene(5, 2, kWhite);
    const std::vector<Light> lights{{kWhite, 10.0, {1, 1}}, {kWhite, 10.0, {3, 0}}};
    RenderStats stats;
    render(scene, lights, {.engine = Engine::lights, .max_threads = 8}, &stats);
    EXPECT_EQ(stats.threads, 2);
    render(scene, lights, {.engine = Engine::columns, .max_threads = 8}, &stats);
    EXPECT_EQ(stats.threads, 5);
    render(scene, lights, {.engine = Engine::columns, .max_threads = 3}, &stats);
    EXPECT_EQ(stats.threads, 3);
    render(scene, lights, {.engine = Engine::sequential, .max_threads = 8}, &stats);
    EXPECT_EQ(stats.threads, 0);
}

// A sanitizer's allocator, which holds freed blocks back from reuse.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RAYCASTER_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RAYCASTER_TEST_SANITIZED 1
#endif
#endif

// Minor page faults of this process so far.
long page_faults() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_minflt;
}

TEST(RenderMemory, RenderingAgainOnTwoThreadsFaultsInNoNewPages) {
    // A worker frees its lights' masks and tables at the end of every render; glibc
    // gives a thread's free memory back to the kernel once more than 128 KiB of it
    // lies at the top of its heap, and the next render would take each of those
    // pages again as a fault (about 11 us apiece on a VM: two threads were no
    // faster than one). The library keeps such blocks (zeroed_array.hpp). Two
    // scenes with walls, 8 lights of 1e5 on 2 threads (300 x 300: each light of its
    // own strength, so steps of its own). Before, the median render faulted 53
    // pages (400 x 400, the light engine), 25 (400 x 400, columns) and 11 (300 x 300,
    // either engine). After 10 renders to warm up, the median of 15 more may fault
    // 2 pages at most (one render may take more: a stack growing, or, under load, a
    // block that the other thread holds when the column engine's threads trade
    // lights).
#ifdef RAYCASTER_TEST_SANITIZED
    GTEST_SKIP() << "a sanitizer's allocator holds freed blocks back from reuse: every render takes new pages";
#else
    for (const int size : {400, 300}) {
        Image scene(size, size, Color{.r = 180, .g = 190, .b = 200});
        for (int i = 0; i < size; ++i) {
            if (i % 50 < 30) {
                scene.at(100, i) = kBlack;
                scene.at(i, 200) = kBlack;
            }
        }
        std::vector<Light> lights;
        for (int k = 0; k < 8; ++k) {
            const int step = size / 9;
            lights.push_back({.color = kWhite,
                              .strength = size == 400 ? 1e5 : 1e5 + k,
                              .position = {.x = 25 + step * k, .y = 15 + step * k}});
        }
        for (const Engine engine : {Engine::lights, Engine::columns}) {
            const RenderOptions options{.engine = engine, .max_threads = 2};
            for (int warm = 0; warm < 10; ++warm) render(scene, lights, options);
            std::vector<long> faults;
            for (int again = 0; again < 15; ++again) {
                const long before = page_faults();
                render(scene, lights, options);
                faults.push_back(page_faults() - before);
            }
            std::sort(faults.begin(), faults.end());
            EXPECT_LE(faults[faults.size() / 2], 2) << size << " x " << size << ", " << engine_name(engine);
        }
    }
#endif
}

}  // namespace
}  // namespace raycaster
