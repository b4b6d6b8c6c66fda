// The study's scenes and light layout, the array-sum lab and the peers'
// helpers. Expected values are worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "apps/scene_generator.hpp"
#include "apps/timing_peers.hpp"
#include "apps/timing_sum.hpp"
#include "raycaster/render.hpp"

namespace raycaster::apps {
namespace {

TEST(Layout, EightLightsInTwoColumnsOfFourRows) {
    // 400 x 400, 8 lights: x = 400/4 = 100 and 3*400/4 = 300; 4 rows at
    // y = (i+1)*400/5 = 80, 160, 240, 320.
    const std::vector<PixelLocation> at = assignment_positions(400, 400, 8);
    const std::vector<PixelLocation> expected = {{100, 80},  {300, 80},  {100, 160}, {300, 160},
                                                 {100, 240}, {300, 240}, {100, 320}, {300, 320}};
    EXPECT_EQ(at, expected);
}

TEST(Layout, OddCountsPutOneInTheMiddle) {
    // 400 x 300, 3 lights: one row at y = 300/2 = 150, then the middle (200, 150).
    EXPECT_EQ(assignment_positions(400, 300, 3), (std::vector<PixelLocation>{{100, 150}, {300, 150}, {200, 150}}));
    EXPECT_EQ(assignment_positions(16, 16, 1), (std::vector<PixelLocation>{{8, 8}}));
    EXPECT_TRUE(assignment_positions(16, 16, 0).empty());
    EXPECT_THROW(assignment_positions(16, 16, -1), std::invalid_argument);
}

TEST(Layout, ClusterSitsInTheLeftQuarter) {
    // 64 x 64: the grid starts at (64/8, 64/2) = (8, 32), 3-pixel pitch, 4 per row.
    const std::vector<PixelLocation> expected = {{8, 32}, {11, 32}, {14, 32}, {17, 32},
                                                 {8, 35}, {11, 35}, {14, 35}, {17, 35}};
    EXPECT_EQ(cluster_positions(64, 64, 8), expected);
    EXPECT_EQ(cluster_positions(4, 2, 2), (std::vector<PixelLocation>{{0, 1}, {3, 1}}));  // clamped to x <= 3
    EXPECT_EQ(cluster_lights(64, 64, 8, 7.0).size(), 8u);
}

TEST(Layout, LightsCarryTheStrengthAndDistinctNeighbourColours) {
    const std::vector<Light> lights = assignment_lights(64, 32, 9, 42.0);
    ASSERT_EQ(lights.size(), 9u);
    for (std::size_t i = 0; i < lights.size(); ++i) {
        EXPECT_EQ(lights[i].strength, 42.0);
        if (i > 0) {
            EXPECT_NE(lights[i].color, lights[i - 1].color) << "light " << i;
        }
    }
    EXPECT_EQ(lights[8].position, (PixelLocation{32, 16}));
    EXPECT_THROW(assignment_lights(64, 32, 2, 0.0), std::invalid_argument);
}

TEST(Generator, SameSeedSameScene) {
    const SceneSpec spec{96, 64, 0.2, 5};
    const Image a = generate_scene(spec, {});
    const Image b = generate_scene(spec, {});
    EXPECT_EQ(a, b);
    SceneSpec other = spec;
    other.seed = 6;
    EXPECT_NE(generate_scene(other, {}), a);
}

TEST(Generator, ReachesTheDensityWithinOneBlob) {
    // Blobs have radius <= max(1, 128/24) = 5, so one covers at most the 11 x 11
    // box around its centre: the overshoot is below 121 pixels.
    for (const double density : {0.05, 0.1, 0.3, 0.6}) {
        const Image scene = generate_scene({128, 128, density, 3}, {});
        const double fraction = obstacle_fraction(scene);
        EXPECT_GE(fraction, density) << density;
        EXPECT_LT(fraction, density + 121.0 / (128.0 * 128.0)) << density;
    }
    EXPECT_EQ(obstacle_fraction(generate_scene({32, 16, 0.0, 1}, {})), 0.0);
}

TEST(Generator, KeepsLightsAndTheirNeighboursOpen) {
    const std::vector<PixelLocation> at = assignment_positions(64, 64, 8);
    const Image scene = generate_scene({64, 64, 0.5, 9}, at);
    for (const PixelLocation p : at) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                EXPECT_FALSE(is_obstacle(scene.at(p.x + dx, p.y + dy))) << p.x + dx << "," << p.y + dy;
            }
        }
    }
}

TEST(Generator, RefusesBadSpecs) {
    EXPECT_THROW(generate_scene({0, 5, 0.1, 1}, {}), std::invalid_argument);
    EXPECT_THROW(generate_scene({5, 5, 1.0, 1}, {}), std::invalid_argument);
    EXPECT_THROW(generate_scene({5, 5, -0.1, 1}, {}), std::invalid_argument);
    // Every pixel of a 3x3 scene is protected by its centre light: 50% cannot be reached.
    EXPECT_THROW(generate_scene({3, 3, 0.5, 1}, {{1, 1}}), std::runtime_error);
}

TEST(SumLab, ClosedFormByHand) {
    EXPECT_EQ(expected_sum(1), 0u);          // {0}
    EXPECT_EQ(expected_sum(4), 6u);          // 0 + 1 + 2 + 3
    EXPECT_EQ(expected_sum(1000), 499500u);  // 999 * 1000 / 2
    EXPECT_EQ(expected_sum(1003), 499503u);  // one cycle, then 0 + 1 + 2
    EXPECT_EQ(expected_sum(2000), 999000u);
}

TEST(SumLab, EveryThreadCountGivesTheSameSum) {
    const std::vector<std::uint32_t> values = make_sum_array(2503);
    // Two full cycles (999000) and 0 + ... + 502 = 502 * 503 / 2 = 126253.
    const std::uint64_t expected = 999000u + 126253u;
    EXPECT_EQ(sum_sequential(values), expected);
    for (const int threads : {1, 2, 3, 4, 10, 100, 1000, 3000}) {  // 3000 > elements: empty chunks
        EXPECT_EQ(sum_parallel(values, threads), expected) << threads << " threads";
    }
    EXPECT_EQ(sum_parallel(std::vector<std::uint32_t>{}, 4), 0u);
    EXPECT_THROW(sum_parallel(values, 0), std::invalid_argument);
}

TEST(Peers, DifferingFraction) {
    Image a(2, 2, Color{10, 20, 30});
    Image b = a;
    EXPECT_EQ(differing_fraction(a, b), 0.0);
    b.at(1, 0) = Color{10, 20, 31};
    EXPECT_EQ(differing_fraction(a, b), 0.25);  // one of four pixels
    EXPECT_THROW(differing_fraction(a, Image(2, 3)), std::invalid_argument);
}

TEST(Peers, LibtcodMatchesTheCourseWhereNothingCastsAShadow) {
    if (!libtcod_peer_built()) GTEST_SKIP() << "built without libtcod-dev";
    // No obstacles: every pixel sees every light in both models, so the colour
    // arithmetic alone decides, and it is the same.
    const Image scene = generate_scene({40, 30, 0.0, 1}, {});
    const std::vector<Light> lights = assignment_lights(40, 30, 3, 300.0);
    EXPECT_EQ(render_libtcod(scene, lights), render(scene, lights));
}

TEST(Peers, LibtcodShadowsBehindAFullWall) {
    if (!libtcod_peer_built()) GTEST_SKIP() << "built without libtcod-dev";
    // A 20 x 10 white room cut by a full-height wall at x = 10; a white light at
    // (3, 5), strength 1e4. Its own pixel gets 255 * exp(0) = 255, shaded with the
    // white floor: 255 * (255/255 * 255/255) = 255. Right of the wall nothing
    // arrives: black.
    Image scene(20, 10, kWhite);
    for (int y = 0; y < 10; ++y) scene.at(10, y) = kBlack;
    Light light;
    light.strength = 1e4;
    light.position = {3, 5};
    const Image out = render_libtcod(scene, {light});
    EXPECT_EQ(out.at(3, 5), kWhite);
    for (int y = 0; y < 10; ++y) {
        for (int x = 10; x < 20; ++x) EXPECT_EQ(out.at(x, y), kBlack) << x << "," << y;
    }
    EXPECT_THROW(render_libtcod(scene, {Light{kWhite, 1.0, {25, 5}}}), std::invalid_argument);
}

}  // namespace
}  // namespace raycaster::apps
