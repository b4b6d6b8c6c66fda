// Fast visibility (issue 4): an approximation costing O(1) per pixel per light.
//
// Visibility spreads outward from the light as a fraction in fixed point. In the
// dominant axis of L->P, the centre-to-centre line crosses the previous column (or
// row) between two cells A and B; P receives the mix of what A and B pass on,
// weighted by where the line crosses (linear interpolation in integers). A cell
// passes on its own value when open, nothing when solid; L's own cell passes
// everything. P is lit when its value is at least one half. Cells are decided in an
// order in which A and B always come first, so each costs a few integer operations.
//
// Where it errs: interpolation blurs shadow edges a little more with every column,
// so far from an obstacle its shadow edge can be off by a pixel or more, and the
// shadow of a thin obstacle fades (falls below one half) far away. The accuracy
// study measures it (`timing --accuracy`, seed 1, five 96 x 64 scenes; the README
// has the numbers of a run): fast's mean absolute error is 4.00 (0-255, against
// exact + precise + 16 x 16 samples), the course model's 5.74, exact visibility's
// 2.53, and fast is the cheapest: cheaper than the course model and, there, closer
// to the truth, because the course walk's half-pixel offset and leaking 1-pixel
// walls cost more than the blur. Over the course's 400 x 400 large_dense.png the
// blur wins instead: light lost along narrow channels makes fast's error twice the
// course model's (README, "Accuracy modes").
//
// Same shape as the other strategies: built once per (light, box), then asked
// `visible(pixel, counts)`. The field covers the bounding box of the light and the
// box (every predecessor chain stays inside it), so the answer for a pixel never
// depends on which box, and therefore which engine or thread, asked.
#pragma once

#include <cstdint>
#include <vector>

#include "kernel.hpp"
#include "raycaster/light.hpp"
#include "visibility/exact.hpp"

namespace raycaster::detail {

// Where the line from `light` to `pixel` (pixel != light) crosses the previous
// column (or row): the two cells `a` and `b` on either side, and the weight of `b`
// in [0, denominator). Exposed for tests.
struct FastPredecessors {
    PixelLocation a;
    PixelLocation b;
    std::int64_t weight_b = 0;
    std::int64_t denominator = 1;
};
FastPredecessors fast_predecessors(PixelLocation light, PixelLocation pixel);

class FastVisibility {
public:
    // Decides every cell of the bounding box of `light` and `box` (clipped to the image).
    // `prune` is unused (the field is already O(1) per pixel) but part of the shared shape.
    // Precondition: `light` lies inside the image.
    FastVisibility(const ObstacleMap& obstacles, PixelLocation light, Box box, bool prune);

    // Precondition: `pixel` lies in the box given to the constructor.
    bool visible(PixelLocation pixel, VisibilityCounts& counts) const {
        (void)counts;
        return value_[index(pixel.x, pixel.y)] >= kOne / 2;
    }

private:
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y - field_.y0) * static_cast<std::size_t>(field_.x1 - field_.x0) +
               static_cast<std::size_t>(x - field_.x0);
    }

    static constexpr std::uint32_t kOne = 1u << 16;  // full visibility
    Box field_;
    std::vector<std::uint32_t> value_;  // per field cell: the fraction of the light reaching it, 0..kOne
};

}  // namespace raycaster::detail
