// Analytic coverage (issue 14): for one point light L, the exact fraction f of
// each pixel's unit square whose points see L's centre (the open segment from L's
// centre to the point crosses no obstacle interior other than L's own cell; corner
// touches do not block).
//
// The geometry. Use the visibility sweep's local coordinates (sweep.hpp): L's
// centre at the origin, an octant in which pixel (i, j), 0 <= j <= i, covers the
// square [i - 1/2, i + 1/2] x [j - 1/2, j + 1/2], and slopes s = minor / major.
// Every ray from L that meets the square enters it through its near edge (major
// = i - 1/2) or, for j >= 1, through its bottom edge (minor = j - 1/2) after
// crossing cell (i, j - 1) and no other cell of column i. Once inside, it stays in
// the open pixel until it leaves. So along each ray the chord through the square
// is lit as a whole or shadowed as a whole, and the chord of slope s is lit
// exactly when
//   (a) s lies in one of the sweep's lit windows at step i (the slopes that no
//       cell of the columns 1 .. i - 1 blocks: the exact sweep, lag 1), and
//   (b) s >= (2j - 1) / (2i - 1) (it enters through the near edge) or cell
//       (i, j - 1) is open.
// Hence f = sum over the lit slope intervals [a, b] of A(b) - A(a), where A(s) is
// the area of the part of the square below the ray of slope s. The octant's part
// of the square is its slopes within [0, 1]; a pixel on the light's row or column
// (j = 0) or on a diagonal (j = i) is split by that ray into two halves of area
// exactly 1/2, one for each of the two octants that share it, and its f is the
// sum of the two parts.
//
// What is decided in integers. Window ends are rationals n / d with small
// integers; which pixels a window holds wholly, touches, or misses, and whether
// cell (i, j - 1) cuts a pixel, are cross-multiplications in 64-bit integers, as
// in the sweep. A pixel whose part lies wholly inside one window (and is not cut
// by (i, j - 1)) is fully lit, f = 1 exactly; one whose part meets no window in
// more than a point is fully shadowed, f = 0 exactly. Only the pixels that a
// window end (a shadow edge) or a solid cell below them cuts are partial.
//
// The error bound. For a partial pixel, every A(n / d) is a rational
// (P^2 - Q^2 + 4 d R) / (8 d n) with 0 <= P, Q <= 2d and 0 <= R <= 2n, formed
// exactly in 64-bit integers and divided once; numerator and denominator stay
// below 2^53 while d < 2^24 (images below 8 million pixels across), so each A is
// correctly rounded, |error| <= 2^-53. A part is the sum over its m lit slope
// intervals of (A(b) - A(a)), every term and partial sum in [0, 1]: at most 3m
// roundings of at most 2^-53 each, and a pixel shared by two octants adds one
// more. So |f - f_exact| <= (3m + 1) 2^-53, where m is the number of lit
// intervals that meet the pixel (m = 1 or 2 for a pixel one shadow edge
// crosses: below 1e-15), far below precise shading's step (2^-32 of one 8-bit
// unit). Exact rational sums would need denominators that multiply the
// intervals' 8 d n, beyond 128 bits after a few intervals, so double with this
// bound is the implementation.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "kernel.hpp"
#include "visibility/sweep.hpp"

namespace raycaster::detail {

// The area of the part of the square [i - 1/2, i + 1/2] x [j - 1/2, j + 1/2]
// (i >= 1, j >= 0) below the line v = (n / d) u through the origin, for
// 0 <= n and d > 0: exact rational arithmetic, one rounding to double.
inline double area_below(std::int64_t i, std::int64_t j, std::int64_t n, std::int64_t d) {
    // The line's height above the square's bottom edge, h(u) = s u - (j - 1/2), in
    // units of 1 / (2d): N0 at the near edge u = i - 1/2, N1 = N0 + 2n at the far
    // edge. The column of the square at u is covered below the line by clamp(h, 0, 1),
    // and the area is (1 / s) times the integral of clamp(t, 0, 1) over [h(u0), h(u1)].
    if (n == 0) return j == 0 ? 0.5 : 0.0;  // the line v = 0: the square's lower half, or none of it
    const std::int64_t two_d = 2 * d;
    const std::int64_t n0 = n * (2 * i - 1) - d * (2 * j - 1);
    const std::int64_t n1 = n0 + 2 * n;
    const std::int64_t p = std::min(n1, two_d);  // where t leaves [0, 1] (or the far edge)
    const std::int64_t q = std::max(n0, std::int64_t{0});
    const std::int64_t ramp = p > q ? p * p - q * q : 0;                            // t in [0, 1]: t^2 / 2
    const std::int64_t flat = std::max<std::int64_t>(0, n1 - std::max(n0, two_d));  // t > 1: 1 each
    return static_cast<double>(ramp + 4 * d * flat) / static_cast<double>(8 * d * n);
}

// A pixel that a shadow edge crosses, with its lit fraction 0 < f < 1.
struct PartialPixel {
    int x = 0;
    int y = 0;
    double f = 0;
};

// One light's coverage over a box: the pixels wholly lit, and the partial ones.
struct CoverageMap {
    VisibilityMask full;                // f = 1 (solid pixels may be set: they shade to black)
    std::vector<PartialPixel> partial;  // open pixels only, each once, grouped by row (box.y0 first)
    std::vector<std::uint32_t> row_start;  // partial[row_start[y - y0] .. row_start[y - y0 + 1]) is row y

    // Calls fn(x, y, f) for the partial pixels inside `region`, row by row (within
    // a row in a fixed order, not necessarily by x). Only the rows' own pixels are
    // visited: a region of many rows with few partial pixels costs what they cost.
    template <class Fn>
    void for_each_partial(Box region, Fn&& fn) const;
};

// The coverage of the pixels of `targets` (clipped to the image) within squared
// distance max_d2 (>= 0) of `light`, under exact visibility. Pixels farther away
// are in neither list. Reads obstacles only inside the box spanned by the light
// and the targets, grown by one pixel. Precondition: `light` lies in the image.
CoverageMap sweep_coverage(const ObstacleMap& obstacles, PixelLocation light, Box targets, std::int64_t max_d2,
                           SweepCounts& counts);

template <class Fn>
void CoverageMap::for_each_partial(Box region, Fn&& fn) const {
    const Box box = full.box();
    const int y0 = std::max(region.y0, box.y0), y1 = std::min(region.y1, box.y1);
    if (y0 >= y1 || row_start.empty()) return;
    // The rows' pixels lie together, in row order.
    const std::uint32_t end = row_start[static_cast<std::size_t>(y1 - box.y0)];
    for (std::uint32_t k = row_start[static_cast<std::size_t>(y0 - box.y0)]; k < end; ++k) {
        const PartialPixel& p = partial[k];
        if (p.x >= region.x0 && p.x < region.x1) fn(p.x, p.y, p.f);
    }
}

}  // namespace raycaster::detail
