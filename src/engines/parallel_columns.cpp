// Column-parallel: each thread takes a contiguous block of columns, lights it
// from every light and shades it. Threads write only their own columns of the
// shared accumulator and output image, so no lock is needed.
#include <algorithm>
#include <chrono>

#include "engines/engines.hpp"
#include "engines/split.hpp"
#include "engines/threads.hpp"

namespace raycaster::detail {

Image run_parallel_columns(const RenderJob& job, RenderStats& stats) {
    using clock = std::chrono::steady_clock;
    const Box image = job.obstacles.bounds();
    const auto width = static_cast<std::size_t>(image.x1);
    const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(job.max_threads), width);

    const auto t0 = clock::now();
    Accumulator acc(image);
    Image out(image.x1, image.y1);
    std::vector<RenderStats> per_thread(threads);
    run_on_threads(threads, [&](std::size_t t) {
        const Range mine = split(width, threads, t);
        const Box columns{static_cast<int>(mine.begin), 0, static_cast<int>(mine.end), image.y1};
        for (const PreparedLight& light : job.lights) {
            light_region(job.obstacles, light, columns, job.prune, acc, per_thread[t]);
        }
        shade_region(job.scene, job.obstacles, acc, columns, out);
    });
    for (const RenderStats& s : per_thread) add_counts(stats, s);
    const auto t1 = clock::now();
    stats.threads = static_cast<int>(threads);
    stats.light_seconds = std::chrono::duration<double>(t1 - t0).count();  // shading is inside the threads
    stats.shade_seconds = 0;
    return out;
}

}  // namespace raycaster::detail
