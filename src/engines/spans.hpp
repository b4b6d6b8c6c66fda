// Which pixels of a region any light reaches, as boxes of runs along rows: the engines
// shade only those, since a pixel no light reaches has no illumination and stays
// black. Pure arithmetic, tested without threads.
#pragma once

#include <algorithm>
#include <vector>

#include "kernel.hpp"

namespace raycaster::detail {

// Calls fn(Box) for disjoint boxes that together cover exactly the pixels of
// `region` inside at least one of `boxes`: the rows between two consecutive box
// edges (a band) are covered alike, so each band gives its maximal runs as boxes
// as tall as the band. Bands come top to bottom, runs left to right.
template <class Fn>
void for_each_covered_run(const std::vector<Box>& boxes, Box region, Fn&& fn) {
    std::vector<Box> clipped;
    std::vector<int> edges;
    for (const Box& b : boxes) {
        const Box c = b.intersect(region);
        if (c.empty()) continue;
        clipped.push_back(c);
        edges.push_back(c.y0);
        edges.push_back(c.y1);
    }
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    std::vector<std::pair<int, int>> spans;
    for (std::size_t e = 0; e + 1 < edges.size(); ++e) {
        const int y0 = edges[e], y1 = edges[e + 1];
        spans.clear();
        for (const Box& b : clipped) {
            if (b.y0 <= y0 && y1 <= b.y1) spans.emplace_back(b.x0, b.x1);
        }
        std::sort(spans.begin(), spans.end());
        for (std::size_t i = 0; i < spans.size();) {
            int x0 = spans[i].first, x1 = spans[i].second;
            for (++i; i < spans.size() && spans[i].first <= x1; ++i) x1 = std::max(x1, spans[i].second);
            fn(Box{x0, y0, x1, y1});
        }
    }
}

}  // namespace raycaster::detail
