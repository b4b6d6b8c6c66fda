// Column-parallel: each thread takes a contiguous block of columns (or, with
// column_chunk > 0, chunks of that many columns, one at a time, as it finishes the
// last) and lights it from every light into that piece's buffer, a band of rows at
// a time. A band is lit by one thread: the piece's own, or, in a block's last
// pass, whichever thread claimed it (a thread whose block is done helps one that
// is behind), so no lock guards the pixels. A band of rows is shaded, across every
// piece, by the thread that lights the last piece's last lights in it, so that
// each row of the output is written by one thread.
// A piece's buffer is the kernel's (Kernel::make_buffer), made and zeroed by the
// thread that takes the piece. With more than one thread it sums apart from the
// output (Summing::apart: the output's rows interleave the pieces' columns, and
// lines passed between the cores); on one thread it sums into the output itself.
// Made in the threads and apart, two threads went from 1.65x to 1.85x one thread
// on large.png (8 lights of 1e5) in tools/benchmark (paired repetitions, AMD
// EPYC, 2 vCPUs, 2026-12-22).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>

#include "engines/engines.hpp"
#include "engines/progress.hpp"
#include "engines/split.hpp"
#include "engines/threads.hpp"

namespace raycaster::detail {
namespace {

// A piece's lights are taken in groups of this many, whose plans are held at once
// (a plan holds a bit per pixel of its light's reach): memory stays bounded however
// many lights there are.
constexpr std::size_t kLightsPerGroup = 8;
// The group's lights are added a band of rows at a time, each band about this many
// pixels (and 8 to 256 rows), so that threads on neighbouring blocks can keep to
// different rows (see below).
constexpr int kBandPixels = 16384;
constexpr int kMinBandRows = 8, kMaxBandRows = 256;

}  // namespace

Image run_parallel_columns(const RenderJob& job, RenderStats& stats) {
    using clock = std::chrono::steady_clock;
    const auto width = static_cast<std::size_t>(job.image.x1);
    const std::size_t chunk = static_cast<std::size_t>(job.column_chunk);
    // Never more threads than there are blocks or chunks to hand out.
    const std::size_t pieces = chunk > 0 ? (width + chunk - 1) / chunk : width;
    const std::size_t threads = std::min<std::size_t>(static_cast<std::size_t>(job.max_threads), pieces);

    const auto t0 = clock::now();
    Image out(job.image.x1, job.image.y1);
    std::vector<RenderStats> per_thread(threads);
    const std::vector<Box> boxes = reaches(job);
    const Box reached = reached_box(boxes);
    // Piece p: block p of `threads`, or chunk p.
    const std::size_t piece_count = chunk > 0 ? pieces : threads;
    const auto piece = [&](std::size_t p) -> Range {
        if (chunk == 0) return split(width, threads, p);
        const std::size_t begin = p * chunk;
        return {begin, std::min(width, begin + chunk)};
    };
    const auto piece_box = [&](std::size_t p) {
        const Range r = piece(p);
        return Box{static_cast<int>(r.begin), 0, static_cast<int>(r.end), job.image.y1}.intersect(reached);
    };
    std::vector<std::unique_ptr<LightBuffer>> buffers(piece_count);  // made by the thread that takes the piece
    const Summing summing = threads > 1 ? Summing::apart : Summing::in_output;
    // Each light's region-independent setup (its sweep's mask) is built once, by the
    // first block that needs it, and shared: block t visits the lights starting
    // at its own offset, so the blocks sweep different lights at the same time.
    // Each block adds only the runs inside its columns. Visiting order does not
    // matter: the buffer's addition is order-free. Each setup is freed as soon as
    // the last block that needs it is done, so the masks alive at once stay few
    // however many lights there are.
    struct Shared {
        PthreadMutex mutex;
        bool built = false;
        std::size_t users = 0;  // blocks or chunks still to light this light
        std::unique_ptr<const LightSetup> setup;
    };
    const std::size_t count = job.lights.size();
    std::vector<Shared> setups(count);
    for (std::size_t i = 0; i < count; ++i) {
        const Box b = boxes[i].intersect(job.image);
        if (b.empty()) continue;
        const auto x0 = static_cast<std::size_t>(b.x0), x1 = static_cast<std::size_t>(b.x1);
        if (chunk > 0) {
            setups[i].users = (x1 - 1) / chunk - x0 / chunk + 1;
        } else {
            for (std::size_t t = 0; t < threads; ++t) {
                const Range r = split(width, threads, t);
                if (r.begin < x1 && x0 < r.end) ++setups[i].users;
            }
        }
    }
    // Column blocks: one contiguous block per thread, or chunks of column_chunk
    // columns handed out one at a time to whichever thread asks next, so that a
    // slower core or a costlier region simply takes fewer chunks.
    std::atomic<std::size_t> next_chunk{0};
    // A block's last pass, once its thread has every plan: its bands are handed out
    // one at a time, to its own thread and to any thread whose block is done, so
    // that a block with more lit pixels, or on a slower core, is shared (blocks
    // only: chunks are shared out already). Its thread waits for the bands others
    // took before it lets go of the plans.
    struct LastPass {
        std::atomic<bool> open{false};
        std::atomic<int> next{0};  // bands handed out
        std::atomic<int> done{0};  // bands lit (or given up by an exception)
        int bands = 0, start = 0;
        std::vector<std::size_t> lights;
        std::vector<const LightSetup*> plans;  // by light index
    };
    const bool share_bands = chunk == 0 && threads > 1;
    std::vector<LastPass> last_passes(share_bands ? piece_count : 0);
    // Blocks whose thread has neither opened the block's last pass nor finished the
    // block (or given it up to an exception): a thread whose block is done waits for
    // them, since each is to open a last pass to share. A block's last group is often
    // lit in two passes, the second for the plans another thread was still building
    // during the first, and only the second is shared: on large_dense.png (8 lights
    // of 1e5, 2 threads) the thread whose block was done first left before the other
    // opened it, idle for the last 10 of 54 us; waiting, it took 2 of the other
    // block's 5 bands and the render took 52 us (a loop of 400 renders, AMD EPYC, 2
    // vCPUs, 2026-12-22). Every block counts from the start: counted from the start
    // of its last group, a block whose thread came late (a loaded machine) was not
    // counted yet when the other thread, done, looked, and that thread left. No
    // thread waits with more threads than cores (it would take a core from one with
    // work).
    const bool wait_for_last_passes = share_bands && threads <= core_count();
    std::atomic<std::size_t> closing{wait_for_last_passes ? piece_count : 0};
    // Takes a block out of `closing` once, when its last pass opens or however the
    // block ends, so that no thread waits for ever.
    struct Closing {
        std::atomic<std::size_t>* closing;
        explicit Closing(std::atomic<std::size_t>* c) : closing(c) {}
        Closing(const Closing&) = delete;
        Closing& operator=(const Closing&) = delete;
        void opened() {
            if (closing) closing->fetch_sub(1, std::memory_order_release);
            closing = nullptr;
        }
        ~Closing() { opened(); }
    };
    std::vector<int> taken(threads, 0);  // pieces lit by each thread, for RenderStats::column_pieces
    // What an exception from thread t says it was doing: the piece it was on.
    std::vector<Range> lighting(threads);
    const auto share = [&](std::size_t t) {
        return "columns engine, thread " + std::to_string(t) + " of " + std::to_string(threads) + " (" +
               (chunk > 0 ? "chunk of " : "") + index_range("column", "columns", lighting[t].begin, lighting[t].end) +
               ")";
    };
    // A piece is lit in bands of rows of about kBandPixels pixels; every piece
    // that meets the reach spans its rows, so band k is the same rows in each.
    const int band_rows = [&] {
        const Box first = piece_box(0);
        const int columns = std::max(first.x1 - first.x0, 1);
        return std::clamp(kBandPixels / columns, kMinBandRows, kMaxBandRows);
    }();
    const int row_bands = reached.empty() ? 0 : (reached.y1 - reached.y0 + band_rows - 1) / band_rows;
    const auto band_of = [&](std::size_t p, int k) {
        const Box columns = piece_box(p);
        const int y0 = columns.y0 + k * band_rows;
        return Box{.x0 = columns.x0, .y0 = y0, .x1 = columns.x1, .y1 = std::min(columns.y1, y0 + band_rows)};
    };
    // In blocks, band k of the output is shaded, every block's part of it, by the
    // thread that lights the last lights of the last block in it: the rows are then
    // written by one thread, whole. (Chunks shade their own bands and free their
    // buffers as they are done: chunks are many, and their buffers all alive at once
    // would hold the whole reach.) Shading each piece's part as it was done, two
    // threads wrote interleaved parts of every row, and the lines passed between the
    // cores: on large_dense.png (8 lights of 1e5, 2 threads) a band of the right block
    // took 3-5 us to shade, against 1.6 us for all of a band's rows on one thread (a
    // loop with timestamps). Two threads against one, paired repetitions of timing (AMD
    // EPYC, 2 vCPUs, 2026-12-22): large.png 1.78x -> 1.83x, large_empty.png 1.92x ->
    // 1.95x, large_dense.png 1.04x either way.
    const bool rows_together = chunk == 0;
    std::size_t shaded_pieces = 0;  // the pieces that meet the reach
    for (std::size_t p = 0; p < piece_count; ++p) shaded_pieces += piece_box(p).empty() ? 0 : 1;
    std::vector<std::atomic<std::size_t>> pieces_lit(rows_together ? static_cast<std::size_t>(row_bands) : 0);
    // Band k of piece p has its last lights.
    const auto band_lit = [&](std::size_t p, int k) {
        if (!rows_together) {
            shade_reached(job, *buffers[p], boxes, band_of(p, k), out);
            return;
        }
        if (pieces_lit[static_cast<std::size_t>(k)].fetch_add(1, std::memory_order_acq_rel) + 1 < shaded_pieces) return;
        for (std::size_t q = 0; q < piece_count; ++q) {
            if (!piece_box(q).empty()) shade_reached(job, *buffers[q], boxes, band_of(q, k), out);
        }
    };
    // Progress: each light over a block or chunk, and the block or chunk once lit, one piece.
    ProgressCounter progress(job.progress, piece_count * (count + 1));
    run_on_threads(threads, [&](std::size_t t) {
        // This thread's block (the only piece it takes when blocks share bands), out
        // of `closing` however the thread ends, from the start.
        Closing closing_block(wait_for_last_passes ? &closing : nullptr);
        if (job.prepare) job.prepare();
        const std::size_t first = split(count, threads, t).begin;
        bool block_done = false;
        // The thread's next piece: its block once, or the next free chunk; piece_count when none is left.
        const auto take = [&]() -> std::size_t {
            if (chunk == 0) {
                if (block_done) return piece_count;
                block_done = true;
                return t;
            }
            return std::min(piece_count, next_chunk.fetch_add(1));
        };
        // Band k of piece p's bands, taken from `start`: every light of `lights` in
        // it, and when they are the piece's last, band_lit.
        const auto light_band = [&](std::size_t p, int k, int bands, int start, const std::vector<std::size_t>& lights,
                                    const std::vector<const LightSetup*>& plans, bool last) {
            const int index = (start + k) % bands;
            const Box band = band_of(p, index);
            for (const std::size_t i : lights) {
                if (!boxes[i].intersect(band).empty()) {
                    job.kernel.light(job.lights[i], plans[i], band, *buffers[p], per_thread[t]);
                }
            }
            if (last) band_lit(p, index);
        };
        // Lights band k of p's last pass, then every band after it that is left to
        // hand out.
        const auto take_bands = [&](std::size_t p, int k) {
            LastPass& last = last_passes[p];
            for (; k < last.bands; k = last.next.fetch_add(1, std::memory_order_relaxed)) {
                struct Counted {  // counted even if lighting it throws, so that no thread waits for ever
                    std::atomic<int>& done;
                    ~Counted() { done.fetch_add(1, std::memory_order_release); }
                } counted{.done = last.done};
                light_band(p, k, last.bands, last.start, last.lights, last.plans, true);
            }
        };
        for (std::size_t p = take(); p < piece_count; p = take()) {
            lighting[t] = piece(p);
            const Box columns = piece_box(p);
            buffers[p] = job.kernel.make_buffer(columns, out, summing);
            // Every light once, from this thread's offset.
            std::vector<std::size_t> left;
            for (std::size_t k = 0; k < count; ++k) {
                const std::size_t i = (first + k) % count;
                if (boxes[i].intersect(columns).empty()) {
                    progress.advance();
                } else {
                    left.push_back(i);
                }
            }
            if (left.empty()) {  // nothing reaches it: black, as the output already is
                for (int k = 0; !columns.empty() && k < row_bands; ++k) band_lit(p, k);
            }
            for (std::size_t g = 0; g < left.size(); g += kLightsPerGroup) {
                const std::vector<std::size_t> group(left.begin() + static_cast<std::ptrdiff_t>(g),
                                                     left.begin() + static_cast<std::ptrdiff_t>(
                                                                        std::min(left.size(), g + kLightsPerGroup)));
                // Passes over the group until every light is added: each pass
                // takes the lights whose plans are free now (building those not
                // built yet) and lights them over the block; a plan another thread
                // is building waits for a later pass, so that this thread lights
                // what it has instead of waiting. Only when none is free does it
                // wait, for the first.
                const bool last_group = g + kLightsPerGroup >= left.size();
                std::vector<const LightSetup*> plans(count, nullptr);
                std::vector<std::size_t> pending = group;
                while (!pending.empty()) {
                    std::vector<std::size_t> ready, held;
                    const auto claim = [&](std::size_t i) {
                        if (!setups[i].built) {
                            setups[i].setup = job.kernel.plan(job.lights[i], per_thread[t]);
                            setups[i].built = true;
                        }
                        plans[i] = setups[i].setup.get();
                        ready.push_back(i);
                    };
                    for (const std::size_t i : pending) {
                        const PthreadMutex::Lock lock(setups[i].mutex, std::try_to_lock);
                        if (lock.owns()) {
                            claim(i);
                        } else {
                            held.push_back(i);
                        }
                    }
                    if (ready.empty()) {
                        const PthreadMutex::Lock lock(setups[held.front()].mutex);
                        claim(held.front());
                        held.erase(held.begin());
                    }
                    // Band by band, every light of the pass in each; after the last
                    // pass each band goes to band_lit. Thread t starts at band
                    // t / threads of the way down and wraps around, so that threads on
                    // neighbouring blocks are on different rows: where two blocks meet,
                    // a row's pixels share a cache line, and two threads adding to it
                    // at once pass it back and forth. On large_empty.png (8 lights of
                    // 1e5), two threads gave 1.49-1.52x one thread lighting light by
                    // light over the whole block, 1.61x with every thread's bands top
                    // to bottom, and 1.82x starting apart (timing, 2026-12-17, AMD
                    // EPYC, 2 vCPUs).
                    const bool shade = last_group && held.empty();
                    const int bands = row_bands;  // the piece meets the reach: it spans its rows
                    const int start = static_cast<int>(static_cast<std::size_t>(bands) * t / threads);
                    if (shade && share_bands) {
                        LastPass& last = last_passes[p];
                        last.bands = bands, last.start = start;
                        last.lights = ready, last.plans = plans;
                        last.next.store(1, std::memory_order_relaxed);  // the first band is this thread's
                        last.open.store(true, std::memory_order_release);
                        closing_block.opened();
                        take_bands(p, 0);
                        spin_until([&] { return last.done.load(std::memory_order_acquire) >= bands; });
                    } else {
                        for (int k = 0; k < bands; ++k) light_band(p, k, bands, start, ready, plans, shade);
                    }
                    for (const std::size_t i : ready) {
                        progress.advance();
                        const PthreadMutex::Lock done(setups[i].mutex);
                        if (--setups[i].users == 0) setups[i].setup.reset();
                    }
                    pending = std::move(held);
                }
            }
            if (!rows_together) buffers[p].reset();  // in blocks, another thread may yet shade a band of it
            ++taken[t];
            progress.advance();
        }
        // This thread's block is done: take bands of blocks in their last pass, the
        // one with the most left first, until no block is about to open one and
        // none has a band left.
        closing_block.opened();  // its own, if it did not open one (no light reached it, say)
        if (!share_bands) return;
        const auto most_left = [&] {
            std::size_t best = piece_count;
            int most = 0;
            for (std::size_t q = 0; q < piece_count; ++q) {
                LastPass& last = last_passes[q];
                if (!last.open.load(std::memory_order_acquire)) continue;
                const int left = last.bands - last.next.load(std::memory_order_relaxed);
                if (left > most) best = q, most = left;
            }
            return best;
        };
        for (;;) {
            // Read before the scan: a last pass opened before `closing` fell is seen by it.
            const bool waiting = closing.load(std::memory_order_acquire) > 0;
            const std::size_t best = most_left();
            if (best < piece_count) {
                lighting[t] = piece(best);
                take_bands(best, last_passes[best].next.fetch_add(1, std::memory_order_relaxed));
                continue;
            }
            if (!waiting) return;
            spin_until([&] { return closing.load(std::memory_order_acquire) == 0 || most_left() < piece_count; });
        }
    }, share);
    for (const RenderStats& s : per_thread) add_counts(stats, s);
    stats.column_pieces = 0;
    for (const int n : taken) stats.column_pieces += n;
    const auto t1 = clock::now();
    stats.threads = static_cast<int>(threads);
    stats.light_seconds = std::chrono::duration<double>(t1 - t0).count();  // shading is inside the threads
    stats.shade_seconds = 0;
    return out;
}

}  // namespace raycaster::detail
