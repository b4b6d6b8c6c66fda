// The three schedulers. Each lights the whole image through a Kernel and returns
// the shaded result; they differ only in how they share out the work.
#pragma once

#include <functional>
#include <vector>

#include "engines/spans.hpp"
#include "kernel.hpp"

namespace raycaster::detail {

// Everything a scheduler needs, prepared once by the dispatcher (render.cpp).
struct RenderJob {
    const Kernel& kernel;
    // What every thread of the engine runs before it asks the kernel anything:
    // its share of building what the kernel reads (ObstacleMap::build), or empty.
    // Safe to run on any number of threads at once; each returns when all of it is
    // done.
    std::function<void()> prepare = {};
    Box image;
    const std::vector<PreparedLight>& lights;
    int max_threads = 1;
    int column_chunk = 0;  // see RenderOptions::column_chunk
    std::function<void(double)> progress = {};  // RenderOptions::progress (may be empty)
};

// The pixels each light can reach, in the kernel's terms.
inline std::vector<Box> reaches(const RenderJob& job) {
    std::vector<Box> boxes;
    boxes.reserve(job.lights.size());
    for (const PreparedLight& light : job.lights) boxes.push_back(job.kernel.reach(light));
    return boxes;
}

// The smallest box holding every light's reach: all that an accumulator needs to
// cover (the rest of the image receives nothing and shades to black).
inline Box reached_box(const std::vector<Box>& boxes) {
    Box all;
    for (const Box& b : boxes) all = all.unite(b);
    return all;
}

// Shades the pixels of `region` that some light reaches; the rest of `out` stays
// black, which is what zero illumination shades to.
inline void shade_reached(const RenderJob& job, const LightBuffer& buffer, const std::vector<Box>& boxes,
                          Box region, Image& out) {
    for_each_covered_run(boxes, region, [&](Box run) { job.kernel.shade(buffer, run, out); });
}

// `stats` receives the kernel counters, the thread count and the phase timings
// of light accumulation and shading.
Image run_sequential(const RenderJob& job, RenderStats& stats);
Image run_parallel_lights(const RenderJob& job, RenderStats& stats);
Image run_parallel_columns(const RenderJob& job, RenderStats& stats);

}  // namespace raycaster::detail
