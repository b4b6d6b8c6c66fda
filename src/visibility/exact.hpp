// Exact visibility (issue 4): a light at L reaches P when the open segment between
// the centres of L's and P's pixels crosses the interior of no obstacle cell other
// than L's own. Touching a cell only at a corner or along an edge does not block.
//
// Integer arithmetic only: every decision compares products of integers, so the
// rule is symmetric under mirroring and transposition of the scene, and reciprocal
// (the segment P->L crosses the same cells as L->P). No floating point decides
// visibility here.
//
// This is the rule, pair by pair: the reference that the visibility sweep
// (sweep.hpp) is tested against and the unpruned path, and the sampled modes'
// test for segments between arbitrary sub-pixel points.
#pragma once

#include <cstdint>

#include "kernel.hpp"
#include "raycaster/light.hpp"

namespace raycaster::detail {

// What a visibility strategy did, for RenderStats.
struct VisibilityCounts {
    std::uint64_t shortcuts = 0;   // pairs decided without a traversal (no obstacle near the segment)
    std::uint64_t traversals = 0;  // segments traversed cell by cell
    std::uint64_t steps = 0;       // cells entered by those traversals
};

// A point in units of 1/q pixel: (x / q, y / q) in pixel coordinates, where the
// pixel (cx, cy) covers [cx, cx + 1) x [cy, cy + 1).
struct SubPoint {
    std::int64_t x = 0;
    std::int64_t y = 0;
    friend constexpr bool operator==(SubPoint, SubPoint) = default;
};

// True when the open segment a-b crosses the interior of no solid cell other than
// `own` (cells outside the image are open). Both points are in units of 1/q pixel.
// Preconditions: q >= 2; no coordinate of a or b is a multiple of q (each point lies
// inside a cell, never on a cell boundary); |coordinates| < 2^62 (so differences fit
// in 64 bits; the cross products are formed in 128 bits).
// Throws std::logic_error only if the traversal fails to arrive (a bug, not an input).
bool exact_segment_clear(const ObstacleMap& obstacles, SubPoint a, SubPoint b, std::int64_t q, PixelLocation own,
                         VisibilityCounts& counts);

// The centre-to-centre rule for one pair. Pixels need not be inside the image.
bool exact_visible(const ObstacleMap& obstacles, PixelLocation light, PixelLocation pixel, VisibilityCounts& counts);


}  // namespace raycaster::detail
