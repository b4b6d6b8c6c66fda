// Properties of the accuracy modes over thousands of random scenes (fixed seeds):
// mirror and transpose symmetry, reciprocity, monotonicity, agreement of every
// engine and thread count, pruning that changes nothing, and the structure that
// simulates only what a scene calls for.
#include <gtest/gtest.h>

#include <cstdlib>

#include "engines/engines.hpp"
#include "hard_support.hpp"
#include "kernel.hpp"
#include "raycaster/render.hpp"
#include "test_support.hpp"
#include "visibility/exact.hpp"

namespace raycaster {
namespace {

RenderOptions mode(Visibility v, Shading s, int n = 1) {
    RenderOptions o;
    o.visibility = v, o.shading = s, o.samples = n;
    return o;
}

// Modes whose rule is symmetric by construction (no area lights: their sample
// pattern is fixed in the image's orientation).
std::vector<RenderOptions> symmetric_modes() {
    return {mode(Visibility::exact, Shading::course), mode(Visibility::exact, Shading::precise),
            mode(Visibility::exact, Shading::precise, 2)};
}

TEST(Symmetry, MirrorAndTransposeCommuteWithRendering) {
    hard::Rng rng(11);
    const int scenes = hard::scaled(1000);
    for (int s = 0; s < scenes; ++s) {
        const int w = rng.between(1, 13), h = rng.between(1, 13);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 50));
        const std::vector<Light> lights = hard::random_lights(rng, scene, rng.between(1, 3));
        for (const RenderOptions& o : symmetric_modes()) {
            if (o.samples > 1 && s % 10 != 0) continue;  // samples: every tenth scene
            const Image out = render(scene, lights, o);
            ASSERT_TRUE(
                testing::same_image(hard::mirrored(out), render(hard::mirrored(scene), hard::mirrored(lights, w), o)))
                << "mirror, scene " << s << ", " << visibility_name(o.visibility) << "/" << shading_name(o.shading)
                << "/" << o.samples;
            ASSERT_TRUE(testing::same_image(hard::transposed(out),
                                            render(hard::transposed(scene), hard::transposed(lights), o)))
                << "transpose, scene " << s << ", " << visibility_name(o.visibility) << "/" << shading_name(o.shading)
                << "/" << o.samples;
        }
    }
}

TEST(Reciprocity, ExactVisibilityIsReciprocalBetweenOpenPixels) {
    hard::Rng rng(12);
    const int scenes = hard::scaled(2000);
    for (int s = 0; s < scenes; ++s) {
        const int w = rng.between(1, 20), h = rng.between(1, 20);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 50));
        const detail::ObstacleMap map(scene);
        for (int i = 0; i < 30; ++i) {
            const PixelLocation a{rng.between(0, w - 1), rng.between(0, h - 1)};
            const PixelLocation b{rng.between(0, w - 1), rng.between(0, h - 1)};
            if (map.solid(a.x, a.y) || map.solid(b.x, b.y)) continue;
            detail::VisibilityCounts c;
            ASSERT_EQ(detail::exact_visible(map, a, b, c), detail::exact_visible(map, b, a, c))
                << "scene " << s << ": (" << a.x << "," << a.y << ") <-> (" << b.x << "," << b.y << ")";
        }
    }
}

bool no_brighter(const Image& before, const Image& after) {
    for (std::size_t i = 0; i < before.pixels().size(); ++i) {
        const Color a = before.pixels()[i], b = after.pixels()[i];
        if (b.r > a.r || b.g > a.g || b.b > a.b) return false;
    }
    return true;
}

TEST(Monotonicity, AnObstacleNeverBrightensALightNeverDarkens) {
    hard::Rng rng(13);
    const int scenes = hard::scaled(1000);
    const std::vector<RenderOptions> modes = {mode(Visibility::exact, Shading::course),
                                              mode(Visibility::exact, Shading::precise),
                                              mode(Visibility::exact, Shading::precise, 2)};
    for (int s = 0; s < scenes; ++s) {
        const int w = rng.between(2, 14), h = rng.between(2, 14);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 40));
        std::vector<Light> lights = hard::random_lights(rng, scene, rng.between(1, 3));
        if (s % 4 == 0) lights[0].radius = 0.5 * rng.between(1, 4);  // area lights too
        Image blocked = scene;
        blocked.at(rng.between(0, w - 1), rng.between(0, h - 1)) = kBlack;
        std::vector<Light> more = lights;
        more.push_back(hard::light_at(rng.between(0, w - 1), rng.between(0, h - 1), hard::palette(s), 50));
        for (const RenderOptions& o : modes) {
            if (o.samples > 1 && s % 5 != 0) continue;
            const Image base = render(scene, lights, o);
            ASSERT_TRUE(no_brighter(base, render(blocked, lights, o))) << "obstacle added, scene " << s;
            ASSERT_TRUE(no_brighter(render(scene, more, o), base)) << "light added, scene " << s;
        }
    }
}

// Every engine, several thread counts, with and without pruning: the same bits.
TEST(Engines, AllAgreeInEveryMode) {
    hard::Rng rng(14);
    const int scenes = hard::scaled(60);
    const std::vector<RenderOptions> modes = {
        mode(Visibility::course, Shading::precise),  mode(Visibility::exact, Shading::course),
        mode(Visibility::exact, Shading::precise),   mode(Visibility::exact, Shading::course, 3),
        mode(Visibility::exact, Shading::precise, 4)};
    for (int s = 0; s < scenes; ++s) {
        const int w = rng.between(1, 30), h = rng.between(1, 30);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 40));
        std::vector<Light> lights = hard::random_lights(rng, scene, rng.between(1, 6));
        lights[0].radius = 0.25 * rng.between(0, 12);
        for (RenderOptions o : modes) {
            const Image want = render(scene, lights, o);
            for (Engine e : {Engine::sequential, Engine::lights, Engine::columns}) {
                for (int threads : {1, 2, 3, 7}) {
                    for (bool prune : {true, false}) {
                        o.engine = e, o.max_threads = threads, o.prune = prune;
                        ASSERT_TRUE(testing::same_image(want, render(scene, lights, o)))
                            << "scene " << s << ", " << visibility_name(o.visibility) << "/" << shading_name(o.shading)
                            << "/" << o.samples << ", " << engine_name(e) << " x" << threads << ", prune " << prune;
                    }
                    if (e == Engine::columns) {  // round-robin chunks of 2 columns
                        o.column_chunk = 2;
                        ASSERT_TRUE(testing::same_image(want, render(scene, lights, o)))
                            << "column chunks, scene " << s;
                        o.column_chunk = 0;
                    }
                }
            }
        }
    }
}

// Simulate only what the scene calls for, observed through RenderStats: without
// obstacles no visibility code runs (no traversal, no step, no shortcut test);
// with samples 1 and radius 0 at most one traversal per pair; sampling only when
// asked for.
TEST(Structure, NoVisibilityWorkWithoutObstaclesNoSamplingWithoutSamples) {
    const Image open(20, 15, kWhite);
    const std::vector<Light> lights = {hard::light_at(3, 4, kWhite, 80), hard::light_at(15, 9, {10, 200, 30}, 40, 2.0)};
    for (const RenderOptions& o :
         {mode(Visibility::exact, Shading::precise), mode(Visibility::exact, Shading::course),
          mode(Visibility::course, Shading::precise), mode(Visibility::exact, Shading::precise, 4)}) {
        RenderStats st;
        render(open, lights, o, &st);
        EXPECT_EQ(st.walks, 0u) << visibility_name(o.visibility) << " " << o.samples;
        EXPECT_EQ(st.steps, 0u);
        EXPECT_EQ(st.clear_boxes, 0u) << "not even the obstacle-free-box test";
        EXPECT_GT(st.pairs_considered, 0u);
    }
    Image walled = open;
    for (int y = 0; y < 15; ++y) walled.at(10, y) = kBlack;
    const std::vector<Light> point = {hard::light_at(3, 4, kWhite, 80)};
    RenderStats one, sampled;
    render(walled, point, mode(Visibility::exact, Shading::precise), &one);
    EXPECT_EQ(one.walks, 0u) << "the sweep decides every pair without a traversal";
    EXPECT_GT(one.sweep_cells, 0u) << "the wall cut the sweep's windows";
    EXPECT_GT(one.shadowed, 0u);
    render(walled, point, mode(Visibility::exact, Shading::precise, 3), &sampled);
    EXPECT_GT(sampled.walks, 9 * (sampled.pairs_considered - sampled.clear_boxes) / 2)
        << "9 samples per pair not cleared by the box test";
}

// Unsampled modes read obstacles only within the lights' reach: render() builds
// the map there alone (cells farther out read as open), and its images equal the
// kernel's with the whole map, on scenes larger than the faint lights' reach with
// obstacles everywhere.
TEST(Structure, UnsampledModesReadObstaclesOnlyWithinTheLightsReach) {
    RenderOptions analytic = mode(Visibility::exact, Shading::precise);
    analytic.coverage = Coverage::analytic;
    const std::vector<RenderOptions> modes = {mode(Visibility::course, Shading::course),
                                              mode(Visibility::exact, Shading::course),
                                              mode(Visibility::course, Shading::precise),
                                              mode(Visibility::exact, Shading::precise), analytic};
    hard::Rng rng(31);
    for (int s = 0; s < hard::scaled(300); ++s) {
        const int w = rng.between(20, 90), h = rng.between(20, 90);
        const Image scene = hard::random_scene(rng, w, h, rng.between(5, 45));
        std::vector<Light> lights;
        for (int i = 0; i < rng.between(1, 4); ++i) {
            lights.push_back(hard::light_at(rng.between(0, w - 1), rng.between(0, h - 1), hard::palette(i),
                                            static_cast<double>(rng.between(1, 30))));
        }
        const detail::ObstacleMap whole(scene);
        std::vector<detail::PreparedLight> prepared;
        for (const Light& l : lights) prepared.push_back(detail::prepare_light(l, whole.bounds()));
        for (const RenderOptions& o : modes) {
            const detail::LightKernel kernel(scene, whole, prepared, o);
            const detail::RenderJob job{.kernel = kernel, .image = whole.bounds(), .lights = prepared};
            RenderStats stats;
            ASSERT_TRUE(testing::same_image(detail::run_sequential(job, stats), render(scene, lights, o)))
                << "scene " << s << ", " << visibility_name(o.visibility) << "/" << shading_name(o.shading) << "/"
                << coverage_name(o.coverage);
        }
    }
}

TEST(Structure, AReachWithNoObstacleNearIsLitWholeWithoutASweep) {
    // One faint light: its reach (prepare_light's box) grown by one pixel is what
    // the kernel checks. An obstacle just outside that leaves the light unswept and
    // every pixel of its reach counted as a clear-box pair; one just inside brings
    // the sweep back. Both match the unpruned reference under either model.
    const Image open(70, 60, Color{.r = 200, .g = 180, .b = 160});
    const Light light = hard::light_at(30, 25, kWhite, 20);
    const detail::PreparedLight prepared =
        detail::prepare_light(light, detail::Box{.x0 = 0, .y0 = 0, .x1 = 70, .y1 = 60});
    const detail::Box reach = prepared.reach;
    ASSERT_LT(reach.x1 + 1, 70) << "the test needs room beside the reach";
    std::uint64_t within = 0;  // the pixels within max_d2 of the light: all lit, none solid
    for (int y = 0; y < 60; ++y)
        for (int x = 0; x < 70; ++x) within += (x - 30) * (x - 30) + (y - 25) * (y - 25) <= prepared.max_d2 ? 1 : 0;
    for (const Visibility v : {Visibility::course, Visibility::exact}) {
        for (const int gap : {1, 0}) {  // the obstacle's column: reach.x1 + gap (gap 1: outside the grown box)
            Image scene = open;
            scene.at(reach.x1 + gap, 25) = kBlack;
            RenderStats st;
            RenderOptions o = mode(v, Shading::course);
            const Image pruned = render(scene, {light}, o, &st);
            o.prune = false;
            EXPECT_EQ(pruned, render(scene, {light}, o)) << visibility_name(v) << ", gap " << gap;
            if (gap == 1) {
                EXPECT_EQ(st.sweep_steps, 0u) << visibility_name(v);
                EXPECT_EQ(st.lit, within) << visibility_name(v);
                EXPECT_EQ(st.clear_boxes, within) << visibility_name(v);
            } else {
                EXPECT_GT(st.sweep_steps, 0u) << visibility_name(v);
                EXPECT_EQ(st.clear_boxes, 0u) << visibility_name(v);
            }
        }
    }
}

// Renders `lights` under course shading and visibility `v`, pruned into `st` and
// unpruned, and asserts the two images equal.
void pruned_equals_unpruned(const Image& scene, const std::vector<Light>& lights, Visibility v, int trial,
                            RenderStats& st) {
    RenderOptions o = mode(v, Shading::course);
    const Image pruned = render(scene, lights, o, &st);
    o.prune = false;
    ASSERT_EQ(pruned, render(scene, lights, o)) << "trial " << trial << ", " << visibility_name(v);
}

TEST(Pruning, ClearReachesMatchTheReferenceOnRandomScenes) {
    // Sparse obstacles and faint lights, so that many reaches are clear and many
    // are not: every render equals the unpruned one, and both kinds occur (5000
    // trials were run once by hand, all equal).
    hard::Rng rng(20261217);
    std::uint64_t clear = 0, swept = 0;
    for (int trial = 0; trial < 1000; ++trial) {
        const int w = rng.between(8, 60), h = rng.between(8, 60);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 2));
        std::vector<Light> lights;
        for (int i = 0; i < 3; ++i) {
            lights.push_back(hard::light_at(rng.between(0, w - 1), rng.between(0, h - 1), hard::palette(i),
                                            static_cast<double>(rng.between(2, 60))));
        }
        for (const Visibility v : {Visibility::course, Visibility::exact}) {
            RenderStats st;
            pruned_equals_unpruned(scene, lights, v, trial, st);
            if (HasFatalFailure()) return;
            clear += st.clear_boxes;
            swept += st.sweep_steps;
        }
    }
    EXPECT_GT(clear, 0u);
    EXPECT_GT(swept, 0u);
}

TEST(Pruning, WalledInLightsMatchTheReference) {
    // Bright lights inside square walls (rings of 2 to 20 pixels' radius, some
    // with gaps) in random scenes: the sweep leaves each light's lit pixels far
    // inside its reach, so rule 2 is set up only out to the farthest pixel it lit
    // (kernel.cpp), and a bound short by even one pixel would leave that pixel
    // black. Every render equals the unpruned one.
    hard::Rng rng(20261218);
    std::uint64_t lit = 0, shadowed = 0;
    for (int trial = 0; trial < 150; ++trial) {
        const int w = rng.between(30, 70), h = rng.between(30, 70);
        Image scene = hard::random_scene(rng, w, h, rng.between(0, 3));
        std::vector<Light> lights;
        for (int i = 0; i < 2; ++i) {
            const int x = rng.between(0, w - 1), y = rng.between(0, h - 1), r = rng.between(2, 20);
            const bool gaps = rng.chance(25);
            for (int d = -r; d <= r; ++d) {
                for (const auto [px, py] : {std::pair{x + d, y - r}, std::pair{x + d, y + r}, std::pair{x - r, y + d},
                                            std::pair{x + r, y + d}}) {
                    if (px < 0 || py < 0 || px >= w || py >= h || (gaps && rng.chance(3))) continue;
                    scene.at(px, py) = kBlack;
                }
            }
            const Color c{.r = static_cast<std::uint8_t>(rng.between(0, 255)),
                          .g = static_cast<std::uint8_t>(rng.between(0, 255)),
                          .b = static_cast<std::uint8_t>(rng.between(0, 255))};
            const double strength = rng.chance(50) ? 1e5 : static_cast<double>(rng.between(50, 5000));
            lights.push_back(hard::light_at(x, y, c, strength));
        }
        for (const Light& l : lights) scene.at(l.position.x, l.position.y) = kWhite;
        for (const Visibility v : {Visibility::course, Visibility::exact}) {
            RenderStats st;
            pruned_equals_unpruned(scene, lights, v, trial, st);
            if (HasFatalFailure()) return;
            lit += st.lit;
            shadowed += st.shadowed;
        }
    }
    EXPECT_GT(shadowed, 2 * lit) << "the walls keep most of each reach dark";
}

}  // namespace
}  // namespace raycaster
