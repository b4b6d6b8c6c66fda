// The kernel: what one light does to one box of pixels. It is the only place that
// decides what a pixel receives; the engines only choose boxes and threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "raycaster/render.hpp"

namespace raycaster::detail {

// An inclusive-exclusive pixel rectangle [x0, x1) x [y0, y1).
struct Box {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    constexpr bool empty() const { return x0 >= x1 || y0 >= y1; }
    constexpr std::int64_t area() const {
        return empty() ? 0 : std::int64_t{x1 - x0} * std::int64_t{y1 - y0};
    }
    constexpr Box intersect(Box o) const {
        return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    }
    // The smallest box holding both; an empty box is ignored.
    constexpr Box unite(Box o) const {
        if (empty()) return o;
        if (o.empty()) return *this;
        return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
    }
};

// The scene's obstacles, looked up by the kernel: a solid mask and a summed-area
// table of it, so that "is there any obstacle in this box" costs four reads.
class ObstacleMap {
public:
    explicit ObstacleMap(const Image& scene);

    int width() const { return width_; }
    int height() const { return height_; }
    Box bounds() const { return {0, 0, width_, height_}; }

    // Cells outside the image are open (the walk never needs them; see walk.hpp).
    bool solid(int x, int y) const {
        return x >= 0 && y >= 0 && x < width_ && y < height_ && solid_[index(x, y)] != 0;
    }
    bool solid_unchecked(int x, int y) const { return solid_[index(x, y)] != 0; }

    // True when no obstacle lies in `box` clipped to the image.
    bool clear(Box box) const;
    bool any() const { return count_ > 0; }

private:
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
    }
    std::uint32_t sum_at(int x, int y) const {  // obstacles in [0, x) x [0, y)
        return table_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_ + 1) +
                      static_cast<std::size_t>(x)];
    }

    int width_;
    int height_;
    std::uint64_t count_ = 0;
    std::vector<std::uint8_t> solid_;
    std::vector<std::uint32_t> table_;  // (width + 1) x (height + 1) prefix sums
};

// A light with what the kernel derives from it once per render.
struct PreparedLight {
    Light light;
    // The largest d^2 at which some channel of the contribution is still >= 1, or
    // -1 when the light contributes nothing anywhere. Exact: the contribution is
    // non-increasing in d^2, so every pixel farther away receives 0.
    std::int64_t max_d2 = -1;
    Box reach;  // the pixels within max_d2 of the light, clipped to the image
};

PreparedLight prepare_light(const Light& light, Box image);

// Light accumulated over a box: row-major, 8-bit saturating per channel.
class Accumulator {
public:
    Accumulator() = default;
    explicit Accumulator(Box box)
        : box_(box), pixels_(static_cast<std::size_t>(std::max<std::int64_t>(box.area(), 0))) {}

    Box box() const { return box_; }
    Color& at(int x, int y) {
        return pixels_[static_cast<std::size_t>(y - box_.y0) * static_cast<std::size_t>(box_.x1 - box_.x0) +
                       static_cast<std::size_t>(x - box_.x0)];
    }
    Color at(int x, int y) const { return const_cast<Accumulator*>(this)->at(x, y); }

    // Adds `other` into this accumulator over the overlap of the two boxes.
    void add(const Accumulator& other);

private:
    Box box_;
    std::vector<Color> pixels_;
};

// Adds what `light` gives to every pixel of `region` into `acc` (whose box must
// contain region ∩ light.reach when pruning, and region otherwise), counting into
// `stats`. With prune, pairs that cannot change the result are skipped exactly:
// beyond the light's reach, already white, or lit with no obstacle near their
// segment; without it every non-obstacle pair is walked.
void light_region(const ObstacleMap& obstacles, const PreparedLight& light, Box region, bool prune,
                  Accumulator& acc, RenderStats& stats);

// Rule 4 over `region`: output = shade(illumination, scene) for open pixels,
// black for obstacles.
void shade_region(const Image& scene, const ObstacleMap& obstacles, const Accumulator& acc, Box region,
                  Image& out);

// Adds b's counters into a (the timings and thread count are left alone).
void add_counts(RenderStats& a, const RenderStats& b);

}  // namespace raycaster::detail
