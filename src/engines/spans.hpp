// Which pixels of a region any light reaches, as runs along rows: the engines
// shade only those, since a pixel no light reaches has no illumination and stays
// black. Pure arithmetic, tested without threads.
#pragma once

#include <algorithm>
#include <vector>

#include "kernel.hpp"

namespace raycaster::detail {

// Calls fn(Box) once for each maximal run of pixels of `region` in a row that lies
// inside at least one of `boxes`: each run is a box one pixel high. Runs come in
// row order, left to right, and never overlap.
template <class Fn>
void for_each_covered_run(const std::vector<Box>& boxes, Box region, Fn&& fn) {
    std::vector<Box> clipped;
    for (const Box& b : boxes) {
        const Box c = b.intersect(region);
        if (!c.empty()) clipped.push_back(c);
    }
    std::vector<std::pair<int, int>> spans;
    for (int y = region.y0; y < region.y1; ++y) {
        spans.clear();
        for (const Box& b : clipped) {
            if (y >= b.y0 && y < b.y1) spans.emplace_back(b.x0, b.x1);
        }
        std::sort(spans.begin(), spans.end());
        for (std::size_t i = 0; i < spans.size();) {
            int x0 = spans[i].first, x1 = spans[i].second;
            for (++i; i < spans.size() && spans[i].first <= x1; ++i) x1 = std::max(x1, spans[i].second);
            fn(Box{x0, y, x1, y + 1});
        }
    }
}

}  // namespace raycaster::detail
