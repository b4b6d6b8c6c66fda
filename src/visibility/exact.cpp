#include "visibility/exact.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace raycaster::detail {
namespace {

// GCC and Clang provide 128-bit integers; __extension__ keeps -Wpedantic quiet.
__extension__ typedef __int128 Wide;

std::int64_t floor_div(std::int64_t a, std::int64_t q) {
    const std::int64_t d = a / q;
    return (a % q != 0 && (a < 0) != (q < 0)) ? d - 1 : d;
}

bool blocks(const ObstacleMap& obstacles, std::int64_t cx, std::int64_t cy, PixelLocation own) {
    if (cx == own.x && cy == own.y) return false;
    if (cx < 0 || cy < 0 || cx >= obstacles.width() || cy >= obstacles.height()) return false;
    return obstacles.solid_unchecked(static_cast<int>(cx), static_cast<int>(cy));
}

}  // namespace

bool exact_segment_clear(const ObstacleMap& obstacles, SubPoint a, SubPoint b, std::int64_t q, PixelLocation own,
                         VisibilityCounts& counts) {
    ++counts.traversals;
    if (a == b) return true;  // the open segment is empty: it crosses nothing
    std::int64_t cx = floor_div(a.x, q);
    std::int64_t cy = floor_div(a.y, q);
    const std::int64_t ex = floor_div(b.x, q);
    const std::int64_t ey = floor_div(b.y, q);
    // a lies inside its cell, so the open segment starts in that cell's interior.
    if (blocks(obstacles, cx, cy, own)) return false;

    const std::int64_t dx = b.x - a.x;
    const std::int64_t dy = b.y - a.y;
    const int sx = dx < 0 ? -1 : 1;
    const int sy = dy < 0 ? -1 : 1;
    const Wide adx = dx < 0 ? -Wide{dx} : Wide{dx};
    const Wide ady = dy < 0 ? -Wide{dy} : Wide{dy};
    // Distance (in 1/q units, along each axis) from a to the next boundary the
    // segment crosses in that axis. The k-th crossing in x happens at parameter
    // t = (nx + (k - 1) q) / |dx|; comparing t_x with t_y by cross-multiplying keeps
    // the decision exact: tx = t_x |dx| |dy| and ty = t_y |dx| |dy| are integers, and
    // each step adds q |dy| (or q |dx|) to one of them.
    const Wide nx = sx > 0 ? Wide{(cx + 1) * q - a.x} : Wide{a.x - cx * q};
    const Wide ny = sy > 0 ? Wide{(cy + 1) * q - a.y} : Wide{a.y - cy * q};
    Wide tx = nx * ady;
    Wide ty = ny * adx;
    const Wide tx_step = Wide{q} * ady;
    const Wide ty_step = Wide{q} * adx;

    const std::uint64_t limit =
        static_cast<std::uint64_t>(std::max(ex - cx, cx - ex)) + static_cast<std::uint64_t>(std::max(ey - cy, cy - ey));
    std::uint64_t n = 0;
    while (cx != ex || cy != ey) {
        if (++n > limit) {
            throw std::logic_error("exact traversal did not arrive at cell (" + std::to_string(ex) + ", " +
                                   std::to_string(ey) + ")");
        }
        // An axis the segment does not move along is never crossed.
        const bool step_x = dx != 0 && (dy == 0 || tx <= ty);
        const bool step_y = dy != 0 && (dx == 0 || ty <= tx);  // both: exactly through a lattice corner
        if (step_x) cx += sx, tx += tx_step;
        if (step_y) cy += sy, ty += ty_step;
        ++counts.steps;
        if (blocks(obstacles, cx, cy, own)) return false;
    }
    return true;
}

bool exact_visible(const ObstacleMap& obstacles, PixelLocation light, PixelLocation pixel, VisibilityCounts& counts) {
    // Centres in half-pixel units: (2x + 1) / 2, never on a boundary (odd over q = 2).
    const SubPoint a{2 * std::int64_t{light.x} + 1, 2 * std::int64_t{light.y} + 1};
    const SubPoint b{2 * std::int64_t{pixel.x} + 1, 2 * std::int64_t{pixel.y} + 1};
    return exact_segment_clear(obstacles, a, b, 2, light, counts);
}


}  // namespace raycaster::detail
