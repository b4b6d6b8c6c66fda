// The course's walk (rules 6-8 of the model): the direction from one pixel to
// another, one step across a cell boundary, and the visibility test built on them.
//
// These are reproduced exactly, quirks included, because the course's reference
// images depend on them bit for bit. Keep the floating-point expressions as they
// are: the project compiles this code with -ffp-contract=off so that no
// multiply-add is fused.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "raycaster/light.hpp"

namespace raycaster {

// A position or direction in pixel units (double precision).
struct Vec2 {
    double x = 0.0;
    double y = 0.0;

    friend constexpr bool operator==(Vec2, Vec2) = default;
};

inline constexpr double kWalkEpsilon = 1e-8;

// Rule 6: the unit direction from pixel a to pixel b. On a shared row or column
// it is exactly axis-aligned; otherwise it is the angle between the two pixel
// centres, through atan2, cos and sin in double.
inline Vec2 direction(PixelLocation a, PixelLocation b) {
    if (a.x == b.x) return {0.0, b.y < a.y ? -1.0 : 1.0};
    if (a.y == b.y) return {b.x < a.x ? -1.0 : 1.0, 0.0};
    const double theta = std::atan2((b.y + 0.5) - (a.y + 0.5), (b.x + 0.5) - (a.x + 0.5));
    return {std::cos(theta), std::sin(theta)};
}

// |v - std::round(v)|, v's distance to the nearest integer, exactly, for |v| <
// 2^52, without std::round: on x86-64 without SSE4.1 that is a call into libm
// while floor is inline, and the walk asks up to three times a step (a walk step
// took 20-24 ns with the calls; see docs/performance.md). Both are exact: v -
// round(v) by Sterbenz's lemma (round(v) lies within a factor of two of v, or is
// 0), and so is f = a - floor(a) (floor(a) is 0 or within a factor of two of a);
// 1 - f is exact for f >= 1/2 and, where it is not, is above 1/2 > f.
inline double distance_to_integer(double v) {
    const double a = std::abs(v);
    const double f = a - std::floor(a);
    return f < 1.0 - f ? f : 1.0 - f;
}

// Rule 7: moves p to the next cell boundary along d and returns the cell entered.
// The nudge of 2 * epsilon off a boundary, the 8 * epsilon corner tolerance and
// the cells returned are the course's own.
inline PixelLocation step(Vec2& p, Vec2 d) {
    constexpr double eps = kWalkEpsilon;
    const double sx = d.x < 0 ? -1.0 : 1.0;
    const double sy = d.y < 0 ? -1.0 : 1.0;
    double ax = p.x;
    if (distance_to_integer(p.x) < eps) ax += sx * 2 * eps;
    double ay = p.y;
    if (distance_to_integer(p.y) < eps) ay += sy * 2 * eps;
    const double bxd = d.x < 0 ? std::floor(ax) : std::ceil(ax);
    const double byd = d.y < 0 ? std::floor(ay) : std::ceil(ay);
    const int bx = static_cast<int>(bxd);
    const int by = static_cast<int>(byd);
    const double gx = bx - ax;
    const double gy = by - ay;
    const int isx = static_cast<int>(sx);
    const int isy = static_cast<int>(sy);

    if (std::abs(d.x) < eps) {
        p.y = by;
        return {static_cast<int>(std::trunc(p.x)), by};
    }
    if (std::abs(d.y) < eps) {
        p.x = bx;
        return {bx, static_cast<int>(std::trunc(p.y))};
    }
    const double tx = std::abs(gx / d.x);
    const double ty = std::abs(gy / d.y);
    if (tx < ty) {
        p.x = bx;
        p.y += d.y * tx;
        if (distance_to_integer(p.y) < 8 * eps) {
            p.y = by;  // a lattice corner: the walk passes it diagonally
            return {bx, by};
        }
        return {bx, by - isy};
    }
    p.x += d.x * ty;
    p.y = by;
    if (distance_to_integer(p.x) < 8 * eps) {
        p.x = bx;
        return {bx, by};
    }
    return {bx - isx, by};
}

// Rule 8: whether the course's walk from light L reaches the 3x3 block around P
// before it meets a cell for which `is_obstacle(x, y)` is true.
//
// Course quirks kept on purpose: the walk starts at the integer corner of L's
// pixel, not its centre, so shadows sit half a pixel off the centre line; and it
// stops as soon as it enters the 3x3 block around P, so obstacles next to P
// never block. L's own cell is never tested.
//
// `steps`, when given, is increased by the number of steps taken.
template <class IsObstacle>
bool course_visible(PixelLocation light, PixelLocation pixel, IsObstacle&& is_obstacle,
                    std::uint64_t* steps = nullptr) {
    if (pixel.adjacent_to(light)) return true;
    const Vec2 d = direction(light, pixel);
    Vec2 p{static_cast<double>(light.x), static_cast<double>(light.y)};
    // Each step crosses one cell boundary towards P, so the walk reaches P's block
    // within |dx| + |dy| steps; the bound only turns a logic error into an exception.
    const std::uint64_t limit =
        2 * static_cast<std::uint64_t>(std::abs(pixel.x - light.x) + std::abs(pixel.y - light.y)) + 8;
    std::uint64_t n = 0;
    for (;;) {
        const PixelLocation cell = step(p, d);
        ++n;
        if (pixel.adjacent_to(cell)) break;
        if (n > limit) {
            throw std::logic_error("course walk from (" + std::to_string(light.x) + ", " +
                                   std::to_string(light.y) + ") to (" + std::to_string(pixel.x) + ", " +
                                   std::to_string(pixel.y) + ") did not arrive");
        }
        if (is_obstacle(cell.x, cell.y)) {
            if (steps) *steps += n;
            return false;
        }
    }
    if (steps) *steps += n;
    return true;
}

}  // namespace raycaster
