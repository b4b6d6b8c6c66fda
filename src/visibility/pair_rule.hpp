// The visibility rule itself, one (light, pixel) pair at a time: the course walk
// (walk.hpp, rules 7-8) or the exact traversal (exact.hpp), with no sweep. It is
// the kernel's reference path (--no-prune), and what the sweep is tested
// against; the one place that picks a per-pair rule for a Visibility.
#pragma once

#include <cstdint>

#include "kernel.hpp"
#include "raycaster/render.hpp"
#include "raycaster/walk.hpp"
#include "visibility/exact.hpp"

namespace raycaster::detail {

class PairRule {
public:
    PairRule(const ObstacleMap& obstacles, PixelLocation light, Visibility visibility)
        : obstacles_(obstacles), light_(light), visibility_(visibility) {}

    // Whether the light reaches `pixel` (an open pixel), counting into `counts`:
    // course walks and exact traversals as traversals, the cells they enter as
    // steps, and the course's pixels next to the light (rule 7, lit without a walk)
    // as adjacent.
    bool visible(PixelLocation pixel, VisibilityCounts& counts, std::uint64_t& adjacent) const {
        if (visibility_ == Visibility::exact) return exact_visible(obstacles_, light_, pixel, counts);
        if (pixel.adjacent_to(light_)) {
            ++adjacent;
            return true;
        }
        ++counts.traversals;
        const auto solid = [this](int x, int y) { return obstacles_.solid(x, y); };
        return course_visible(light_, pixel, solid, &counts.steps);
    }

private:
    const ObstacleMap& obstacles_;
    PixelLocation light_;
    Visibility visibility_;
};

}  // namespace raycaster::detail
