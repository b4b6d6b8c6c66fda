// Light-parallel: each thread takes a contiguous share of the lights, lights them
// into private buffers covering only its lights' reach, then adds those into the
// shared buffer under a pthread mutex. The kernel's merge is a saturating
// addition of non-negative values, which is order-free, so the order in which
// threads arrive does not change a bit. Shading runs after every thread is
// joined, split by rows over the same number of threads.
//
// What splitting the lights costs (README, "How the course model runs fast"): a
// pixel that only the two halves together make white is no longer skipped by
// the later lights. Merging each light as soon as it is done, and handing back
// what the shared buffer has made white, wins some of that back on a scene that
// saturates but costs a pass over the box per light everywhere: measured, it lost
// on two of the course's three large scenes, so each buffer is merged once.
#include <algorithm>
#include <chrono>

#include "engines/engines.hpp"
#include "engines/split.hpp"
#include "engines/threads.hpp"

namespace raycaster::detail {
namespace {

// Shading is cheap (a table lookup per channel): below this many rows per thread
// (at any width) starting the threads costs more than it saves.
constexpr std::size_t kShadeRowsPerThread = 64;

}  // namespace

Image run_parallel_lights(const RenderJob& job, RenderStats& stats) {
    using clock = std::chrono::steady_clock;
    const std::size_t count = job.lights.size();
    const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(job.max_threads), count);

    const auto t0 = clock::now();
    const std::vector<Box> boxes = reaches(job);
    const auto shared = job.kernel.make_buffer(reached_box(boxes));
    PthreadMutex mutex;
    std::vector<RenderStats> per_thread(threads);
    run_on_threads(threads, [&](std::size_t t) {
        const Range mine = split(count, threads, t);
        // The thread's lights go into private buffers covering only what they
        // reach. Consecutive lights share a buffer while their bounding box is no
        // larger than their boxes together; otherwise the buffer is merged first,
        // so private memory never exceeds the sum of the thread's light boxes.
        std::size_t i = mine.begin;
        while (i < mine.end) {
            Box box = job.kernel.reach(job.lights[i]);
            std::int64_t separate = box.area();
            std::size_t end = i + 1;
            for (; end < mine.end; ++end) {
                const Box next = job.kernel.reach(job.lights[end]);
                if (box.unite(next).area() > separate + next.area()) break;
                box = box.unite(next);
                separate += next.area();
            }
            const auto local = job.kernel.make_buffer(box);
            for (; i < end; ++i) job.kernel.light(job.lights[i], box, *local, per_thread[t]);
            PthreadMutex::Lock lock(mutex);
            job.kernel.merge(*shared, *local);
        }
    });
    for (const RenderStats& s : per_thread) add_counts(stats, s);
    const auto t1 = clock::now();

    // Shading starts once every light is in: the lighting threads are all joined.
    // It is split by rows over as many threads again (each writes only its rows),
    // unless the image is too small to repay starting them.
    Image out(job.image.x1, job.image.y1);
    const auto height = static_cast<std::size_t>(job.image.y1);
    const std::size_t shaders = std::max<std::size_t>(1, std::min(threads, height / kShadeRowsPerThread));
    const auto shade_rows = [&](std::size_t t) {
        const Range rows = split(height, shaders, t);
        const Box band{job.image.x0, static_cast<int>(rows.begin), job.image.x1, static_cast<int>(rows.end)};
        shade_reached(job, *shared, boxes, band, out);
    };
    if (shaders > 1) {
        run_on_threads(shaders, shade_rows);
    } else {
        shade_rows(0);
    }
    const auto t2 = clock::now();
    stats.threads = static_cast<int>(threads);
    stats.light_seconds = std::chrono::duration<double>(t1 - t0).count();
    stats.shade_seconds = std::chrono::duration<double>(t2 - t1).count();
    return out;
}

}  // namespace raycaster::detail
