// A per-light shadow map that decides the course walk's verdict for most pixels
// without walking, and says "unknown" where only the walk itself can tell.
//
// Why it is exact. Away from the light's row and column, the cells the course
// walk tests are those whose interior is crossed by the segment between the
// lattice points A = L + s and B = P + s (s is 1 on each axis along which the
// walk goes in the negative direction, else 0), plus, where the segment passes
// exactly through a lattice corner, possibly one of the side cells touching that
// corner. L's own cell is never tested, and the walk stops as soon as it enters
// the 3x3 block around P; since that block is convex, it tests exactly the cells
// met before the segment enters the square R = [P-1, P+2]^2, which happens at
// distance |B - A| * (1 - 1/max(|dx|, |dy|)) from A (B sits one unit inside R on
// both axes, on the side facing A). So, for a ray to P:
//   - if every obstacle square the ray even touches lies farther from A than that
//     entry distance, no tested cell is solid: lit;
//   - if the ray passes through the interior of an obstacle cell entirely closer
//     to A than the entry distance, that cell is tested (it is crossed, not merely
//     touched), so the walk stops there: shadowed.
// Both facts are recorded per angular bin around A, conservatively: for each bin
// the nearest distance of any obstacle square touching the bin, and the nearest
// far-corner distance of any obstacle cell whose interior spans the whole bin.
// Rays near a bin's edge of a decision, or grazing a corner, come out "unknown"
// and are walked. Only obstacle cells with an open 8-neighbour can be the first
// obstacle a ray meets, so only those are entered into the map.
//
// On the light's own row or column the walk is the straight run of cells between
// L and P's block, answered exactly from the nearest obstacle on each side of L.
#pragma once

#include <cstdint>
#include <vector>

#include "kernel.hpp"

namespace raycaster::detail {

enum class Verdict : std::uint8_t { lit, shadowed, unknown };

class CourseShadowMap {
public:
    // A map for rays from `light` to the pixels of `receivers` (clipped to the
    // image). `light` must lie in the image. Reads obstacles only in the box
    // spanned by the light and the receivers, grown by two pixels.
    CourseShadowMap(const ObstacleMap& obstacles, PixelLocation light, Box receivers);

    // The course walk's verdict for pixel p (one of the receivers, not adjacent
    // to the light), or Verdict::unknown when only the walk can tell.
    Verdict decide(PixelLocation p) const;

    // Obstacle cells entered into the map (for statistics).
    std::uint64_t cells() const { return cells_; }

private:
    struct Quadrant {
        // Squared distances, stored as float to halve the map's memory and rounded
        // the safe way: first_touch2 down, blocked2 up.
        std::vector<float> first_touch2;  // per bin: the nearest obstacle touching it
        std::vector<float> blocked2;      // per bin: the far corner of the nearest cell spanning it
    };

    void enter_cell(int cx, int cy);

    const ObstacleMap& obstacles_;
    PixelLocation light_;
    int bins_ = 0;
    Quadrant quadrants_[4];  // index: (dx < 0) + 2 * (dy < 0)
    std::uint64_t cells_ = 0;
    // The nearest solid cell on each side of L along its row and column (L itself
    // excluded), or a sentinel just beyond the scanned area.
    int left_ = 0, right_ = 0, up_ = 0, down_ = 0;
};

}  // namespace raycaster::detail
