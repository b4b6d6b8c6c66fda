// Column-parallel: each thread takes a contiguous block of columns, lights it
// from every light into its own buffer and shades it. Threads write only their
// own columns of the output image, so no lock is needed.
#include <algorithm>
#include <chrono>

#include "engines/engines.hpp"
#include "engines/split.hpp"
#include "engines/threads.hpp"

namespace raycaster::detail {

Image run_parallel_columns(const RenderJob& job, RenderStats& stats) {
    using clock = std::chrono::steady_clock;
    const auto width = static_cast<std::size_t>(job.image.x1);
    const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(job.max_threads), width);

    const auto t0 = clock::now();
    Image out(job.image.x1, job.image.y1);
    std::vector<RenderStats> per_thread(threads);
    const std::vector<Box> boxes = reaches(job);
    // First each light's region-independent work (its shadow map), shared out
    // among the threads by light, so no column block repeats it.
    std::vector<std::unique_ptr<const LightSetup>> plans(job.lights.size());
    run_on_threads(threads, [&](std::size_t t) {
        const Range mine = split(job.lights.size(), threads, t);
        for (std::size_t i = mine.begin; i < mine.end; ++i) plans[i] = job.kernel.plan(job.lights[i], per_thread[t]);
    });
    run_on_threads(threads, [&](std::size_t t) {
        const Range mine = split(width, threads, t);
        const Box columns{static_cast<int>(mine.begin), 0, static_cast<int>(mine.end), job.image.y1};
        const auto buffer = job.kernel.make_buffer(columns);
        for (std::size_t i = 0; i < job.lights.size(); ++i) {
            job.kernel.light(job.lights[i], plans[i].get(), columns, *buffer, per_thread[t]);
        }
        shade_reached(job, *buffer, boxes, columns, out);
    });
    for (const RenderStats& s : per_thread) add_counts(stats, s);
    const auto t1 = clock::now();
    stats.threads = static_cast<int>(threads);
    stats.light_seconds = std::chrono::duration<double>(t1 - t0).count();  // shading is inside the threads
    stats.shade_seconds = 0;
    return out;
}

}  // namespace raycaster::detail
