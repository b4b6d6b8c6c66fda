// The course mode on long walks.
//
// 1. A straightforward re-implementation of the course's step rule (rule 7, from the
//    model's description: nudge off a boundary by 2e-8 towards the travel
//    direction, go to the nearer of the next x and y boundaries, treat arrivals
//    within 8e-8 of a lattice line as corners) must give the same position and the
//    same cell as walk.hpp's step() at every one of >= 10,000 steps.
// 2. The drift the issue describes, documented: on a walk whose line passes lattice
//    corners every 15 columns, the course walk misses them and steps into cells
//    off the line, starting after roughly 20 steps; exact mode on a corner-passing
//    line of the same length never leaves it (see exact_model_test.cpp).
#include <gtest/gtest.h>

#include <cmath>

#include "raycaster/walk.hpp"

namespace raycaster {
namespace {

// Rule 7, written out case by case.
struct PlainWalker {
    double px, py;  // position
    double dx, dy;  // direction

    PixelLocation next() {
        const double e = 1e-8;
        const bool left = dx < 0, up = dy < 0;
        // Off a boundary by 2e, in the direction of travel (x and y separately).
        double x = px, y = py;
        if (std::fabs(px - std::round(px)) < e) x = left ? px - 2 * e : px + 2 * e;
        if (std::fabs(py - std::round(py)) < e) y = up ? py - 2 * e : py + 2 * e;
        const int next_x = static_cast<int>(left ? std::floor(x) : std::ceil(x));
        const int next_y = static_cast<int>(up ? std::floor(y) : std::ceil(y));
        if (std::fabs(dx) < e) {  // vertical travel
            py = next_y;
            return {static_cast<int>(std::trunc(px)), next_y};
        }
        if (std::fabs(dy) < e) {  // horizontal travel
            px = next_x;
            return {next_x, static_cast<int>(std::trunc(py))};
        }
        const double to_x = std::fabs((next_x - x) / dx);
        const double to_y = std::fabs((next_y - y) / dy);
        if (to_x < to_y) {  // the x boundary comes first
            px = next_x;
            py = py + dy * to_x;
            if (std::fabs(py - std::round(py)) < 8 * e) {
                py = next_y;
                return {next_x, next_y};
            }
            return {next_x, up ? next_y + 1 : next_y - 1};
        }
        px = px + dx * to_y;
        py = next_y;
        if (std::fabs(px - std::round(px)) < 8 * e) {
            px = next_x;
            return {next_x, next_y};
        }
        return {left ? next_x + 1 : next_x - 1, next_y};
    }
};

struct Walk {
    PixelLocation from, to;
};

TEST(CourseLongWalk, StepForStepEqualToPlainReimplementation) {
    const std::vector<Walk> walks = {
        {{0, 0}, {10005, 4669}},   // slope 7/15: corners missed by drift
        {{0, 0}, {10002, 10002}},  // exact diagonal
        {{0, 0}, {10002, 1}},      // near axis, about 1 : 10,000
        {{0, 0}, {1, 10002}},      // near axis, transposed
        {{12000, 9000}, {0, 0}},   // up and to the left
        {{0, 11000}, {10003, 0}},  // up and to the right
        {{5, 5}, {5, 12000}},      // straight down
    };
    for (const Walk& w : walks) {
        SCOPED_TRACE(::testing::Message()
                     << "walk (" << w.from.x << "," << w.from.y << ") -> (" << w.to.x << "," << w.to.y << ")");
        const Vec2 d = direction(w.from, w.to);
        Vec2 p{static_cast<double>(w.from.x), static_cast<double>(w.from.y)};
        PlainWalker plain{static_cast<double>(w.from.x), static_cast<double>(w.from.y), d.x, d.y};
        int n = 0;
        for (;;) {
            const PixelLocation a = step(p, d);
            const PixelLocation b = plain.next();
            ++n;
            ASSERT_EQ(a, b) << "cell at step " << n;
            ASSERT_EQ(p.x, plain.px) << "x at step " << n;
            ASSERT_EQ(p.y, plain.py) << "y at step " << n;
            if (w.to.adjacent_to(a)) break;
            ASSERT_LT(n, 40000) << "walk does not arrive";
        }
        EXPECT_GE(n, 10000) << "a long walk";
        // course_visible on an empty map agrees that the walk arrives.
        std::uint64_t steps = 0;
        EXPECT_TRUE(course_visible(
            w.from, w.to, [](int, int) { return false; }, &steps));
        EXPECT_EQ(steps, static_cast<std::uint64_t>(n));
    }
}

// The course walk starts at L's corner (0, 0); the line towards (10005, 4669) has
// slope 7/15 and passes the lattice corner (15 j, 7 j) for every j. A cell is on
// the line when the open line meets its interior: y * dx < (x + 1) * dy and
// x * dy < (y + 1) * dx. Each boundary crossing moves y by about d.y / d.x * 2e-8
// off the true line; the corner test tolerates 8e-8, so a few dozen crossings are
// enough to pass a corner on the wrong side.
TEST(CourseLongWalk, DriftPassesLatticeCornersOnTheWrongSide) {
    const PixelLocation from{0, 0}, to{10005, 4669};
    const Vec2 d = direction(from, to);
    Vec2 p{0, 0};
    int n = 0, first_off = -1, off = 0;
    for (;;) {
        const PixelLocation c = step(p, d);
        ++n;
        if (to.adjacent_to(c)) break;
        const std::int64_t x = c.x, y = c.y;
        const bool on_line = y * to.x < (x + 1) * to.y && x * to.y < (y + 1) * to.x;
        if (!on_line) {
            ++off;
            if (first_off < 0) first_off = n;
        }
    }
    const int corners = 10005 / 15 - 1;  // the ones strictly between the ends
    EXPECT_GT(first_off, 8) << "the first corners are still passed correctly";
    EXPECT_LT(first_off, 60) << "the drift defeats the corner test within a few dozen steps";
    EXPECT_GE(off, corners / 2) << "most later corners are passed on the wrong side";
    // Exact mode's counterpart, a 15,000-step centre line through 5,000 lattice
    // corners that never leaves its cells, is ExactLongWalk in exact_model_test.cpp.
}

}  // namespace
}  // namespace raycaster
