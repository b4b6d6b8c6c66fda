// Exact visibility against an independent exact model.
//
// The model under test (src/visibility/exact.cpp) walks the segment cell by cell,
// ordering boundary crossings by cross-multiplication. The independent model here
// asks, for every solid cell separately, whether the open segment meets the open
// square: the parameter interval where the point lies strictly inside the square's
// x-range, intersected with the one for y and with (0, 1), compared as exact
// fractions (Liang-Barsky clipping in rational arithmetic). Different method, same
// definition: "crosses the interior of no obstacle cell other than L's own".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "hard_support.hpp"
#include "kernel.hpp"
#include "modes.hpp"
#include "raycaster/color.hpp"
#include "raycaster/render.hpp"
#include "test_support.hpp"
#include "visibility/exact.hpp"

namespace raycaster {
namespace {

using detail::ObstacleMap;
using detail::SubPoint;
using detail::VisibilityCounts;
__extension__ typedef __int128 Wide;

// A fraction num / den with den > 0.
struct Frac {
    Wide num, den;
};
bool less(Frac a, Frac b) { return a.num * b.den < b.num * a.den; }

// Narrows (lo, hi) to the parameters t where lo_edge < a + t d < hi_edge. Returns
// false when that set is empty for every t.
bool clip(Wide a, Wide d, Wide lo_edge, Wide hi_edge, Frac& lo, Frac& hi) {
    if (d == 0) return lo_edge < a && a < hi_edge;
    Frac enter{lo_edge - a, d}, leave{hi_edge - a, d};
    if (d < 0) enter = {a - hi_edge, -d}, leave = {a - lo_edge, -d};
    if (less(lo, enter)) lo = enter;
    if (less(leave, hi)) hi = leave;
    return true;
}

bool segment_meets_open_cell(SubPoint a, SubPoint b, Wide q, int cx, int cy) {
    Frac lo{0, 1}, hi{1, 1};
    if (!clip(a.x, Wide{b.x} - a.x, Wide{cx} * q, Wide{cx + 1} * q, lo, hi)) return false;
    if (!clip(a.y, Wide{b.y} - a.y, Wide{cy} * q, Wide{cy + 1} * q, lo, hi)) return false;
    return less(lo, hi);
}

// The independent answer: no solid cell of the image (other than `own`) meets the segment.
bool independent_clear(const Image& scene, SubPoint a, SubPoint b, Wide q, PixelLocation own) {
    for (int y = 0; y < scene.height(); ++y) {
        for (int x = 0; x < scene.width(); ++x) {
            if (!is_obstacle(scene.at(x, y)) || PixelLocation{x, y} == own) continue;
            if (segment_meets_open_cell(a, b, q, x, y)) return false;
        }
    }
    return true;
}

SubPoint centre(PixelLocation p) { return {2 * std::int64_t{p.x} + 1, 2 * std::int64_t{p.y} + 1}; }

bool independent_visible(const Image& scene, PixelLocation l, PixelLocation p) {
    return independent_clear(scene, centre(l), centre(p), 2, l);
}

// Hand-derived cases: the segment from (0.5, 0.5) to (3.5, 3.5) passes the lattice
// corners (1, 1), (2, 2), (3, 3); it meets the interiors of the diagonal cells only.
TEST(ExactHand, DiagonalThroughCornersTouchesOnlyDiagonalCells) {
    for (PixelLocation wall : {PixelLocation{1, 2}, PixelLocation{2, 1}, PixelLocation{0, 1}, PixelLocation{3, 2}}) {
        Image scene(4, 4, kWhite);
        scene.at(wall.x, wall.y) = kBlack;
        const ObstacleMap map(scene);
        VisibilityCounts c;
        EXPECT_TRUE(detail::exact_visible(map, {0, 0}, {3, 3}, c))
            << "corner-touching cell " << wall.x << "," << wall.y;
        EXPECT_EQ(c.steps, 3u) << "three diagonal steps, no side steps";
    }
    for (PixelLocation wall : {PixelLocation{1, 1}, PixelLocation{2, 2}}) {
        Image scene(4, 4, kWhite);
        scene.at(wall.x, wall.y) = kBlack;
        VisibilityCounts c;
        EXPECT_FALSE(detail::exact_visible(ObstacleMap(scene), {0, 0}, {3, 3}, c));
    }
}

// (0.5, 0.5) -> (2.5, 1.5) crosses y = 1 at x = 1.5 (inside column 1, not a corner):
// cells (0,0), (1,0), (1,1), (2,1).
TEST(ExactHand, ShallowSegmentCrossesTheCellsItEnters) {
    const std::vector<std::pair<PixelLocation, bool>> cases = {
        {{1, 0}, false}, {{1, 1}, false}, {{2, 0}, true}, {{0, 1}, true}};
    for (const auto& [wall, lit] : cases) {
        Image scene(3, 2, kWhite);
        scene.at(wall.x, wall.y) = kBlack;
        VisibilityCounts c;
        EXPECT_EQ(detail::exact_visible(ObstacleMap(scene), {0, 0}, {2, 1}, c), lit) << wall.x << "," << wall.y;
        // Reciprocal: the same cells from the other end.
        EXPECT_EQ(detail::exact_visible(ObstacleMap(scene), {2, 1}, {0, 0}, c), lit) << wall.x << "," << wall.y;
    }
}

// A slope of 1 : 10,000. From (0.5, 0.5) to (10000.5, 1.5) the segment reaches y = 1
// at x = 0.5 + 10000 / 2 = 5000.5, inside column 5000: row 0 holds cells 0..5000, row
// 1 cells 5000..10000. Checked in both orientations (transposed scenes).
TEST(ExactHand, NearAxisSlopeOneInTenThousand) {
    const std::vector<std::pair<PixelLocation, bool>> cases = {
        {{5000, 0}, false}, {{5001, 0}, true},  {{4999, 1}, true}, {{5000, 1}, false},
        {{1, 0}, false},    {{9999, 1}, false}, {{9999, 0}, true}, {{1, 1}, true}};
    for (const auto& [wall, lit] : cases) {
        Image scene(10001, 2, kWhite);
        scene.at(wall.x, wall.y) = kBlack;
        VisibilityCounts c;
        EXPECT_EQ(detail::exact_visible(ObstacleMap(scene), {0, 0}, {10000, 1}, c), lit) << wall.x << "," << wall.y;
        const Image t = hard::transposed(scene);
        EXPECT_EQ(detail::exact_visible(ObstacleMap(t), {0, 0}, {1, 10000}, c), lit) << "transposed " << wall.x;
        EXPECT_EQ(independent_visible(scene, {0, 0}, {10000, 1}), lit) << "independent model, " << wall.x;
    }
}

// Exact mode never drifts. The centre line of slope 1 : 3 from L = (0, 0) to
// (3k, k) passes the lattice corner (3m - 1, m) for every m = 1..k, so the traversal
// needs 3k + k - k = 3k steps, each corner passed diagonally. With k = 5000 that is
// 15,000 steps. The last 300 columns lie in the image, where both side cells of
// every corner are solid ("zipper"): they touch the segment at the corner only, so
// the segment is clear; one step off the line anywhere would hit one. The light sits
// far outside the image (cells outside are open), which exact_visible allows.
TEST(ExactLongWalk, FifteenThousandStepsThroughCornersWithoutDrift) {
    constexpr int k = 5000;
    const int w = 300, h = 100;
    const PixelLocation pixel{w - 1, h - 1};
    const PixelLocation light{pixel.x - 3 * k, pixel.y - k};
    Image scene(w, h, kWhite);
    int zipper = 0;
    for (int m = 1; m <= k; ++m) {
        const int cx = light.x + 3 * m - 1, cy = light.y + m;  // corner (cx, cy) in pixel units
        for (PixelLocation side : {PixelLocation{cx, cy - 1}, PixelLocation{cx - 1, cy}}) {
            if (scene.contains(side.x, side.y)) scene.at(side.x, side.y) = kBlack, ++zipper;
        }
    }
    ASSERT_GT(zipper, 150);
    VisibilityCounts c;
    EXPECT_TRUE(detail::exact_visible(ObstacleMap(scene), light, pixel, c));
    EXPECT_EQ(c.steps, 3u * k);
    EXPECT_TRUE(independent_visible(scene, light, pixel));
    // Reciprocal over the same 15,000 steps.
    VisibilityCounts back;
    EXPECT_TRUE(detail::exact_visible(ObstacleMap(scene), pixel, light, back));
    EXPECT_EQ(back.steps, 3u * k);
    // A cell on the line (the one entered right after a corner) blocks.
    // The last corner is (298, 99) (m = k); after it the segment runs through cell
    // (298, 99) to x = 299.
    scene.at(pixel.x - 1, pixel.y) = kBlack;
    EXPECT_EQ(detail::exact_visible(ObstacleMap(scene), light, pixel, c), independent_visible(scene, light, pixel));
    EXPECT_FALSE(independent_visible(scene, light, pixel));
}

// Thousands of random scenes the implementation has not seen: every pair (or a
// sample of pairs in larger scenes) against the independent model.
TEST(ExactRandom, AgreesWithIndependentModelOnRandomScenes) {
    const std::uint64_t seed = hard::seed_or(20261212);
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    hard::Rng rng(seed);
    const int scenes = hard::scaled(3000);
    std::uint64_t pairs = 0, lit = 0;
    for (int s = 0; s < scenes; ++s) {
        const int w = rng.between(1, 14), h = rng.between(1, 14);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 60));
        const ObstacleMap map(scene);
        for (int i = 0; i < 40; ++i) {
            const PixelLocation l{rng.between(0, w - 1), rng.between(0, h - 1)};
            const PixelLocation p{rng.between(0, w - 1), rng.between(0, h - 1)};
            VisibilityCounts c;
            const bool got = detail::exact_visible(map, l, p, c);
            const bool want = independent_visible(scene, l, p);
            ++pairs;
            lit += want;
            ASSERT_EQ(got, want) << "scene " << s << " (" << w << "x" << h << "), light (" << l.x << "," << l.y
                                 << "), pixel (" << p.x << "," << p.y << ")";
        }
    }
    EXPECT_GT(lit, pairs / 5);  // both outcomes well represented
    EXPECT_LT(lit, pairs - pairs / 5);
}

// Sub-pixel segments (what samples and area lights use): random points at odd
// coordinates over an even q, so never on a boundary.
TEST(ExactRandom, SubPixelSegmentsAgreeWithIndependentModel) {
    const std::uint64_t seed = hard::seed_or(77);
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    hard::Rng rng(seed);
    const int scenes = hard::scaled(1500);
    for (int s = 0; s < scenes; ++s) {
        const int w = rng.between(1, 12), h = rng.between(1, 12);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 50));
        const ObstacleMap map(scene);
        const std::int64_t q = 2 * rng.between(1, 300);
        const auto odd_coordinate = [&](int cells) {
            // Anywhere from one cell before the image to one after it.
            const std::int64_t v = rng.between(-static_cast<int>(q), static_cast<int>((cells + 1) * q));
            return v % 2 == 0 ? v + 1 : v;
        };
        for (int i = 0; i < 20; ++i) {
            const SubPoint a{odd_coordinate(w), odd_coordinate(h)};
            const SubPoint b{odd_coordinate(w), odd_coordinate(h)};
            const auto cell = [&](std::int64_t v) { return static_cast<int>(v >= 0 ? v / q : -((-v + q - 1) / q)); };
            const PixelLocation own{cell(a.x), cell(a.y)};
            VisibilityCounts c;
            ASSERT_EQ(detail::exact_segment_clear(map, a, b, q, own, c), independent_clear(scene, a, b, q, own))
                << "scene " << s << ", q " << q << ", a (" << a.x << "," << a.y << "), b (" << b.x << "," << b.y << ")";
        }
    }
}

// The whole render in exact mode against a renderer built on the independent model
// and the course arithmetic (color.hpp): bit for bit with course shading; with
// precise shading within 1 of the analytic sum, rounded once.
TEST(ExactRandom, RendersAgreeWithIndependentRenderer) {
    const std::uint64_t seed = hard::seed_or(4242);
    SCOPED_TRACE(::testing::Message() << "seed " << seed);
    hard::Rng rng(seed);
    const int scenes = hard::scaled(300);
    for (int s = 0; s < scenes; ++s) {
        const int w = rng.between(1, 16), h = rng.between(1, 16);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 40));
        const std::vector<Light> lights = hard::random_lights(rng, scene, rng.between(1, 4));
        Image want_course(w, h), want_precise(w, h);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (is_obstacle(scene.at(x, y))) continue;  // black
                Color sum = kBlack;
                long double exact[3] = {0, 0, 0};
                for (const Light& l : lights) {
                    if (!independent_visible(scene, l.position, {x, y})) continue;
                    const std::int64_t dx = x - l.position.x, dy = y - l.position.y;
                    sum = saturating_add(sum, contribution(l.color, falloff(dx * dx + dy * dy, l.strength)));
                    const long double k = std::exp(-static_cast<long double>(dx * dx + dy * dy) / l.strength);
                    exact[0] += l.color.r * k, exact[1] += l.color.g * k, exact[2] += l.color.b * k;
                }
                want_course.at(x, y) = shade(sum, scene.at(x, y));
                const Color s0 = scene.at(x, y);
                const auto ch = [](long double i, std::uint8_t sv) {
                    return static_cast<std::uint8_t>(std::lround(std::min<long double>(i, 255) * sv / 255));
                };
                want_precise.at(x, y) = {ch(exact[0], s0.r), ch(exact[1], s0.g), ch(exact[2], s0.b)};
            }
        }
        RenderOptions o;
        o.visibility = Visibility::exact;
        EXPECT_TRUE(testing::same_image(want_course, render(scene, lights, o))) << "scene " << s;
        o.shading = Shading::precise;
        const Image got = render(scene, lights, o);
        for (std::size_t i = 0; i < got.pixels().size(); ++i) {
            const Color a = got.pixels()[i], b = want_precise.pixels()[i];
            ASSERT_LE(std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b), 1)
                << "scene " << s << " pixel " << i << ": got " << testing::describe(a) << ", want "
                << testing::describe(b);
        }
    }
}

// Lights at every corner and on every edge pixel of asymmetric scenes (a light may
// stand on an obstacle: its own cell never blocks it). Each is rendered alone in
// exact mode and compared bit for bit with the independent renderer; the sampled
// and area-light modes must agree across engines there too.
TEST(ExactBorders, LightsAtEveryCornerAndEdge) {
    hard::Rng rng(31);
    for (int s = 0; s < hard::scaled(12); ++s) {
        const int w = rng.between(1, 11), h = rng.between(1, 9);
        const Image scene = hard::random_scene(rng, w, h, 30);
        std::vector<PixelLocation> border;
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (x == 0 || y == 0 || x == w - 1 || y == h - 1) border.push_back({x, y});
            }
        }
        for (const PixelLocation at : border) {
            const Light light = hard::light_at(at.x, at.y, {230, 120, 40}, 30);
            Image want(w, h);
            for (int y = 0; y < h; ++y) {
                for (int x = 0; x < w; ++x) {
                    if (is_obstacle(scene.at(x, y)) || !independent_visible(scene, at, {x, y})) continue;
                    const std::int64_t dx = x - at.x, dy = y - at.y;
                    want.at(x, y) = shade(contribution(light.color, falloff(dx * dx + dy * dy, 30)), scene.at(x, y));
                }
            }
            RenderOptions o;
            o.visibility = Visibility::exact;
            ASSERT_TRUE(testing::same_image(want, render(scene, {light}, o)))
                << "scene " << s << " (" << w << "x" << h << "), light (" << at.x << "," << at.y << ")";
            o.shading = Shading::precise;
            o.samples = 2;
            Light area = light;
            area.radius = 1.5;
            const Image sampled = render(scene, {area}, o);
            o.engine = Engine::columns, o.max_threads = 3;
            ASSERT_TRUE(testing::same_image(sampled, render(scene, {area}, o))) << "area light at a border";
        }
    }
}

}  // namespace
}  // namespace raycaster
