// The kernel: what one light does to one box of pixels. It is the only place that
// decides what a pixel receives; the engines only choose boxes and threads.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "bits.hpp"
#include "box.hpp"
#include "obstacle_map.hpp"
#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "raycaster/render.hpp"
#include "raycaster/zeroed_array.hpp"

namespace raycaster::detail {

// A light with what the kernel derives from it once per render.
struct PreparedLight {
    Light light;
    // The largest d^2 at which some channel of the contribution is still >= 1, or
    // -1 when the light contributes nothing anywhere. Exact: the contribution is
    // non-increasing in d^2, so every pixel farther away receives 0.
    std::int64_t max_d2 = -1;
    Box reach;  // the pixels within max_d2 of the light, clipped to the image
};

PreparedLight prepare_light(const Light& light, Box image);

// The squared distance from `at` to the farthest pixel of `image`.
std::int64_t farthest_d2(PixelLocation at, Box image);
// The pixels of `image` within a square of half-width floor(sqrt(d2)) around `at`:
// every pixel within squared distance d2 (d2 >= 0).
Box box_within(PixelLocation at, std::int64_t d2, Box image);

// Light accumulated over a box of pixels, row-major. What a cell holds depends on
// the shading (8-bit saturating channels for the course's, fixed point for precise
// shading); engines only ever create, fill and shade buffers through a Kernel.
class LightBuffer {
public:
    explicit LightBuffer(Box box) : box_(box) {}
    virtual ~LightBuffer() = default;
    Box box() const { return box_; }

protected:
    std::size_t offset(int x, int y) const {
        return static_cast<std::size_t>(y - box_.y0) * static_cast<std::size_t>(box_.x1 - box_.x0) +
               static_cast<std::size_t>(x - box_.x0);
    }

private:
    Box box_;
};

// Where a buffer sums its light. A kernel whose cells are pixels may sum straight into
// the output image and shade it there (in_output: no cells of its own, no copy);
// `apart`, it keeps cells of its own, row after row, and copies each lit span into the
// output when it shades it. The column engine's pieces sum apart when it runs more than
// one thread: a block's part of a row of the output is not whole cache lines, and with
// two threads writing interleaved parts of every row the lines at the blocks' edges
// (and the lines the other core's prefetchers take) passed between the cores every time
// a light was added. On large.png (8 lights of 1e5) the two threads' adding took 1,468
// us together against 1,268 us on one thread, and 1,252 us summing apart (a loop of
// renders, AMD EPYC, 2 vCPUs, 2026-12-22).
enum class Summing : std::uint8_t { in_output, apart };

// A LightBuffer of `Cell`s; `Cell` must offer saturating_add(Cell, Cell), which
// must be commutative and associative so that the order in which lights are added
// never matters.
template <class Cell>
class Buffer final : public LightBuffer {
public:
    // Zeroed cells of its own without a pass over them: in a fresh block, pages that
    // no light reaches are never touched, so the box may be much larger than what is
    // lit (a reused block is cleared with a memset; zeroed_array.hpp).
    explicit Buffer(Box box)
        : LightBuffer(box),
          cells_(static_cast<std::size_t>(std::max<std::int64_t>(box.area(), 0))),
          origin_(cells_.data()),
          stride_(static_cast<std::size_t>(std::max(box.x1 - box.x0, 0))),
          touched_(untouched(box)),
          own_(true) {}

    // The cells of `box` inside `image`, whose rows are `image_width` cells long and
    // which must be zero in the box: the light is summed where it will be shaded.
    Buffer(Box box, Cell* image, int image_width)
        : LightBuffer(box),
          origin_(box.empty() ? image
                              : image + static_cast<std::size_t>(box.y0) * static_cast<std::size_t>(image_width) +
                                    static_cast<std::size_t>(box.x0)),
          stride_(static_cast<std::size_t>(image_width)),
          touched_(untouched(box)),
          own_(false) {}

    // Whether the cells are the buffer's own (first constructor) rather than an
    // image's (second).
    bool own_cells() const { return own_; }

    Cell& at(int x, int y) { return origin_[index(x, y)]; }
    const Cell& at(int x, int y) const { return origin_[index(x, y)]; }

    // Which cells of each row may hold light: whatever adds to cells [x0, x1) of row
    // y marks them (touch), and shading reads only the span of each row marked so
    // far. A cell outside it holds nothing and shades to black, as the output
    // already is, so shading costs what the lights reached, not the box.
    void touch(int y, int x0, int x1) {
        Span& s = touched_[static_cast<std::size_t>(y - box().y0)];
        s.x0 = std::min(s.x0, x0);
        s.x1 = std::max(s.x1, x1);
    }
    // The marked span of row y, [x0, x1); x0 >= x1 when nothing was added there.
    std::pair<int, int> touched(int y) const {
        const Span& s = touched_[static_cast<std::size_t>(y - box().y0)];
        return {s.x0, s.x1};
    }

private:
    struct Span {
        int x0, x1;
    };
    static std::vector<Span> untouched(Box box) {
        const auto rows = static_cast<std::size_t>(std::max(box.y1 - box.y0, 0));
        return std::vector<Span>(rows, Span{.x0 = box.x1, .x1 = box.x0});
    }

    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y - box().y0) * stride_ + static_cast<std::size_t>(x - box().x0);
    }

    ZeroedArray<Cell> cells_;  // empty for a view
    Cell* origin_;             // cell (box.x0, box.y0)
    std::size_t stride_;       // cells from one row to the next
    std::vector<Span> touched_;  // by row
    bool own_;
};

// Work for one light that does not depend on the region being lit (its visibility
// mask, say): built once by Kernel::plan and shared read-only by every thread.
class LightSetup {
public:
    virtual ~LightSetup() = default;
};

// What one light does to one box of pixels, and how the result is shaded, as the
// engines see it: LightKernel below is the one implementation that renders (the
// scheduling tests give the engines recording ones). Engines call it from any
// number of threads at once, each on its own buffer or its own region, so
// implementations keep no mutable state.
class Kernel {
public:
    virtual ~Kernel() = default;

    // A zeroed buffer covering `box`, to be shaded into `out` (whose pixels in `box`
    // are black): with Summing::in_output, a kernel whose cells are pixels may sum
    // into `out` itself and shade it in place.
    virtual std::unique_ptr<LightBuffer> make_buffer(Box box, Image& out, Summing summing) const = 0;
    // The pixels `light` can affect (its reach, or the whole image when not pruning).
    virtual Box reach(const PreparedLight& light) const = 0;
    // Adds what `light` gives to the pixels of `region` (inside buf's box) into buf.
    virtual void light(const PreparedLight& light, Box region, LightBuffer& buf, RenderStats& stats) const = 0;
    // The light's region-independent work, for engines that light one light over
    // several regions; nullptr when the kernel has none.
    virtual std::unique_ptr<const LightSetup> plan(const PreparedLight&, RenderStats&) const { return nullptr; }
    // As light() above, reusing `plan` (from plan(light), or nullptr).
    virtual void light(const PreparedLight& light, const LightSetup* plan, Box region, LightBuffer& buf,
                       RenderStats& stats) const {
        (void)plan;
        this->light(light, region, buf, stats);
    }
    // Writes the final colour of every pixel of `region` (inside buf's box) to out.
    // A pixel with nothing accumulated must come out black: engines skip shading
    // pixels that no light reaches.
    virtual void shade(const LightBuffer& buf, Box region, Image& out) const = 0;
};

// The kernel: every light, under every option, through one path. A light's plan
// (plan()) fixes how far it reaches and how its pixels' visibility is decided:
//   - without pruning, every open pair by the rule itself (pair_rule.hpp: the course
//     walk or the exact traversal), the reference path;
//   - sampled modes (samples > 1 or an area light, exact visibility): every sample
//     pair's segment by the exact traversal, unless no obstacle lies between;
//   - otherwise one centre-to-centre pair per pixel, decided for the light's whole
//     reach at once: by nothing when no obstacle lies in or beside the reach, else
//     by the visibility sweep (visibility/sweep.hpp) under the course or the exact
//     model, or, for analytic coverage, by the coverage sweep (visibility/coverage.hpp).
// The lit pixels then receive rule 2 in one of two cells: 8-bit saturating channels
// for course shading, summed straight into the output image and shaded there (rule 2
// from a table by d^2, falloff steps or exp() per pixel, whichever is cheapest for
// the light), or precise shading's fixed point (modes.hpp) in a buffer of its own.
// With course visibility and shading and one sample it is the course model (rules
// 1-9) bit for bit.
class LightKernel final : public Kernel {
public:
    // Precondition: validate() (render.hpp) passed for these options and lights;
    // `scene` and `obstacles` outlive the kernel. `lights` are those the render will
    // light: the rule-2 tables that several of them can share (one falloff table per
    // strength, one set of steps per colour, strength and reach) are made once, by
    // the first thread that needs each.
    LightKernel(const Image& scene, const ObstacleMap& obstacles, const std::vector<PreparedLight>& lights,
                const RenderOptions& options);
    ~LightKernel() override;

    // Course shading sums into `out`'s pixels (a pixel's 8-bit light and its colour
    // are both three bytes) and shades them in place, or apart into 8-bit cells of
    // its own; precise shading always has a buffer of its own.
    std::unique_ptr<LightBuffer> make_buffer(Box box, Image& out, Summing summing) const override;
    Box reach(const PreparedLight& light) const override;
    void light(const PreparedLight& light, Box region, LightBuffer& buf, RenderStats& stats) const override;
    std::unique_ptr<const LightSetup> plan(const PreparedLight& light, RenderStats& stats) const override;
    void light(const PreparedLight& light, const LightSetup* plan, Box region, LightBuffer& buf,
               RenderStats& stats) const override;
    void shade(const LightBuffer& buf, Box region, Image& out) const override;

private:
    // The plan for `light`'s pixels in `receivers` (within its reach).
    std::unique_ptr<const LightSetup> plan_for(const PreparedLight& light, Box receivers, RenderStats& stats) const;
    template <class Cell>
    void light_cells(const PreparedLight& light, const LightSetup& plan, Box region, Buffer<Cell>& acc,
                     RenderStats& stats) const;

    const Image& scene_;
    const ObstacleMap& obstacles_;
    RenderOptions options_;
    struct Rule2;  // the shared tables (kernel.cpp)
    std::unique_ptr<const Rule2> rule2_;
};

// The radius cull's rows: what is left of max_d2 on the row dy away from the
// light, whose pixels within reach are those with dx^2 <= left (none when left < 0).
inline std::int64_t left_on_row(std::int64_t max_d2, std::int64_t dy) { return max_d2 - dy * dy; }

inline constexpr std::int64_t kNoCull = std::int64_t{1} << 62;  // beyond any image's d^2

// The pixels [x0, x1) of a row of `box` with |x - from.x| <= half_width.
inline std::pair<int, int> span_within(Box box, PixelLocation from, std::int64_t half_width) {
    const int x0 = static_cast<int>(std::max<std::int64_t>(box.x0, from.x - half_width));
    const int x1 = static_cast<int>(std::min<std::int64_t>(box.x1, from.x + half_width + 1));
    return {x0, std::max(x0, x1)};
}

// The pixels [x0, x1) of row y of `box` within squared distance max_d2 of `from`:
// |dx| <= reach, the largest with dx^2 <= max_d2 - dy^2; x0 == x1 when none is
// (max_d2 = INT64_MAX: no cull).
inline std::pair<int, int> row_within(Box box, PixelLocation from, std::int64_t max_d2, int y) {
    const std::int64_t left = left_on_row(max_d2, y - from.y);
    if (left < 0) return {box.x0, box.x0};
    return span_within(box, from, left >= kNoCull ? kNoCull : integer_sqrt(left));
}

// row_within for the rows of a box taken in order: the half-width only grows
// towards the light's row and shrinks after it, so it is stepped from the last
// row's instead of taken anew (a faint light's rows are short, and a square root
// per row cost as much as the row).
class RowsWithin {
public:
    RowsWithin(Box box, PixelLocation from, std::int64_t max_d2) : box_(box), from_(from), max_d2_(max_d2) {}

    std::pair<int, int> at(int y) {
        const std::int64_t left = left_on_row(max_d2_, y - from_.y);
        if (left < 0) return {box_.x0, box_.x0};
        if (left >= kNoCull) return span_within(box_, from_, kNoCull);
        if (half_ < 0) {
            half_ = integer_sqrt(left);
        } else {
            while ((half_ + 1) * (half_ + 1) <= left) ++half_;
            while (half_ * half_ > left) --half_;
        }
        return span_within(box_, from_, half_);
    }

private:
    Box box_;
    PixelLocation from_;
    std::int64_t max_d2_;
    std::int64_t half_ = -1;  // the last row's half-width; -1: none yet
};

// The loop over a light's box of the kernel's per-pair paths (the rule, samples):
// visits each pixel the light could still change, counting the others into
// `stats` (pairs_considered, obstacle_pixels, culled_by_radius, saturated). A pixel is skipped when d^2 exceeds max_d2 (pass
// INT64_MAX for no cull; counted as culled, solid or not, since the cull is found
// a row at a time), when it is solid, or, with skip_saturated, when
// is_saturated(its cell) holds. Calls visit(x, y, d2, cell) for the rest.
template <class Cell, class IsSaturated, class Visit>
void for_each_receiver(const ObstacleMap& obstacles, Buffer<Cell>& acc, Box box, PixelLocation from,
                       std::int64_t max_d2, bool skip_saturated, IsSaturated&& is_saturated, RenderStats& stats,
                       Visit&& visit) {
    if (box.empty()) return;
    const std::int64_t width = box.x1 - box.x0;
    stats.pairs_considered += static_cast<std::uint64_t>(box.area());
    // Counted in locals: the cells' stores could alias the caller's counters.
    std::uint64_t solid = 0, saturated = 0, culled = 0;
    for (int y = box.y0; y < box.y1; ++y) {
        const std::int64_t dy = y - from.y;
        const auto [x0, x1] = row_within(box, from, max_d2, y);
        culled += static_cast<std::uint64_t>(width - (x1 - x0));
        if (x0 >= x1) continue;
        acc.touch(y, x0, x1);
        const std::uint64_t* bits = obstacles.row_bits(y);
        Cell* cells = &acc.at(x0, y);  // cells[x - x0] is pixel (x, y)
        for (int x = x0; x < x1; ++x) {
            if (((bits[static_cast<std::size_t>(x) >> 6] >> (x & 63)) & 1u) != 0) {
                ++solid;
                continue;
            }
            Cell& cell = cells[x - x0];
            if (skip_saturated && is_saturated(cell)) {
                ++saturated;
                continue;
            }
            const std::int64_t dx = x - from.x;
            visit(x, y, dx * dx + dy * dy, cell);
        }
    }
    stats.obstacle_pixels += solid;
    stats.saturated += saturated;
    stats.culled_by_radius += culled;
}

// Rule 4 in place: light[k] = shade_channel(light[k], scene[k]) for k < n, the
// channels of a row of pixels (sixteen at a time where SSE2 is there).
void shade_channels(std::uint8_t* light, const std::uint8_t* scene, std::size_t n);

// Rule 2's second half for many factors: out[i] = contribution(color, k[i]) for
// i < n, with 0 <= k[i] <= 1; sixteen at a time where the CPU has SSSE3 (then
// contributions_vectorised() is true), else one by one.
void contributions(Color color, const float* k, std::size_t n, Color* out);
bool contributions_vectorised();

// Adds b's counters into a (the timings and thread count are left alone).
void add_counts(RenderStats& a, const RenderStats& b);

// Visits the pixels of `box` that `mask` holds, run by run along rows, calling
// add_run(cells, y, a, b) for each run [a, b) of row y, cells[k] being pixel
// (a + k, y) of acc; counts pairs_considered, culled_by_radius (pairs beyond
// max_d2), lit (pairs in runs) and shadowed (the rest within max_d2) into stats.
// The mask holds only pixels within max_d2; `Mask` is VisibilityMask
// (visibility/sweep.hpp; a template so that this header need not include it), or
// one without set_bounds() that may hold any pixel.
template <class Mask, class Cell, class AddRun>
void accumulate_runs(const Mask& mask, Box box, PixelLocation from, std::int64_t max_d2, Buffer<Cell>& acc,
                     RenderStats& stats, AddRun&& add_run) {
    if (box.empty()) return;
    std::uint64_t within = 0, count = 0;
    const auto visit_row = [&](int y, int x0, int x1) {
        Cell* cells = &acc.at(x0, y);  // cells[x - x0] is pixel (x, y)
        int first = x1, last = x0;     // the row's runs come left to right
        mask.for_each_run(y, x0, x1, [&](int a, int b) {
            count += static_cast<std::uint64_t>(b - a);
            first = std::min(first, a);
            last = b;
            add_run(cells + (a - x0), y, a, b);
        });
        if (first < last) acc.touch(y, first, last);
    };
    if (farthest_d2(from, box) <= max_d2) {
        // Every pixel of the box is within reach: only the rows the mask sets
        // something in need a visit (a light shut in by walls sets a few rows of
        // a reach as large as the image).
        within = static_cast<std::uint64_t>(box.area());
        int y0 = box.y0, y1 = box.y1;
        if constexpr (requires { mask.set_bounds(); }) {
            const Box set = mask.set_bounds();
            y0 = std::max(y0, set.y0);
            y1 = std::min(y1, set.y1);
        }
        for (int y = y0; y < y1; ++y) visit_row(y, box.x0, box.x1);
    } else {
        RowsWithin rows(box, from, max_d2);
        for (int y = box.y0; y < box.y1; ++y) {
            const auto [x0, x1] = rows.at(y);
            if (x0 >= x1) continue;
            within += static_cast<std::uint64_t>(x1 - x0);
            visit_row(y, x0, x1);
        }
    }
    stats.pairs_considered += static_cast<std::uint64_t>(box.area());
    stats.culled_by_radius += static_cast<std::uint64_t>(box.area()) - within;
    stats.lit += count;
    stats.shadowed += within - count;
}

}  // namespace raycaster::detail
