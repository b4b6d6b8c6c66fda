// Rules 6-8 of the model (walk.hpp, light.hpp): the direction between two pixels,
// one step of the course's walk, adjacency and visibility on hand-drawn grids.
//
// Each step case is worked through rule 7 by hand in its comment (EPS = 1e-8):
// a. the signs, b. the nudge off a boundary, c. the next boundaries and gaps,
// d. the axis branches, e./f. which boundary is nearer and the corner tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "raycaster/light.hpp"
#include "raycaster/walk.hpp"

namespace raycaster {
namespace {

// sqrt(1/2) = 0.70710678118654752...
constexpr double kHalfRoot2 = 0.70710678118654752440;
// cos/sin through atan2 are within a few ulp of the exact value.
constexpr double kTrig = 1e-15;

::testing::AssertionResult cell_is(PixelLocation actual, int x, int y) {
    if (actual == PixelLocation{x, y}) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "cell (" << actual.x << ", " << actual.y << "), expected (" << x
                                         << ", " << y << ")";
}

// ---- Rule 6: direction ----------------------------------------------------------

TEST(Direction, AxesAreExact) {
    const PixelLocation a{5, 5};
    // Same column: (0, -1) when b is above, (0, 1) when below.
    EXPECT_EQ(direction(a, {5, 2}), (Vec2{0.0, -1.0}));
    EXPECT_EQ(direction(a, {5, 9}), (Vec2{0.0, 1.0}));
    // Same row: (-1, 0) when b is to the left, (1, 0) to the right.
    EXPECT_EQ(direction(a, {1, 5}), (Vec2{-1.0, 0.0}));
    EXPECT_EQ(direction(a, {8, 5}), (Vec2{1.0, 0.0}));
    // a == b shares the column and b.y < a.y is false: (0, 1).
    EXPECT_EQ(direction(a, a), (Vec2{0.0, 1.0}));
}

TEST(Direction, DiagonalsAreHalfRootTwo) {
    // (5,5) -> (8,8): theta = atan2(3, 3) = pi/4: (sqrt(1/2), sqrt(1/2)); the other
    // three quadrants change the signs (y grows downwards).
    const PixelLocation a{5, 5};
    const struct {
        PixelLocation b;
        double x, y;
    } cases[] = {{{8, 8}, kHalfRoot2, kHalfRoot2},
                 {{2, 8}, -kHalfRoot2, kHalfRoot2},
                 {{2, 2}, -kHalfRoot2, -kHalfRoot2},
                 {{8, 2}, kHalfRoot2, -kHalfRoot2}};
    for (const auto& c : cases) {
        const Vec2 d = direction(a, c.b);
        EXPECT_NEAR(d.x, c.x, kTrig) << "to (" << c.b.x << ", " << c.b.y << ")";
        EXPECT_NEAR(d.y, c.y, kTrig) << "to (" << c.b.x << ", " << c.b.y << ")";
    }
}

TEST(Direction, GeneralAngleIsTheCentreToCentreUnitVector) {
    // (5,5) -> (9,8): the centres differ by (4, 3), length 5: (0.8, 0.6).
    Vec2 d = direction({5, 5}, {9, 8});
    EXPECT_NEAR(d.x, 0.8, kTrig);
    EXPECT_NEAR(d.y, 0.6, kTrig);
    // (5,5) -> (1,2): (-4, -3) / 5 = (-0.8, -0.6).
    d = direction({5, 5}, {1, 2});
    EXPECT_NEAR(d.x, -0.8, kTrig);
    EXPECT_NEAR(d.y, -0.6, kTrig);
    // (0,0) -> (4,2): (4, 2) / sqrt(20) = (0.894427190999916, 0.447213595499958).
    d = direction({0, 0}, {4, 2});
    EXPECT_NEAR(d.x, 2.0 / std::sqrt(5.0), kTrig);
    EXPECT_NEAR(d.y, 1.0 / std::sqrt(5.0), kTrig);
    // Always unit length.
    EXPECT_NEAR(d.x * d.x + d.y * d.y, 1.0, 1e-15);
}

// ---- Rule 7: step --------------------------------------------------------------

// The walk's nearness to a lattice line is |v - round(v)|, taken without
// std::round (distance_to_integer): the same double wherever it is asked, which is
// checked against std::round itself at integers and halves and a few ulps either
// side of them, at the tolerances' distances, at both signs and magnitudes up to
// 2^51, and at 200,000 random values.
TEST(DistanceToInteger, IsAbsVMinusRoundVEverywhere) {
    std::vector<double> values{0.0, -0.0, 0.5, -0.5, 1e-8, 8e-8, 2e-8, 1.0 - 1e-8, 3.0 + 8e-8, 0x1p51 + 0.5};
    for (const double base : {0.0, 1.0, 2.0, 3.0, 7.0, 255.0, 400.0, 511.0, 512.0, 1023.5, 4096.0, 8191.0,
                              65535.5, 0x1p31, 0x1p51}) {
        for (const double centre : {base, base + 0.5}) {
            double up = centre, down = centre;
            for (int k = 0; k < 8; ++k) {
                values.push_back(up);
                values.push_back(down);
                up = std::nextafter(up, INFINITY);
                down = std::nextafter(down, -INFINITY);
            }
            for (const double off : {1e-8, 2e-8, 8e-8, 1e-7, 0.25}) {
                values.push_back(centre + off);
                values.push_back(centre - off);
            }
        }
    }
    std::mt19937_64 rng(20261222);
    std::uniform_real_distribution<double> wide(-9000.0, 9000.0), unit(0.0, 1.0);
    for (int k = 0; k < 100000; ++k) {
        values.push_back(wide(rng));
        values.push_back(std::floor(wide(rng)) + (unit(rng) < 0.5 ? 1e-8 : -1e-8) * unit(rng));
    }
    for (const double v : values) {
        for (const double s : {v, -v}) {
            ASSERT_EQ(distance_to_integer(s), std::abs(s - std::round(s))) << std::hexfloat << s;
        }
    }
}

TEST(Step, PositiveXAxisFromACorner) {
    // p = (2, 3), d = (1, 0). a. sx = sy = +1 (d.y = 0 is not < 0).
    // b. p is on both lattice lines: ax = 2 + 2e-8, ay = 3 + 2e-8.
    // c. bx = ceil(ax) = 3, by = ceil(ay) = 4.
    // d. |d.x| = 1; |d.y| = 0 < EPS: p.x = 3, return (3, trunc(3)) = (3, 3).
    Vec2 p{2.0, 3.0};
    EXPECT_TRUE(cell_is(step(p, {1.0, 0.0}), 3, 3));
    EXPECT_EQ(p, (Vec2{3.0, 3.0}));
    // Again from (3, 3): (4, 3), p = (4, 3).
    EXPECT_TRUE(cell_is(step(p, {1.0, 0.0}), 4, 3));
    EXPECT_EQ(p, (Vec2{4.0, 3.0}));
}

TEST(Step, NegativeXAxisFromACorner) {
    // p = (2, 3), d = (-1, 0). a. sx = -1, sy = +1. b. ax = 2 - 2e-8.
    // c. bx = floor(ax) = 1. d. |d.y| < EPS: p.x = 1, return (1, trunc(3)) = (1, 3).
    Vec2 p{2.0, 3.0};
    EXPECT_TRUE(cell_is(step(p, {-1.0, 0.0}), 1, 3));
    EXPECT_EQ(p, (Vec2{1.0, 3.0}));
    EXPECT_TRUE(cell_is(step(p, {-1.0, 0.0}), 0, 3));
    EXPECT_EQ(p, (Vec2{0.0, 3.0}));
}

TEST(Step, PositiveYAxisFromACorner) {
    // p = (2, 3), d = (0, 1). ay = 3 + 2e-8, by = 4. d. |d.x| < EPS: p.y = 4,
    // return (trunc(2), 4) = (2, 4).
    Vec2 p{2.0, 3.0};
    EXPECT_TRUE(cell_is(step(p, {0.0, 1.0}), 2, 4));
    EXPECT_EQ(p, (Vec2{2.0, 4.0}));
}

TEST(Step, NegativeYAxisFromACorner) {
    // p = (2, 3), d = (0, -1). sy = -1: ay = 3 - 2e-8, by = floor(ay) = 2.
    // d. |d.x| < EPS: p.y = 2, return (trunc(2), 2) = (2, 2).
    Vec2 p{2.0, 3.0};
    EXPECT_TRUE(cell_is(step(p, {0.0, -1.0}), 2, 2));
    EXPECT_EQ(p, (Vec2{2.0, 2.0}));
}

TEST(Step, AxisFromASubPixelPositionKeepsTheTruncatedOtherCoordinate) {
    // p = (2.75, 3.5), d = (0, 1): ay = 3.5 (0.5 from the nearest integer), by = 4;
    // |d.x| < EPS: p.y = 4, return (trunc(2.75), 4) = (2, 4); p.x is untouched.
    Vec2 p{2.75, 3.5};
    EXPECT_TRUE(cell_is(step(p, {0.0, 1.0}), 2, 4));
    EXPECT_EQ(p, (Vec2{2.75, 4.0}));
    // p = (2.75, 3.5), d = (-1, 0): ax = 2.75, bx = floor = 2; |d.y| < EPS: p.x = 2,
    // return (2, trunc(3.5)) = (2, 3).
    p = {2.75, 3.5};
    EXPECT_TRUE(cell_is(step(p, {-1.0, 0.0}), 2, 3));
    EXPECT_EQ(p, (Vec2{2.0, 3.5}));
}

TEST(Step, NudgeOffABoundaryDecidesTheCellWhenMovingBack) {
    // p.x = 2 + 5e-9 is within EPS of 2. Moving left: ax = 2 + 5e-9 - 2e-8
    // = 1.999999985, bx = floor(ax) = 1 (without the nudge it would be 2):
    // p.x = 1, return (1, trunc(3.5)) = (1, 3).
    Vec2 p{2.0 + 5e-9, 3.5};
    EXPECT_TRUE(cell_is(step(p, {-1.0, 0.0}), 1, 3));
    EXPECT_EQ(p, (Vec2{1.0, 3.5}));
    // Moving right: ax = 2.000000025, bx = 3: (3, 3), p.x = 3.
    p = {2.0 + 5e-9, 3.5};
    EXPECT_TRUE(cell_is(step(p, {1.0, 0.0}), 3, 3));
    EXPECT_EQ(p, (Vec2{3.0, 3.5}));
}

TEST(Step, TinyComponentCountsAsAnAxis) {
    // d = (1e-9, 1): |d.x| < EPS, so it is the vertical branch even though d.x > 0.
    // p = (2.5, 3.25): by = ceil(3.25) = 4: p.y = 4, return (trunc(2.5), 4) = (2, 4).
    Vec2 p{2.5, 3.25};
    EXPECT_TRUE(cell_is(step(p, {1e-9, 1.0}), 2, 4));
    EXPECT_EQ(p, (Vec2{2.5, 4.0}));
}

TEST(Step, SubPixelStartCrossingARowBoundary) {
    // p = (2.25, 3.5), d = (0.8, 0.6). a. sx = sy = +1. b. no nudge (0.25 and 0.5
    // from integers). c. bx = 3, by = 4, gx = 0.75, gy = 0.5.
    // e. |gx/d.x| = 0.9375 is not < |gy/d.y| = 0.8333..., so f.: p.x = 2.25 + 0.8 *
    // 0.8333... = 2.91666..., p.y = 4; 2.9167 is 0.083 from 3, not a corner:
    // return (bx - sx, by) = (2, 4).
    Vec2 p{2.25, 3.5};
    EXPECT_TRUE(cell_is(step(p, {0.8, 0.6}), 2, 4));
    EXPECT_NEAR(p.x, 2.25 + 2.0 / 3.0, 1e-12);
    EXPECT_EQ(p.y, 4.0);
    // Next, from (2.91667, 4): ax = 2.91667, ay = 4 + 2e-8 (on a lattice line);
    // bx = 3, by = 5, gx = 0.08333, gy = 0.99999998. |gx/d.x| = 0.1042 < |gy/d.y| =
    // 1.667: e. p.x = 3, p.y = 4 + 0.6 * 0.1042 = 4.0625, not a corner:
    // return (bx, by - sy) = (3, 4).
    EXPECT_TRUE(cell_is(step(p, {0.8, 0.6}), 3, 4));
    EXPECT_EQ(p.x, 3.0);
    EXPECT_NEAR(p.y, 4.0625, 1e-12);
}

TEST(Step, NegativeDirectionCrossingARowBoundary) {
    // p = (5.5, 2.25), d = (-0.6, -0.8). a. sx = sy = -1. b. no nudge.
    // c. bx = floor(5.5) = 5, by = floor(2.25) = 2, gx = -0.5, gy = -0.25.
    // |gx/d.x| = 0.8333 is not < |gy/d.y| = 0.3125: f. p.x = 5.5 - 0.6 * 0.3125 =
    // 5.3125, p.y = 2; not a corner: return (bx - sx, by) = (5 + 1, 2) = (6, 2).
    // (In negative directions the course names the cell to the right of the
    // crossing: one of the quadrant differences of its walk.)
    Vec2 p{5.5, 2.25};
    EXPECT_TRUE(cell_is(step(p, {-0.6, -0.8}), 6, 2));
    EXPECT_NEAR(p.x, 5.3125, 1e-12);
    EXPECT_EQ(p.y, 2.0);
}

TEST(Step, NegativeDirectionCrossingAColumnBoundary) {
    // p = (5.25, 2.5), d = (-0.8, -0.6). bx = 5, by = 2, gx = -0.25, gy = -0.5.
    // |gx/d.x| = 0.3125 < |gy/d.y| = 0.8333: e. p.x = 5, p.y = 2.5 - 0.6 * 0.3125 =
    // 2.3125; not a corner: return (bx, by - sy) = (5, 2 + 1) = (5, 3).
    Vec2 p{5.25, 2.5};
    EXPECT_TRUE(cell_is(step(p, {-0.8, -0.6}), 5, 3));
    EXPECT_EQ(p.x, 5.0);
    EXPECT_NEAR(p.y, 2.3125, 1e-12);
}

TEST(Step, ThroughAnExactCornerDiagonally) {
    // p = (0.25, 0.4375), d = (0.8, 0.6): bx = by = 1, gx = 0.75, gy = 0.5625; both
    // gaps take t = 0.9375, so the ray meets the corner (1, 1). Whichever branch the
    // rounding of the two quotients picks, the other coordinate lands within 8 EPS
    // of 1 and is snapped: return (bx, by) = (1, 1), p = (1, 1) exactly.
    Vec2 p{0.25, 0.4375};
    EXPECT_TRUE(cell_is(step(p, {0.8, 0.6}), 1, 1));
    EXPECT_EQ(p, (Vec2{1.0, 1.0}));
}

TEST(Step, JustMissingACornerIsNotSnapped) {
    // p = (0.25, 0.437501): gy = 0.562499, |gy/d.y| = 0.9374983 < |gx/d.x| = 0.9375:
    // f. p.x = 0.25 + 0.8 * 0.9374983 = 0.99999867, 1.3e-6 from 1 (> 8 EPS):
    // return (bx - sx, by) = (0, 1), p = (0.99999867, 1).
    Vec2 p{0.25, 0.437501};
    EXPECT_TRUE(cell_is(step(p, {0.8, 0.6}), 0, 1));
    EXPECT_NEAR(p.x, 0.25 + 0.8 * (0.562499 / 0.6), 1e-12);
    EXPECT_EQ(p.y, 1.0);
}

TEST(Step, ProductIsRoundedBeforeTheAdditionAtTheCornerTolerance) {
    // Guards -ffp-contract=off: a fused multiply-add in `p.y += d.y * tx` changes
    // the cell returned here. p = (0.25, y0) with y0 = 0x1.bffffaa19c477p-2
    // (= 0.43749991999999998660), d = (0.8, 0.6) as doubles
    // (0.8 = 0.80000000000000004441, 0.6 = 0.59999999999999997780).
    //   c. bx = by = 1, gx = 0.75, gy = 1 - y0 = 0.56250008.
    //   tx = 0.75 / 0.8 = 0.93749999999999994796... rounds to 0.9375 exactly;
    //   ty = 0.56250008 / 0.6 = 0.9375001 > tx: e. p.x = 1, p.y = y0 + d.y * tx.
    //   d.y * tx = 0.5999999999999999778 * 0.9375 = 0.56249999999999997918, which
    //   rounds to 0.5625. y0 + 0.5625 = 0.99999991999999998660 exactly, halfway
    //   between the doubles 0.99999991999999993109 and 0.99999992000000004211;
    //   ties-to-even picks the latter. 1 - p.y = 7.99999999579e-8 < 8 EPS
    //   (= 8.0000000000000001674e-8): a corner, return (1, 1), p = (1, 1).
    //   Fused, the sum would be y0 + 0.56249999999999997918 = 0.99999991999999996578,
    //   rounding down to 0.99999991999999993109; 1 - p.y = 8.0000000069e-8 is not
    //   < 8 EPS, so it would return (1, 0) instead.
    // (The inputs pass through volatile so the compiler cannot fold the step.)
    volatile double y0 = 0x1.bffffaa19c477p-2;
    volatile double dx = 0.8, dy = 0.6;
    Vec2 p{0.25, y0};
    EXPECT_TRUE(cell_is(step(p, {dx, dy}), 1, 1));
    EXPECT_EQ(p, (Vec2{1.0, 1.0}));
}

TEST(Step, DiagonalsPassCornerToCorner) {
    // From (0, 0) towards +,+: ax = ay = 2e-8, bx = by = 1, equal gaps; the corner
    // tolerance snaps: (1, 1), p = (1, 1). (Whether libm's cos and sin of pi/4
    // differ in the last bit does not matter.)
    Vec2 p{0.0, 0.0};
    EXPECT_TRUE(cell_is(step(p, direction({0, 0}, {3, 3})), 1, 1));
    EXPECT_EQ(p, (Vec2{1.0, 1.0}));
    // From (3, 3) towards -,-: ax = ay = 3 - 2e-8, bx = by = floor = 2: (2, 2).
    p = {3.0, 3.0};
    EXPECT_TRUE(cell_is(step(p, {-kHalfRoot2, -kHalfRoot2}), 2, 2));
    EXPECT_EQ(p, (Vec2{2.0, 2.0}));
    // From (3, 3) towards +,-: ax = 3 + 2e-8 -> bx = 4; ay = 3 - 2e-8 -> by = 2: (4, 2).
    p = {3.0, 3.0};
    EXPECT_TRUE(cell_is(step(p, {kHalfRoot2, -kHalfRoot2}), 4, 2));
    EXPECT_EQ(p, (Vec2{4.0, 2.0}));
    // From (3, 3) towards -,+: bx = 2, by = 4: (2, 4).
    p = {3.0, 3.0};
    EXPECT_TRUE(cell_is(step(p, {-kHalfRoot2, kHalfRoot2}), 2, 4));
    EXPECT_EQ(p, (Vec2{2.0, 4.0}));
}

// The cells a rule-8 walk from `light` tests before it enters P's 3x3 block.
std::vector<PixelLocation> tested_cells(PixelLocation light, PixelLocation pixel) {
    std::vector<PixelLocation> cells;
    course_visible(light, pixel, [&](int x, int y) {
        cells.push_back({x, y});
        return false;
    });
    return cells;
}

TEST(Step, WalkAtAGeneralAngleFromTheCorner) {
    // L = (0, 0), P = (4, 2): d = (2, 1) / sqrt(5) = (0.8944, 0.4472); p = (0, 0).
    // 1. ax = ay = 2e-8, bx = by = 1, gaps 1 - 2e-8; |gx/d.x| = 1.118 < |gy/d.y| =
    //    2.236: p = (1, 0.5 - 1e-8), return (1, by - 1) = (1, 0). Not near P: tested.
    // 2. ax = 1 + 2e-8, ay = p.y, bx = 2, by = 1; gx = 1 - 2e-8, gy = 0.5 + 1e-8, so
    //    |gx/d.x| < |gy/d.y|: p.x = 2, p.y = 0.5 - 1e-8 + 0.5 (1 - 2e-8) = 1 - 2e-8,
    //    within 8 EPS of 1: a corner, return (2, 1), p = (2, 1). Tested.
    // 3. From (2, 1): bx = 3, by = 2, p = (3, 1.5 - 1e-8), return (3, 1): within one
    //    pixel of P, so the walk stops: P is lit unless (1, 0) or (2, 1) is solid.
    std::vector<PixelLocation> expected{{1, 0}, {2, 1}};
    EXPECT_EQ(tested_cells({0, 0}, {4, 2}), expected);
    // Back from L = (4, 2) to P = (0, 0): d = (-0.8944, -0.4472), p = (4, 2).
    // 1. ax = 4 - 2e-8, ay = 2 - 2e-8, bx = 3, by = 1; e. p = (3, 1.5 + 1e-8),
    //    return (3, by + 1) = (3, 2).
    // 2. bx = 2, by = 1, gx = -(1 - 2e-8), gy = -(0.5 + 1e-8): e. p.x = 2,
    //    p.y = 1 + 2e-8: a corner, (2, 1).
    // 3. From (2, 1): bx = 1, by = 0: e. p = (1, 0.5 + 1e-8), (1, 1): next to P.
    // So the way back tests (3, 2) and (2, 1): not the mirror image of (1, 0), (2, 1).
    expected = {{3, 2}, {2, 1}};
    EXPECT_EQ(tested_cells({4, 2}, {0, 0}), expected);
}

// ---- PixelLocation::adjacent_to ------------------------------------------------

TEST(Adjacency, AllEightNeighboursAndItself) {
    const PixelLocation p{5, 5};
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            EXPECT_TRUE(p.adjacent_to({5 + dx, 5 + dy})) << dx << ", " << dy;
            EXPECT_TRUE((PixelLocation{5 + dx, 5 + dy}).adjacent_to(p)) << dx << ", " << dy;
        }
    }
}

TEST(Adjacency, TwoApartIsNotAdjacent) {
    const PixelLocation p{5, 5};
    for (const PixelLocation q : {PixelLocation{7, 5}, PixelLocation{3, 5}, PixelLocation{5, 7},
                                  PixelLocation{5, 3}, PixelLocation{7, 7}, PixelLocation{3, 3},
                                  PixelLocation{6, 7}, PixelLocation{3, 4}, PixelLocation{-5, -5}}) {
        EXPECT_FALSE(p.adjacent_to(q)) << q.x << ", " << q.y;
        EXPECT_FALSE(q.adjacent_to(p)) << q.x << ", " << q.y;
    }
    // Near the origin, negative neighbours are still neighbours.
    EXPECT_TRUE((PixelLocation{0, 0}).adjacent_to({-1, -1}));
}

// ---- Rule 8: course_visible on hand-drawn grids -------------------------------

// A grid drawn as text rows: '#' is solid, anything else open. Cells outside the
// drawing are open (the walk never leaves the box spanned by L and P's block).
struct Grid {
    std::vector<std::string> rows;
    bool operator()(int x, int y) const {
        return y >= 0 && y < static_cast<int>(rows.size()) && x >= 0 &&
               x < static_cast<int>(rows[static_cast<std::size_t>(y)].size()) &&
               rows[static_cast<std::size_t>(y)][static_cast<std::size_t>(x)] == '#';
    }
};

TEST(Visibility, OnePixelWallRightBesidePDoesNotBlock) {
    // L = (0, 2), P = (3, 2), wall at x = 2 (the column next to P):
    //   .. #..
    // The walk along +x tests (1, 2), then enters (2, 2), which is in P's 3x3 block:
    // lit, although the centre-to-centre line crosses the wall (the course's quirk).
    const Grid wall{{"..#..", "..#..", "..#..", "..#..", "..#.."}};
    EXPECT_TRUE(course_visible({0, 2}, {3, 2}, wall));
    // One pixel further, P = (4, 2): (2, 2) is two away from P and solid: shadow.
    EXPECT_FALSE(course_visible({0, 2}, {4, 2}, wall));
}

TEST(Visibility, WallTwoAwayBlocksOnARow) {
    // 6 x 1 row, L = (0, 0), P = (3, 0). Steps enter (1, 0) then (2, 0) (next to P).
    // A wall at (1, 0) is two away from P: shadow. At (2, 0): lit.
    EXPECT_FALSE(course_visible({0, 0}, {3, 0}, Grid{{".#...."}}));
    EXPECT_TRUE(course_visible({0, 0}, {3, 0}, Grid{{"..#..."}}));
    // Walls behind the light or behind P are never reached.
    EXPECT_TRUE(course_visible({1, 0}, {4, 0}, Grid{{"#....#"}}));
}

TEST(Visibility, LightOnAnObstacleStillShines) {
    // The light's own cell is never tested: L = (0, 0) is solid, P = (4, 0) is lit.
    EXPECT_TRUE(course_visible({0, 0}, {4, 0}, Grid{{"#...."}}));
    // Even when everything but the path is solid, only the tested cells count:
    // along the row the walk tests (1, 0), (2, 0); they are open here.
    EXPECT_TRUE(course_visible({0, 0}, {4, 0}, Grid{{"#...#", "#####"}}));
}

TEST(Visibility, AdjacentPixelsAreAlwaysLit) {
    // P within one pixel of L: lit without a single step, whatever is solid.
    const auto all_solid = [](int, int) { return true; };
    for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
            EXPECT_TRUE(course_visible({3, 3}, {3 + dx, 3 + dy}, all_solid)) << dx << ", " << dy;
        }
    }
    // Two away, the first step already enters P's block: (3,3) -> (5,3) steps into
    // (4,3), next to P: still lit with everything solid.
    EXPECT_TRUE(course_visible({3, 3}, {5, 3}, all_solid));
    // Three away, the first cell entered, (4,3), is two from P = (6,3) and tested:
    // all solid -> shadow.
    EXPECT_FALSE(course_visible({3, 3}, {6, 3}, all_solid));
}

TEST(Visibility, DiagonalWalkTestsOnlyTheDiagonalCells) {
    // L = (0, 0), P = (4, 4): corner to corner, tests (1, 1) and (2, 2); (3, 3) is
    // next to P. So (1, 1) or (2, 2) blocks; (3, 3), (1, 0) and (0, 1) do not.
    EXPECT_FALSE(course_visible({0, 0}, {4, 4}, Grid{{".....", ".#...", ".....", ".....", "....."}}));
    EXPECT_FALSE(course_visible({0, 0}, {4, 4}, Grid{{".....", ".....", "..#..", ".....", "....."}}));
    EXPECT_TRUE(course_visible({0, 0}, {4, 4}, Grid{{".....", ".....", ".....", "...#.", "....."}}));
    EXPECT_TRUE(course_visible({0, 0}, {4, 4}, Grid{{".#...", "#....", ".....", ".....", "....."}}));
    // Back from (4, 4) to (0, 0): the steps enter (3, 3), (2, 2), then (1, 1), which
    // is next to P. Now (3, 3) blocks and (1, 1) does not: the walk is not symmetric.
    EXPECT_FALSE(course_visible({4, 4}, {0, 0}, Grid{{".....", ".....", ".....", "...#.", "....."}}));
    EXPECT_TRUE(course_visible({4, 4}, {0, 0}, Grid{{".....", ".#...", ".....", ".....", "....."}}));
}

TEST(Visibility, GeneralAngleBlockedOnlyByTheTestedCells) {
    // L = (0, 0), P = (4, 2): the walk tests (1, 0) and (2, 1) (Step.WalkAtAGeneralAngle...).
    // (1, 1) and (2, 0) lie beside the path and do not block.
    EXPECT_FALSE(course_visible({0, 0}, {4, 2}, Grid{{".#...", ".....", "....."}}));
    EXPECT_FALSE(course_visible({0, 0}, {4, 2}, Grid{{".....", "..#..", "....."}}));
    EXPECT_TRUE(course_visible({0, 0}, {4, 2}, Grid{{"..#..", ".#...", "....."}}));
}

TEST(Visibility, CountsSteps) {
    // L = (0, 0) -> P = (4, 2) takes three steps (the third enters P's block).
    std::uint64_t steps = 0;
    EXPECT_TRUE(course_visible({0, 0}, {4, 2}, Grid{{"....."}}, &steps));
    EXPECT_EQ(steps, 3u);
    // Blocked at the first step: one more step counted.
    EXPECT_FALSE(course_visible({0, 0}, {4, 2}, Grid{{".#..."}}, &steps));
    EXPECT_EQ(steps, 4u);
}

}  // namespace
}  // namespace raycaster
