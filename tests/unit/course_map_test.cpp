// The course shadow map (src/visibility/course_map.*) may answer "lit" or
// "shadowed" only where the course's float walk agrees. These tests compare every
// decided verdict with the walk itself (raycaster::course_visible, the rule-8
// reference) over more than a million random pairs, long and shallow ones included,
// and over rays aimed exactly through lattice corners beside obstacles.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "kernel.hpp"
#include "raycaster/walk.hpp"
#include "visibility/course_map.hpp"

namespace raycaster::detail {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr int kScale = 20;  // sanitizers run the same checks on fewer pairs
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr int kScale = 20;
#else
constexpr int kScale = 1;
#endif
#else
constexpr int kScale = 1;
#endif

Image random_scene(std::mt19937& rng, int w, int h, double density) {
    Image img(w, h, Color{200, 180, 160});
    std::bernoulli_distribution solid(density);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            if (solid(rng)) img.at(x, y) = kBlack;
    return img;
}

struct Tally {
    std::uint64_t decided = 0, unknown = 0, pairs = 0;
};

// Checks `pairs` random receivers against the walk from `light`.
void check_light(const Image& scene, PixelLocation light, int pairs, std::mt19937& rng, Tally& tally) {
    const ObstacleMap obstacles(scene);
    const CourseShadowMap map(obstacles, light, obstacles.bounds());
    std::uniform_int_distribution<int> px(0, scene.width() - 1), py(0, scene.height() - 1);
    const auto solid = [&](int x, int y) { return obstacles.solid(x, y); };
    for (int i = 0; i < pairs; ++i) {
        const PixelLocation p{px(rng), py(rng)};
        if (p.adjacent_to(light)) continue;
        ++tally.pairs;
        const Verdict v = map.decide(p);
        if (v == Verdict::unknown) {
            ++tally.unknown;
            continue;
        }
        ++tally.decided;
        const bool walk = course_visible(light, p, solid);
        ASSERT_EQ(v == Verdict::lit, walk) << "light (" << light.x << ", " << light.y << ") pixel (" << p.x << ", "
                                           << p.y << ") in a " << scene.width() << "x" << scene.height()
                                           << " scene: map says " << (v == Verdict::lit ? "lit" : "shadowed");
    }
}

TEST(CourseShadowMap, AgreesWithTheWalkOnRandomScenes) {
    std::mt19937 rng(20261212);
    Tally tally;
    std::uniform_real_distribution<double> density(0.0, 0.5);
    std::uniform_int_distribution<int> size(3, 90);
    for (int scene_index = 0; scene_index < 2000 / kScale; ++scene_index) {
        const Image scene = random_scene(rng, size(rng), size(rng), density(rng));
        std::uniform_int_distribution<int> lx(0, scene.width() - 1), ly(0, scene.height() - 1);
        for (int l = 0; l < 2; ++l) check_light(scene, {lx(rng), ly(rng)}, 250, rng, tally);
    }
    EXPECT_GT(tally.pairs, 900000u / kScale);
    EXPECT_GT(tally.decided, tally.pairs / 2) << "the map should decide most pairs";
    std::cout << tally.pairs << " pairs, " << tally.unknown << " left to the walk\n";
}

TEST(CourseShadowMap, AgreesOnLongShallowWalks) {
    // Walks of up to ~12,000 steps at slopes down to 1 : 12,000, where the float
    // walk's nudges accumulate the most.
    std::mt19937 rng(7);
    Tally tally;
    for (int scene_index = 0; scene_index < 6; ++scene_index) {
        const Image scene = random_scene(rng, 12000, 24, 0.002 * (scene_index + 1));
        for (int l = 0; l < 4; ++l) {
            const PixelLocation light{l % 2 == 0 ? 0 : 11999, static_cast<int>(rng() % 24)};
            check_light(scene, light, 20000 / kScale, rng, tally);
        }
    }
    EXPECT_GT(tally.decided, 0u);
    std::cout << tally.pairs << " long pairs, " << tally.unknown << " left to the walk\n";
}

TEST(CourseShadowMap, AgreesOnRaysThroughLatticeCorners) {
    // Receivers at (L + k * (a, b)) put lattice corners exactly on the segment; an
    // obstacle beside each such corner is where the float walk may test a side cell.
    std::mt19937 rng(99);
    Tally tally;
    for (int trial = 0; trial < 3000 / kScale; ++trial) {
        const int w = 40, h = 40;
        Image scene(w, h, Color{90, 200, 120});
        const PixelLocation light{static_cast<int>(rng() % w), static_cast<int>(rng() % h)};
        const int a = static_cast<int>(rng() % 5) - 2, b = static_cast<int>(rng() % 5) - 2;
        if (a == 0 && b == 0) continue;
        // Obstacles beside the corners along the ray, each with probability 1/2.
        for (int k = 1; k < 40; ++k) {
            for (int ox = -1; ox <= 0; ++ox) {
                for (int oy = -1; oy <= 0; ++oy) {
                    const int x = light.x + k * a + ox + (a < 0 ? 1 : 0), y = light.y + k * b + oy + (b < 0 ? 1 : 0);
                    if (scene.contains(x, y) && rng() % 2 == 0) scene.at(x, y) = kBlack;
                }
            }
        }
        const ObstacleMap obstacles(scene);
        const CourseShadowMap map(obstacles, light, obstacles.bounds());
        const auto solid = [&](int x, int y) { return obstacles.solid(x, y); };
        for (int k = 2; k < 40; ++k) {
            const PixelLocation p{light.x + k * a, light.y + k * b};
            if (!scene.contains(p.x, p.y) || p.adjacent_to(light)) continue;
            ++tally.pairs;
            const Verdict v = map.decide(p);
            if (v == Verdict::unknown) {
                ++tally.unknown;
                continue;
            }
            ++tally.decided;
            ASSERT_EQ(v == Verdict::lit, course_visible(light, p, solid))
                << "light (" << light.x << ", " << light.y << ") pixel (" << p.x << ", " << p.y << ")";
        }
    }
    EXPECT_GT(tally.pairs, 0u);
}

TEST(CourseShadowMap, AxisRunsAreExact) {
    // On the light's row or column the walk is the run of cells strictly between L
    // and P's 3x3 block: a wall at distance 1 from P does not block, at 2 it does.
    Image scene(12, 12, kWhite);
    scene.at(6, 2) = kBlack;  // on the column of the light, two above it
    const ObstacleMap obstacles(scene);
    const PixelLocation light{6, 0};
    const CourseShadowMap map(obstacles, light, obstacles.bounds());
    EXPECT_EQ(map.decide({6, 3}), Verdict::lit);       // (6, 2) is adjacent to (6, 3)
    EXPECT_EQ(map.decide({6, 4}), Verdict::shadowed);  // (6, 2) is two away from (6, 4)
    EXPECT_EQ(map.decide({6, 11}), Verdict::shadowed);
    EXPECT_EQ(map.decide({11, 0}), Verdict::lit);
}

}  // namespace
}  // namespace raycaster::detail

// The kernel's per-row cull uses floor(sqrt(v)): checked against its definition,
// r * r <= v < (r + 1) * (r + 1), on every small value and around large squares,
// where a double square root alone can be one off.
TEST(IntegerSqrt, IsTheFloorOfTheSquareRoot) {
    using raycaster::detail::integer_sqrt;
    for (std::int64_t v = 0; v <= 200000; ++v) {
        const std::int64_t r = integer_sqrt(v);
        ASSERT_LE(r * r, v) << v;
        ASSERT_GT((r + 1) * (r + 1), v) << v;
    }
    for (std::int64_t s : {std::int64_t{46341}, std::int64_t{3037000}, std::int64_t{94906265},
                           std::int64_t{2147483647}, (std::int64_t{1} << 31) - 2}) {
        for (std::int64_t v : {s * s - 1, s * s, s * s + 1}) {
            const std::int64_t r = integer_sqrt(v);
            EXPECT_LE(r * r, v) << v;
            EXPECT_GT((r + 1) * (r + 1), v) << v;
        }
        EXPECT_EQ(integer_sqrt(s * s), s);
        EXPECT_EQ(integer_sqrt(s * s - 1), s - 1);
    }
}

namespace raycaster::detail {
namespace {

// Boundary cells by their definition: solid, with an open 8-neighbour, where cells
// outside the image are open. Both constructors, on random scenes of every density;
// the masks-only one within its active box grown by one.
TEST(ObstacleMapFlags, BoundaryCellsMatchTheirDefinition) {
    std::mt19937 rng(20261212);
    for (int trial = 0; trial < 300; ++trial) {
        const int w = 1 + static_cast<int>(rng() % 40), h = 1 + static_cast<int>(rng() % 40);
        const double density = (trial % 10) / 9.0;
        Image scene(w, h, Color{200, 180, 160});
        for (Color& c : scene.pixels()) {
            if (std::uniform_real_distribution<double>(0, 1)(rng) < density) c = kBlack;
        }
        const auto open = [&](int x, int y) { return !scene.contains(x, y) || !is_obstacle(scene.at(x, y)); };
        const int ax = static_cast<int>(rng() % static_cast<unsigned>(w)), ay = static_cast<int>(rng() % static_cast<unsigned>(h));
        const Box active{ax, ay, ax + 1 + static_cast<int>(rng() % 12), ay + 1 + static_cast<int>(rng() % 12)};
        const ObstacleMap full(scene), masks(scene, {active});
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                bool expected = false;
                if (!open(x, y)) {
                    for (int dy = -1; dy <= 1; ++dy) {
                        for (int dx = -1; dx <= 1; ++dx) expected = expected || open(x + dx, y + dy);
                    }
                }
                ASSERT_EQ(full.boundary(x, y), expected) << "trial " << trial << " at " << x << "," << y;
                const bool near_active = x >= active.x0 - 1 && x < active.x1 + 1 && y >= active.y0 - 1 && y < active.y1 + 1;
                if (near_active) ASSERT_EQ(masks.boundary(x, y), expected) << "trial " << trial << " at " << x << "," << y;
            }
        }
    }
}

}  // namespace
}  // namespace raycaster::detail
