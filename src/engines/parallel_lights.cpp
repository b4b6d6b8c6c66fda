// Light-parallel: each thread takes a contiguous share of the lights and adds them
// straight into the one shared buffer, a band of rows at a time, holding that
// band's pthread mutex. The kernel's addition is saturating and of non-negative
// values, so it is order-free: whichever thread reaches a band first, the bits are
// the same.
//
// Why bands and not private buffers merged at the end (README, "How the course
// model runs fast"): a pixel that is already white needs no more lights, and with
// private buffers a thread only sees its own lights, so a pixel made white by two
// shares together is lit by every later light of both. In the shared buffer the
// second thread to reach a band sees all that the first added, so the threads
// together skip what one thread would, and nothing is merged. Threads start at
// bands spread over the image and pass over a band another thread holds, coming
// back to it later, so they rarely wait; the thread that adds the last lights to
// a band shades it.
#include <algorithm>
#include <chrono>
#include <memory>
#include <string>

#include "engines/engines.hpp"
#include "engines/progress.hpp"
#include "engines/split.hpp"
#include "engines/threads.hpp"

namespace raycaster::detail {
namespace {

// Bands per thread: enough for the threads to stay apart and pass each other.
// Within those, bands are as tall as allowed: each band cycles through every light's
// plan (its visibility mask), so taller bands reuse each plan from cache over more
// rows (measured with the shadow maps the masks replaced: on large.png, 8 lights,
// one thread, cachegrind counted 816k first-level data misses with 8-row bands,
// 673k with 64, and 648k for the sequential engine).
constexpr int kBandsPerThread = 8;
constexpr int kMinBandRows = 8, kMaxBandRows = 64;

// A thread sweeps the bands once per group of this many of its lights, holding
// only that group's plans (a light's mask is a bit per pixel of its reach): memory stays bounded
// however many lights there are.
constexpr std::size_t kLightsPerSweep = 8;

// How many sweeps thread t of `threads` makes over `count` lights.
std::size_t sweeps(std::size_t count, std::size_t threads, std::size_t t) {
    return (split(count, threads, t).size() + kLightsPerSweep - 1) / kLightsPerSweep;
}

struct Band {
    PthreadMutex mutex;
    std::size_t visits = 0;  // sweeps that have added their lights; guarded by mutex
};

}  // namespace

Image run_parallel_lights(const RenderJob& job, RenderStats& stats) {
    using clock = std::chrono::steady_clock;
    const std::size_t count = job.lights.size();
    const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(job.max_threads), count);

    const auto t0 = clock::now();
    const std::vector<Box> boxes = reaches(job);
    const Box all = reached_box(boxes);
    Image out(job.image.x1, job.image.y1);
    const auto shared = job.kernel.make_buffer(all, out, Summing::in_output);
    const int height = all.y1 - all.y0;
    const int band_rows = std::clamp(height / (kBandsPerThread * static_cast<int>(std::max<std::size_t>(threads, 1))),
                                     kMinBandRows, kMaxBandRows);
    const std::size_t band_count = all.empty() ? 0 : static_cast<std::size_t>((height + band_rows - 1) / band_rows);
    std::vector<Band> bands(band_count);
    const auto band_box = [&](std::size_t b) {
        const int y0 = all.y0 + static_cast<int>(b) * band_rows;
        return Box{all.x0, y0, all.x1, std::min(all.y1, y0 + band_rows)};
    };
    std::vector<RenderStats> per_thread(threads);
    std::size_t all_sweeps = 0;  // a band is complete once every sweep has been through it
    for (std::size_t t = 0; t < threads; ++t) all_sweeps += sweeps(count, threads, t);
    // What an exception from thread t says it was doing.
    const auto share = [&](std::size_t t) {
        const Range mine = split(count, threads, t);
        return "light engine, thread " + std::to_string(t) + " of " + std::to_string(threads) + " (" +
               index_range("light", "lights", mine.begin, mine.end) + ")";
    };
    ProgressCounter progress(job.progress, band_count * all_sweeps);  // one piece: a sweep over a band
    run_on_threads(threads, [&](std::size_t t) {
        if (job.prepare) job.prepare();
        const Range mine = split(count, threads, t);
        for (std::size_t first = mine.begin; first < mine.end; first += kLightsPerSweep) {
            const Range group{first, std::min(mine.end, first + kLightsPerSweep)};
            // Each light's region-independent work, done once for all its bands.
            std::vector<std::unique_ptr<const LightSetup>> plans;
            for (std::size_t i = group.begin; i < group.end; ++i) {
                plans.push_back(job.kernel.plan(job.lights[i], per_thread[t]));
            }
            const auto add_group = [&](std::size_t b) {
                const Box rows = band_box(b);
                for (std::size_t i = group.begin; i < group.end; ++i) {
                    if (boxes[i].intersect(rows).empty()) continue;
                    job.kernel.light(job.lights[i], plans[i - group.begin].get(), rows, *shared, per_thread[t]);
                }
                if (++bands[b].visits == all_sweeps) shade_reached(job, *shared, boxes, rows, out);
                progress.advance();
            };
            // Every band once, starting at this thread's part of the image; a band
            // another thread holds is passed over and come back to.
            std::vector<std::size_t> order(band_count);
            const std::size_t start = band_count * t / threads;
            for (std::size_t k = 0; k < band_count; ++k) order[k] = (start + k) % band_count;
            visit_passing_over_held(
                std::move(order), [&](std::size_t b) -> PthreadMutex& { return bands[b].mutex; },
                [&](std::size_t b, PthreadMutex::Lock&) { add_group(b); });
        }
    }, share);
    for (const RenderStats& s : per_thread) add_counts(stats, s);
    const auto t1 = clock::now();
    stats.threads = static_cast<int>(threads);
    stats.light_seconds = std::chrono::duration<double>(t1 - t0).count();  // shading is inside the threads
    stats.shade_seconds = 0;
    return out;
}

}  // namespace raycaster::detail
