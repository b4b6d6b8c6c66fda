// The three schedulers. Each lights the whole image through a Kernel and returns
// the shaded result; they differ only in how they share out the work.
#pragma once

#include <vector>

#include "kernel.hpp"

namespace raycaster::detail {

// Everything a scheduler needs, prepared once by the dispatcher (render.cpp).
struct RenderJob {
    const Kernel& kernel;
    Box image;
    const std::vector<PreparedLight>& lights;
    int max_threads = 1;
};

// `stats` receives the kernel counters, the thread count and the phase timings
// of light accumulation and shading.
Image run_sequential(const RenderJob& job, RenderStats& stats);
Image run_parallel_lights(const RenderJob& job, RenderStats& stats);
Image run_parallel_columns(const RenderJob& job, RenderStats& stats);

}  // namespace raycaster::detail
