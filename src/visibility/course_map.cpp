#include "visibility/course_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace raycaster::detail {
namespace {

// Slack for the floating-point angle parameter (exact to ~1e-16) and distances:
// a decision closer than this to a boundary is left to the walk.
constexpr double kAngleMargin = 1e-9;
constexpr double kDistanceSlack = 1e-9;
constexpr float kInfinity = std::numeric_limits<float>::infinity();
// At most this many bins per quadrant (8 bytes each): enough to separate rays
// to pixels 2,000 apart.
constexpr int kMaxBins = 1 << 15;

// The largest float not above v, and the smallest float not below it.
float round_down(double v) {
    const float f = static_cast<float>(v);
    return static_cast<double>(f) > v ? std::nextafter(f, 0.0f) : f;
}
float round_up(double v) {
    const float f = static_cast<float>(v);
    return static_cast<double>(f) < v ? std::nextafter(f, kInfinity) : f;
}

int quadrant_index(int sx, int sy) { return (sx < 0 ? 1 : 0) + (sy < 0 ? 2 : 0); }

}  // namespace

CourseShadowMap::CourseShadowMap(const ObstacleMap& obstacles, PixelLocation light, Box receivers)
    : obstacles_(obstacles), light_(light) {
    const Box targets = receivers.intersect(obstacles.bounds());
    if (targets.empty()) return;
    // Rays to these receivers only pass through cells in the box spanned by the
    // light and the receivers, grown by one; nothing outside it is read.
    const Box cells = targets.unite(Box{light.x, light.y, light.x + 1, light.y + 1});
    const Box area = Box{cells.x0 - 1, cells.y0 - 1, cells.x1 + 1, cells.y1 + 1}.intersect(obstacles.bounds());

    left_ = light.x - 1;
    while (left_ >= area.x0 && !obstacles.solid_unchecked(left_, light.y)) --left_;
    right_ = light.x + 1;
    while (right_ < area.x1 && !obstacles.solid_unchecked(right_, light.y)) ++right_;
    up_ = light.y - 1;
    while (up_ >= area.y0 && !obstacles.solid_unchecked(light.x, up_)) --up_;
    down_ = light.y + 1;
    while (down_ < area.y1 && !obstacles.solid_unchecked(light.x, down_)) ++down_;

    const int reach = std::max({light.x - area.x0, area.x1 - light.x, light.y - area.y0, area.y1 - light.y});
    bins_ = static_cast<int>(std::clamp<std::int64_t>(std::int64_t{16} * reach, 64, kMaxBins));
    for (Quadrant& q : quadrants_) {
        q.first_touch2.assign(static_cast<std::size_t>(bins_), kInfinity);
        q.blocked2.assign(static_cast<std::size_t>(bins_), kInfinity);
    }
    obstacles.for_each_boundary(area, [&](int x, int y) {
        if (x != light.x || y != light.y) enter_cell(x, y);
    });
    // The light's own cell counts as open even when it is solid, so its solid
    // neighbours may be the first obstacle a ray meets.
    if (obstacles.solid(light.x, light.y)) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const int x = light.x + dx, y = light.y + dy;
                if ((dx != 0 || dy != 0) && obstacles.solid(x, y) && !obstacles.boundary(x, y)) enter_cell(x, y);
            }
        }
    }
}

void CourseShadowMap::enter_cell(int cx, int cy) {
    ++cells_;
    const double n = bins_;
    for (int sx : {1, -1}) {
        for (int sy : {1, -1}) {
            // Local coordinates: the quadrant's apex A at the origin, the quadrant's
            // rays going into u > 0, v > 0.
            const int ax = light_.x + (sx < 0 ? 1 : 0);
            const int ay = light_.y + (sy < 0 ? 1 : 0);
            const int u0 = sx > 0 ? cx - ax : ax - (cx + 1);
            const int v0 = sy > 0 ? cy - ay : ay - (cy + 1);
            const int u1 = u0 + 1, v1 = v0 + 1;
            if (u1 <= 0 || v1 <= 0) continue;  // the cell does not reach into this quadrant
            // A ray of this quadrant reaches the cell from its back: just before
            // its first touch it is in the cell behind on x, behind on y or behind
            // on both. With all three solid (and none the light's own), some other
            // obstacle was touched first, so this cell bounds nothing here.
            const auto open = [&](int x, int y) {
                return (x == light_.x && y == light_.y) || !obstacles_.solid(x, y);
            };
            if (!open(cx - sx, cy) && !open(cx, cy - sy) && !open(cx - sx, cy - sy)) continue;
            const double uc = std::max(u0, 0), vc = std::max(v0, 0);
            // The angle parameter t = v / (u + v) grows with v and falls with u, so
            // the clipped square spans [t(u1, vc), t(uc, v1)].
            const double tmin = vc / (u1 + vc);
            const double tmax = v1 / (uc + v1);
            const float near2 = round_down(uc * uc + vc * vc);
            const float far2 = round_up(static_cast<double>(u1) * u1 + static_cast<double>(v1) * v1);
            Quadrant& q = quadrants_[quadrant_index(sx, sy)];

            const int t0 = std::max(0, static_cast<int>(std::floor((tmin - kAngleMargin) * n)));
            const int t1 = std::min(bins_ - 1, static_cast<int>(std::floor((tmax + kAngleMargin) * n)));
            for (int b = t0; b <= t1; ++b) q.first_touch2[b] = std::min(q.first_touch2[b], near2);

            const int b0 = std::max(0, static_cast<int>(std::ceil((tmin + kAngleMargin) * n)));
            const int b1 = std::min(bins_, static_cast<int>(std::floor((tmax - kAngleMargin) * n)));
            for (int b = b0; b < b1; ++b) q.blocked2[b] = std::min(q.blocked2[b], far2);
        }
    }
}

Verdict CourseShadowMap::decide(PixelLocation p) const {
    const int dx = p.x - light_.x;
    const int dy = p.y - light_.y;
    if (dx == 0 || dy == 0) {
        // The walk tests the straight run of cells from L's neighbour up to, not
        // including, P's 3x3 block: e.g. x in [L.x + 1, P.x - 2] going right.
        bool blocked;
        if (dx == 0) {
            blocked = dy > 0 ? down_ <= p.y - 2 : up_ >= p.y + 2;
        } else {
            blocked = dx > 0 ? right_ <= p.x - 2 : left_ >= p.x + 2;
        }
        return blocked ? Verdict::shadowed : Verdict::lit;
    }
    if (bins_ == 0) return Verdict::unknown;
    const double u = std::abs(dx), v = std::abs(dy);
    const double m = std::max(u, v);
    const double len2 = u * u + v * v;
    const double entry = 1.0 - 1.0 / m;
    const double entry2 = len2 * entry * entry;  // squared distance from A to where the ray enters R
    const int b = std::min(bins_ - 1, static_cast<int>(v / (u + v) * bins_));
    const Quadrant& q = quadrants_[quadrant_index(dx, dy)];
    if (entry2 * (1 + kDistanceSlack) + kDistanceSlack < q.first_touch2[b]) return Verdict::lit;
    if (q.blocked2[b] * (1 + kDistanceSlack) + kDistanceSlack < entry2) return Verdict::shadowed;
    return Verdict::unknown;
}

}  // namespace raycaster::detail
