// The baseline: no threading code at all.
#include <chrono>

#include "engines/engines.hpp"

namespace raycaster::detail {

Image run_sequential(const RenderJob& job, RenderStats& stats) {
    using clock = std::chrono::steady_clock;
    const Box image = job.obstacles.bounds();
    const auto t0 = clock::now();
    Accumulator acc(image);
    for (const PreparedLight& light : job.lights) light_region(job.obstacles, light, image, job.prune, acc, stats);
    const auto t1 = clock::now();
    Image out(image.x1, image.y1);
    shade_region(job.scene, job.obstacles, acc, image, out);
    const auto t2 = clock::now();
    stats.threads = 0;
    stats.light_seconds = std::chrono::duration<double>(t1 - t0).count();
    stats.shade_seconds = std::chrono::duration<double>(t2 - t1).count();
    return out;
}

}  // namespace raycaster::detail
