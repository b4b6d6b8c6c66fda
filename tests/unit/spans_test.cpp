// for_each_covered_run (src/engines/spans.hpp): the runs must cover exactly the
// pixels of the region inside some box, each once, in bands of rows between box
// edges. Checked against a direct per-pixel membership test on random boxes.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "engines/spans.hpp"

namespace raycaster::detail {
namespace {

TEST(CoveredRuns, HandWorkedExample) {
    // Boxes [0,3)x[0,2) and [2,5)x[1,3) in region [1,6)x[0,3):
    // row 0: x 1..2 -> one run [1,3); row 1: [1,3) and [2,5) merge -> [1,5); row 2: [2,5).
    std::vector<Box> runs;
    for_each_covered_run({{0, 0, 3, 2}, {2, 1, 5, 3}}, {1, 0, 6, 3}, [&](Box b) { runs.push_back(b); });
    ASSERT_EQ(runs.size(), 3u);
    EXPECT_TRUE(runs[0].x0 == 1 && runs[0].x1 == 3 && runs[0].y0 == 0 && runs[0].y1 == 1);
    EXPECT_TRUE(runs[1].x0 == 1 && runs[1].x1 == 5 && runs[1].y0 == 1);
    EXPECT_TRUE(runs[2].x0 == 2 && runs[2].x1 == 5 && runs[2].y0 == 2);
}

TEST(CoveredRuns, RowsBetweenTheSameEdgesComeAsOneBox) {
    // [0,4)x[0,5) and [6,8)x[2,5): edges at y = 0, 2, 5. Rows 0-1: [0,4);
    // rows 2-4: [0,4) and [6,8), apart.
    std::vector<Box> runs;
    for_each_covered_run({{0, 0, 4, 5}, {6, 2, 8, 5}}, {0, 0, 10, 10}, [&](Box b) { runs.push_back(b); });
    ASSERT_EQ(runs.size(), 3u);
    EXPECT_TRUE(runs[0].x0 == 0 && runs[0].x1 == 4 && runs[0].y0 == 0 && runs[0].y1 == 2);
    EXPECT_TRUE(runs[1].x0 == 0 && runs[1].x1 == 4 && runs[1].y0 == 2 && runs[1].y1 == 5);
    EXPECT_TRUE(runs[2].x0 == 6 && runs[2].x1 == 8 && runs[2].y0 == 2 && runs[2].y1 == 5);
}

TEST(CoveredRuns, CoverExactlyTheUnionOnRandomBoxes) {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 2000; ++trial) {
        const int w = 1 + static_cast<int>(rng() % 20), h = 1 + static_cast<int>(rng() % 20);
        std::vector<Box> boxes(rng() % 6);
        for (Box& b : boxes) {
            const int x0 = static_cast<int>(rng() % 24) - 2, y0 = static_cast<int>(rng() % 24) - 2;
            b = {x0, y0, x0 + static_cast<int>(rng() % 10), y0 + static_cast<int>(rng() % 10)};
        }
        const Box region{static_cast<int>(rng() % 3), static_cast<int>(rng() % 3), w, h};
        std::vector<int> hits(static_cast<std::size_t>(w * h), 0);
        for_each_covered_run(boxes, region, [&](Box r) {
            ASSERT_FALSE(r.empty());
            for (int y = r.y0; y < r.y1; ++y)
                for (int x = r.x0; x < r.x1; ++x) ++hits[static_cast<std::size_t>(y * w + x)];
        });
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                bool inside = x >= region.x0 && y >= region.y0;
                bool covered = false;
                for (const Box& b : boxes) covered = covered || (x >= b.x0 && x < b.x1 && y >= b.y0 && y < b.y1);
                ASSERT_EQ(hits[static_cast<std::size_t>(y * w + x)], inside && covered ? 1 : 0)
                    << "trial " << trial << " pixel (" << x << ", " << y << ")";
            }
        }
    }
}

}  // namespace
}  // namespace raycaster::detail
