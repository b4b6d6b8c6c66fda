// The visibility sweep (src/visibility/sweep.hpp) against the rules it replaces,
// pixel by pixel: the course walk (walk.hpp's course_visible, the model itself)
// and exact visibility (exact.hpp's cell-by-cell traversal), on random scenes from
// fixed seeds, every pixel of every light's reach.
#include <gtest/gtest.h>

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
    const detail::LitPixels mask = detail::sweep_visibility(map, light, targets, max_d2, model, counts);
    const auto solid = [&](int x, int y) { return map.solid(x, y); };
    const detail::Box box = targets.intersect(map.bounds());
    int bad = 0;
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
                want = course_visible(light, {x, y}, solid);
            } else {
                detail::VisibilityCounts vc;
                want = detail::exact_visible(map, light, {x, y}, vc);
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
            ASSERT_EQ(compare(map, {lx, ly}, targets, max_d2, model, counts, what), 0);
        }
    }
}

TEST(Sweep, CourseEqualsTheWalkOnRandomScenes) { random_scenes(SweepModel::course, 11, 3000); }

// Scenes full of lattice corners that rays pass exactly: checkerboards, sparse
// grids of single cells, and diagonal lines, up to 160 pixels, so that rays pass
// many corners and the walk's drift grows. Counts the walks: the test also shows
// that the path that walks ran.
TEST(Sweep, CourseEqualsTheWalkWhereRaysPassLatticeCorners) {
    hard::Rng rng(hard::seed_or(13));
    std::uint64_t walks = 0;
    for (int n = 0; n < hard::scaled(60); ++n) {
        const int w = rng.between(40, 160), h = rng.between(40, 160);
        Image scene(w, h, kWhite);
        const int kind = n % 3, period = rng.between(2, 9), phase = rng.between(0, 8);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                bool solid = false;
                if (kind == 0) solid = (x / period + y / period) % 2 == 0 && rng.chance(70);
                if (kind == 1) solid = (x + phase) % period == 0 && (y + phase) % (period + 1) == 0;
                if (kind == 2) solid = (x * 3 + y * period + phase) % 23 == 0;
                if (solid) scene.at(x, y) = kBlack;
            }
        }
        const detail::ObstacleMap map(scene);
        const PixelLocation light{rng.between(0, w - 1), rng.between(0, h - 1)};
        detail::SweepCounts counts;
        ASSERT_EQ(compare(map, light, map.bounds(), std::int64_t{w} * w + std::int64_t{h} * h, SweepModel::course,
                          counts, "corner scene " + std::to_string(n)),
                  0);
        walks += counts.walks;
    }
    EXPECT_GT(walks, 0u) << "some rays pass a solid cell's corner where the walk has drifted";
}
TEST(Sweep, ExactEqualsTheTraversalOnRandomScenes) { random_scenes(SweepModel::exact, 12, 3000); }

}  // namespace
}  // namespace raycaster
