// The visibility sweep (src/visibility/sweep.hpp) against the rules it replaces,
// pixel by pixel: the course walk (walk.hpp's course_visible, the model itself)
// and exact visibility (exact.hpp's cell-by-cell traversal), on random scenes from
// fixed seeds, every pixel of every light's reach.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <string>

#include "hard_support.hpp"
#include "kernel.hpp"
#include "raycaster/walk.hpp"
#include "visibility/exact.hpp"
#include "visibility/sweep.hpp"

namespace raycaster {
namespace {

using detail::SweepModel;

// Every open pixel of `targets` within max_d2: the mask's bit against the rule.
// Returns the number of mismatches (and reports the first few).
int compare(const detail::ObstacleMap& map, PixelLocation light, detail::Box targets, std::int64_t max_d2,
            SweepModel model, detail::SweepCounts& counts, const std::string& what) {
    const detail::SweepCounts before = counts;
    const detail::VisibilityMask mask = detail::sweep_visibility(map, light, targets, max_d2, model, counts);
    const auto solid = [&](int x, int y) { return map.solid(x, y); };
    const detail::Box box = targets.intersect(map.bounds());
    int bad = 0;
    // What the counts say the mask holds (kernel.cpp sets up rule 2 only that far):
    // at least its pixels, and exactly its farthest d^2. Readers skip what lies
    // outside set_bounds(): it must hold every pixel set, and (as each run's box is
    // added) no more than their bounding box.
    std::uint64_t set = 0;
    std::int64_t farthest = -1;
    detail::Box bounds;
    for (int y = box.y0; y < box.y1; ++y) {
        for (int x = box.x0; x < box.x1; ++x) {
            if (!mask.test(x, y)) continue;
            ++set;
            farthest = std::max<std::int64_t>(farthest, std::int64_t{x - light.x} * (x - light.x) +
                                                            std::int64_t{y - light.y} * (y - light.y));
            bounds = bounds.unite(detail::Box{.x0 = x, .y0 = y, .x1 = x + 1, .y1 = y + 1});
        }
    }
    const detail::Box said = mask.set_bounds();
    const bool same_bounds = bounds.empty() ? said.empty()
                                            : said.x0 == bounds.x0 && said.y0 == bounds.y0 && said.x1 == bounds.x1 &&
                                                  said.y1 == bounds.y1;
    if (!same_bounds && bad++ < 5) {
        ADD_FAILURE() << what << ": set_bounds() [" << said.x0 << ", " << said.x1 << ") x [" << said.y0 << ", "
                      << said.y1 << "), the set pixels' [" << bounds.x0 << ", " << bounds.x1 << ") x [" << bounds.y0
                      << ", " << bounds.y1 << ")";
    }
    if (counts.pixels - before.pixels < set) {
        if (bad++ < 5) {
            ADD_FAILURE() << what << ": counted " << counts.pixels - before.pixels << " pixels set, the mask holds "
                          << set;
        }
    }
    if (std::max(before.farthest_d2, farthest) != counts.farthest_d2) {
        if (bad++ < 5) ADD_FAILURE() << what << ": farthest d^2 " << counts.farthest_d2 << ", the mask's " << farthest;
    }
    for (int y = box.y0; y < box.y1; ++y) {
        for (int x = box.x0; x < box.x1; ++x) {
            const std::int64_t dx = x - light.x, dy = y - light.y;
            const bool in_reach = dx * dx + dy * dy <= max_d2;
            if (!in_reach) {
                if (mask.test(x, y)) {
                    if (bad++ < 5) ADD_FAILURE() << what << ": (" << x << ", " << y << ") beyond the reach is set";
                }
                continue;
            }
            if (map.solid(x, y)) continue;  // solid pixels shade to black whatever the mask says
            bool want;
            if (model == SweepModel::course) {
                want = course_visible(light, {.x = x, .y = y}, solid);
            } else {
                detail::VisibilityCounts vc;
                want = detail::exact_visible(map, light, {.x = x, .y = y}, vc);
            }
            if (mask.test(x, y) != want) {
                if (bad++ < 5) {
                    ADD_FAILURE() << what << ": light (" << light.x << ", " << light.y << "), pixel (" << x << ", "
                                  << y << "): rule says " << (want ? "lit" : "shadowed");
                }
            }
        }
    }
    return bad;
}

void random_scenes(SweepModel model, std::uint64_t seed, int count) {
    hard::Rng rng(hard::seed_or(seed));
    for (int n = 0; n < hard::scaled(count); ++n) {
        const int w = rng.between(1, 48), h = rng.between(1, 48);
        const int density = rng.between(0, 60);
        const Image scene = hard::random_scene(rng, w, h, density);
        const detail::ObstacleMap map(scene);
        for (int k = 0; k < 3; ++k) {
            // Lights anywhere, often on an edge or a corner.
            int lx = rng.between(0, w - 1), ly = rng.between(0, h - 1);
            if (rng.chance(25)) lx = rng.chance(50) ? 0 : w - 1;
            if (rng.chance(25)) ly = rng.between(0, 1) == 0 ? 0 : h - 1;
            const std::int64_t max_d2 = rng.chance(30) ? rng.between(0, 400) : std::int64_t{w} * w + std::int64_t{h} * h;
            detail::Box targets = map.bounds();
            if (rng.chance(30)) {  // a sub-box, as an engine's region
                const int x0 = rng.between(0, w - 1), y0 = rng.between(0, h - 1);
                targets = {x0, y0, rng.between(x0 + 1, w), rng.between(y0 + 1, h)};
            }
            detail::SweepCounts counts;
            const std::string what = "scene " + std::to_string(n) + " (" + std::to_string(w) + "x" +
                                     std::to_string(h) + ", " + std::to_string(density) + "% solid)";
            ASSERT_EQ(compare(map, {.x = lx, .y = ly}, targets, max_d2, model, counts, what), 0);
        }
    }
}

TEST(Sweep, CourseEqualsTheWalkOnRandomScenes) { random_scenes(SweepModel::course, 11, 3000); }

// A quadrant (the light's row and column included) with no obstacle in the part
// of it within the reach, nor in the pixel around that part, is lit without
// sweeping it. One obstacle near a light of reach 10 (max d^2 = 100) in a 41 x 41
// scene decides, by hand, which of the four quadrants of the light at (20, 20)
// count as clear. In the quadrant going (sx, sy), at local (x, y) = (sx (X - 20),
// sy (Y - 20)), the reach's row y ends at x = floor(sqrt(100 - y^2)): 10 for y = 0,
// 8 for y = 6, 6 for y = 8, 4 for y = 9, 0 for y = 10. Grown by one pixel, row y
// (-1 to 11) spans x from -1 to one past row max(y - 1, 0)'s end.
TEST(Sweep, AQuadrantWithNoObstacleNearIsLitWithoutASweep) {
    struct Case {
        PixelLocation obstacle;  // x < 0: none
        std::uint64_t clear;     // quadrants lit without a sweep
    };
    const Case cases[] = {
        {.obstacle = {.x = -1, .y = -1}, .clear = 4},  // nothing anywhere
        {.obstacle = {.x = 25, .y = 26}, .clear = 3},  // inside (+, +) only
        {.obstacle = {.x = 19, .y = 31}, .clear = 2},  // beyond the reach, but in the grown boxes of (+, +), (-, +)
        {.obstacle = {.x = 19, .y = 32}, .clear = 4},  // two rows beyond: outside every grown box
        {.obstacle = {.x = 25, .y = 19}, .clear = 2},  // one row above the light: (+, -) and (+, +)
        {.obstacle = {.x = 21, .y = 21}, .clear = 0},  // touching the light's cell: every grown box
        {.obstacle = {.x = 31, .y = 20}, .clear = 2},  // on the row, just past the reach: (+, +), (+, -)
        // Local (9, 9) of (+, +): in the quadrant's square, but row 9 of the grown
        // disc ends at x = 6 + 1 (row 8's end, plus one), and row 10 at 4 + 1.
        {.obstacle = {.x = 29, .y = 29}, .clear = 4},
        // Local (9, 7) of (+, +): 81 + 49 > 100, beyond the reach, but beside (8, 6)
        // (64 + 36 = 100): row 7 ends at 8 + 1.
        {.obstacle = {.x = 29, .y = 27}, .clear = 3},
    };
    for (const SweepModel model : {SweepModel::course, SweepModel::exact}) {
        for (const Case& c : cases) {
            Image scene(41, 41, kWhite);
            // A second obstacle far off, so that the map has some (a map with none is clear everywhere).
            scene.at(0, 0) = kBlack;
            if (c.obstacle.x >= 0) scene.at(c.obstacle.x, c.obstacle.y) = kBlack;
            const detail::ObstacleMap map(scene);
            detail::SweepCounts counts;
            const std::string what = "obstacle (" + std::to_string(c.obstacle.x) + ", " +
                                     std::to_string(c.obstacle.y) + ")";
            ASSERT_EQ(compare(map, {.x = 20, .y = 20}, map.bounds(), 100, model, counts, what), 0);
            EXPECT_EQ(counts.clear_quadrants, c.clear) << what;
            EXPECT_EQ(counts.steps > 0, c.clear < 4) << what << ": only the other quadrants are swept";
        }
        // Targets of columns 20-22 only (an engine's region): the quadrants' pixels
        // there end at local x = 2 (x = 0 going left), and so does what their walks
        // test. An obstacle at (28, 22), local (8, 2) of (+, +), is then clear of
        // every quadrant, though the disc's row 2 (grown) runs to x = 10.
        Image scene(41, 41, kWhite);
        scene.at(0, 0) = kBlack;
        scene.at(28, 22) = kBlack;
        const detail::ObstacleMap map(scene);
        detail::SweepCounts counts;
        const detail::Box columns{.x0 = 20, .y0 = 0, .x1 = 23, .y1 = 41};
        ASSERT_EQ(compare(map, {.x = 20, .y = 20}, columns, 100, model, counts, "columns 20-22"), 0);
        EXPECT_EQ(counts.clear_quadrants, 4u) << "columns 20-22: an obstacle beyond the targets' columns";
    }
}

// Scenes full of lattice corners that rays pass exactly: checkerboards, sparse
// grids of single cells, and diagonal lines, up to 160 pixels, so that rays pass
// many corners and the walk's drift grows. Every other scene lies at x = 4096 and
// beyond in a wider image, where the walk's coordinates round 16 times coarser
// than in a scene below 512 pixels (sweep.cpp, within_rounding).
TEST(Sweep, CourseEqualsTheWalkWhereRaysPassLatticeCorners) {
    hard::Rng rng(hard::seed_or(13));
    for (int n = 0; n < hard::scaled(60); ++n) {
        const int w = rng.between(40, 160), h = rng.between(40, 160);
        const int left = n % 2 == 1 ? rng.between(4096, 6000) : 0;
        Image scene(left + w, h, kWhite);
        const int kind = n % 3, period = rng.between(2, 9), phase = rng.between(0, 8);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                bool solid = false;
                if (kind == 0) solid = (x / period + y / period) % 2 == 0 && rng.chance(70);
                if (kind == 1) solid = (x + phase) % period == 0 && (y + phase) % (period + 1) == 0;
                if (kind == 2) solid = (x * 3 + y * period + phase) % 23 == 0;
                if (solid) scene.at(left + x, y) = kBlack;
            }
        }
        const detail::ObstacleMap map(scene);
        const PixelLocation light{.x = left + rng.between(0, w - 1), .y = rng.between(0, h - 1)};
        detail::SweepCounts counts;
        const detail::Box pattern{.x0 = left, .y0 = 0, .x1 = left + w, .y1 = h};
        ASSERT_EQ(compare(map, light, pattern, std::int64_t{w} * w + std::int64_t{h} * h, SweepModel::course, counts,
                          "corner scene " + std::to_string(n) + " at x = " + std::to_string(left)),
                  0);
    }
}

// One solid cell whose corner a ray passes exactly, where the walk's drift is
// near its corner tolerance. Seen from the light's corner, local cell (21, 16)
// spans x in [21, 22] and y in [16, 17] and blocks the slopes (16/22, 17/21); the
// ray to pixel (21 m, 17 m) passes its corner (21, 17) and, m times, corners g = m
// apart. The walk arrives at each e = 2e-8 (j / i) ((i - j) / g + 1) = 2e-8 (17 /
// 21) 5 = 8.095e-8 short of it (sweep.cpp), 0.095e-8 past its tolerance of 8e-8.
// The rounding bound (within_rounding) is 4 (n + 4) (2^-50 + 2^(k - 52)) over n = i
// + j = 38 m steps: in a 200-pixel image (k = 8) it is 0.004e-8 at m = 4, so the
// sweep decides every pixel of the ray itself; in one 4,300 wide (k = 13) it is
// 0.058e-8, 0.086e-8 and 0.114e-8 at m = 2, 3 and 4, so pixel (84, 68) is walked and
// (42, 34) and (63, 51) are not. Every pixel of both scenes is checked against the
// walk itself.
TEST(Sweep, ACornerWhereRoundingCouldDecideIsWalked) {
    for (const int left : {0, 4100}) {
        Image scene(left + 200, 120, kWhite);
        const PixelLocation light{.x = left + 10, .y = 10};
        scene.at(light.x + 21, light.y + 16) = kBlack;
        const detail::ObstacleMap map(scene);
        detail::SweepCounts counts;
        const detail::Box around{.x0 = left, .y0 = 0, .x1 = left + 200, .y1 = 120};
        ASSERT_EQ(compare(map, light, around, 100 * 100 + 80 * 80, SweepModel::course, counts,
                          "one corner at x = " + std::to_string(left)),
                  0);
        if (left == 0) {
            EXPECT_EQ(counts.walks, 0u) << "in a small image rounding decides no corner here";
        } else {
            // m = 4 (84, 68) is the first pixel of the ray that is walked; within
            // the reach (d^2 <= 16,400) m = 4 only: 105^2 + 85^2 is beyond.
            EXPECT_EQ(counts.walks, 1u) << "pixel (84, 68) beyond the light is walked";
        }
    }
}

// Where the rounding could reach the drift itself, the walk could run ahead of
// the line rather than behind it: the walk decides, however far e lies below the
// tolerance. A solid cell on the light's row at local (1400, 0) blocks the slopes
// (0, 1/1400): the ray to pixel (2800, 2) (g = 2) passes its corner (1400, 1) and
// arrives e = 2e-8 (2 / 2800) (2798 / 2 + 1) = 2e-8 short, 6e-8 below the
// tolerance. Over n = 2802 steps the bound is 4 (2806) (2^-50 + 2^(k - 52)): 1.02e-8
// in an image under 4,096 pixels (k = 12), where the sweep decides the pixel (lit:
// passed diagonally), and 2.04e-8 >= e under 8,192 (k = 13), where it is walked.
// The cell lies on the light's row, so the octants on both sides of it see it:
// the same holds for pixel (2800, -2). Both scenes are checked against the walk,
// on the pixels around the two rays.
TEST(Sweep, ACornerWhereRoundingCouldReachTheDriftIsWalked) {
    for (const int width : {3000, 4300}) {
        Image scene(width, 40, kWhite);
        const PixelLocation light{.x = 10, .y = 10};
        scene.at(light.x + 1400, light.y) = kBlack;
        const detail::ObstacleMap map(scene);
        detail::SweepCounts counts;
        const detail::Box around{.x0 = light.x + 2795, .y0 = light.y - 3, .x1 = light.x + 2806, .y1 = light.y + 8};
        ASSERT_EQ(compare(map, light, around, std::int64_t{3000} * 3000, SweepModel::course, counts,
                          "width " + std::to_string(width)),
                  0);
        EXPECT_EQ(counts.walks, width > 4096 ? 2u : 0u) << "width " << width << ": pixels (2800, 2) and (2800, -2)";
    }
}

// Every obstacle pattern of a 3 x 3 block, at every offset of a 9 x 9 scene, seen
// from its centre and from a corner: all 512 x 49 scenes, every pixel, both models.
TEST(Sweep, EveryPatternOfABlockAtEveryOffset) {
    const int step = hard::kDivisor;  // under a sanitizer every 8th pattern
    for (const SweepModel model : {SweepModel::course, SweepModel::exact}) {
        for (const PixelLocation light : {PixelLocation{.x = 4, .y = 4}, PixelLocation{.x = 0, .y = 0}}) {
            for (int pattern = 0; pattern < 512; pattern += step) {
                for (int oy = 0; oy <= 6; ++oy) {
                    for (int ox = 0; ox <= 6; ++ox) {
                        Image scene(9, 9, kWhite);
                        for (int b = 0; b < 9; ++b) {
                            if (pattern & (1 << b)) scene.at(ox + b % 3, oy + b / 3) = kBlack;
                        }
                        const detail::ObstacleMap map(scene);
                        detail::SweepCounts counts;
                        ASSERT_EQ(compare(map, light, map.bounds(), 128, model, counts,
                                          "pattern " + std::to_string(pattern) + " at (" + std::to_string(ox) + ", " +
                                              std::to_string(oy) + ")"),
                                  0);
                    }
                }
            }
        }
    }
}

// Long rays: beyond 3535 pixels the sweep walks what it cannot certify (its far
// path); and slopes down to 1:12,000 over 12,000 columns. The last columns of each
// scene, every pixel, against the walk.
TEST(Sweep, CourseEqualsTheWalkOnLongRays) {
    hard::Rng rng(hard::seed_or(14));
    struct Case {
        int w, h, percent;
        PixelLocation light;
        int from_x;  // pixels compared: x >= from_x
    };
    const Case cases[] = {{.w = 3700, .h = 9, .percent = 1, .light = {0, 4}, .from_x = 3500},
                          {.w = 3700, .h = 9, .percent = 1, .light = {3699, 0}, .from_x = 0},
                          {.w = 12001, .h = 2, .percent = 0, .light = {0, 0}, .from_x = 11900}};
    std::uint64_t far_walks = 0;
    for (const Case& c : cases) {
        Image scene(c.w, c.h, kWhite);
        for (int y = 0; y < c.h; ++y) {
            for (int x = 0; x < c.w; ++x) {
                if (rng.chance(c.percent) && !(x == c.light.x && y == c.light.y)) scene.at(x, y) = kBlack;
            }
        }
        if (c.percent == 0) scene.at(6000, 0) = kBlack;  // one cell on the long row
        const detail::ObstacleMap map(scene);
        detail::SweepCounts counts;
        const detail::Box compared = c.from_x == 0 ? detail::Box{0, 0, 200, c.h} : detail::Box{c.from_x, 0, c.w, c.h};
        ASSERT_EQ(compare(map, c.light, compared, std::int64_t{c.w} * c.w + std::int64_t{c.h} * c.h,
                          SweepModel::course, counts, std::to_string(c.w) + "x" + std::to_string(c.h)),
                  0);
        far_walks += counts.walks;
    }
    EXPECT_GT(far_walks, 0u) << "the far path walked";
}

TEST(Sweep, ExactEqualsTheTraversalOnRandomScenes) { random_scenes(SweepModel::exact, 12, 3000); }

}  // namespace
}  // namespace raycaster
