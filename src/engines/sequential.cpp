// The baseline: no threading code at all.
#include <chrono>

#include "engines/engines.hpp"

namespace raycaster::detail {

Image run_sequential(const RenderJob& job, RenderStats& stats) {
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    if (job.prepare) job.prepare();
    const std::vector<Box> boxes = reaches(job);
    Image out(job.image.x1, job.image.y1);
    const auto buffer = job.kernel.make_buffer(reached_box(boxes), out, Summing::in_output);
    // Progress: each light one piece, the shading pass the last.
    const double pieces = static_cast<double>(job.lights.size() + 1);
    double done = 0;
    for (const PreparedLight& light : job.lights) {
        job.kernel.light(light, job.image, *buffer, stats);
        if (job.progress) job.progress(++done / pieces);
    }
    const auto t1 = clock::now();
    shade_reached(job, *buffer, boxes, job.image, out);
    if (job.progress) job.progress(1.0);
    const auto t2 = clock::now();
    stats.threads = 0;
    stats.light_seconds = std::chrono::duration<double>(t1 - t0).count();
    stats.shade_seconds = std::chrono::duration<double>(t2 - t1).count();
    return out;
}

}  // namespace raycaster::detail
