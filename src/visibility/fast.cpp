#include "visibility/fast.hpp"

#include <algorithm>
#include <cstdlib>

namespace raycaster::detail {
FastPredecessors fast_predecessors(PixelLocation light, PixelLocation pixel) {
    const std::int64_t dx = std::int64_t{pixel.x} - light.x;
    const std::int64_t dy = std::int64_t{pixel.y} - light.y;
    const std::int64_t adx = std::abs(dx);
    const std::int64_t ady = std::abs(dy);
    const int sx = dx < 0 ? -1 : 1;
    const int sy = dy < 0 ? -1 : 1;
    // In the dominant axis (x, say) the line reaches the previous column at a minor
    // offset of ady * (adx - 1) / adx = ady - ady / adx: with 0 < ady <= adx, between
    // rows `lead` = ady - 1 and ady from the light, `rem / adx` of the way, where
    // rem = ady * (adx - 1) - lead * adx = adx - ady; on the axis (ady == 0) it is
    // the row itself. No division. Both branches give the diagonal neighbour alone
    // when adx == ady (rem == 0), so the rule is symmetric under transposition as
    // well as mirroring.
    if (adx >= ady) {
        const std::int64_t lead = ady == 0 ? 0 : ady - 1;
        const std::int64_t rem = ady == 0 ? 0 : adx - ady;
        const int y = light.y + sy * static_cast<int>(lead);
        return {{pixel.x - sx, y}, {pixel.x - sx, rem == 0 ? y : y + sy}, rem, adx};
    }
    const std::int64_t lead = adx == 0 ? 0 : adx - 1;
    const std::int64_t rem = adx == 0 ? 0 : ady - adx;
    const int x = light.x + sx * static_cast<int>(lead);
    return {{x, pixel.y - sy}, {rem == 0 ? x : x + sx, pixel.y - sy}, rem, ady};
}

FastVisibility::FastVisibility(const ObstacleMap& obstacles, PixelLocation light, Box box, bool prune) {
    (void)prune;
    const Box around_light{light.x, light.y, light.x + 1, light.y + 1};
    field_ = box.unite(around_light).intersect(obstacles.bounds());
    value_.assign(static_cast<std::size_t>(field_.area()), 0);
    if (field_.empty()) return;
    const auto passed = [&](PixelLocation c) -> std::int64_t {
        if (c == light) return kOne;
        return obstacles.solid_unchecked(c.x, c.y) ? 0 : value_[index(c.x, c.y)];
    };
    // Rows outward from the light's row, each row outward from the light's column:
    // a predecessor is either in the same row nearer the light's column, or in the
    // row one nearer the light's row, so it is always decided first.
    const auto do_row = [&](int y) {
        const auto decide = [&](int x) {
            const PixelLocation c{x, y};
            if (c == light) {
                value_[index(x, y)] = kOne;
                return;
            }
            const FastPredecessors p = fast_predecessors(light, c);
            const std::int64_t a = passed(p.a), b = p.weight_b == 0 ? a : passed(p.b);
            // Equal values mix to themselves ((a * D + D / 2) / D = a): most cells,
            // away from shadow edges, need no division.
            const std::int64_t mixed =
                a == b ? a : (a * (p.denominator - p.weight_b) + b * p.weight_b + p.denominator / 2) / p.denominator;
            value_[index(x, y)] = static_cast<std::uint32_t>(mixed);
        };
        for (int x = light.x; x < field_.x1; ++x) decide(x);
        for (int x = light.x - 1; x >= field_.x0; --x) decide(x);
    };
    for (int y = light.y; y < field_.y1; ++y) do_row(y);
    for (int y = light.y - 1; y >= field_.y0; --y) do_row(y);
}

}  // namespace raycaster::detail
