// The kernel: what one light does to one box of pixels. It is the only place that
// decides what a pixel receives; the engines only choose boxes and threads.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "raycaster/render.hpp"
#include "raycaster/zeroed_array.hpp"

namespace raycaster::detail {

// floor(sqrt(v)) for 0 <= v < 2^62, exactly (the double estimate corrected by integers).
inline std::int64_t integer_sqrt(std::int64_t v) {
    auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(v)));
    while (r > 0 && r * r > v) --r;
    while ((r + 1) * (r + 1) <= v) ++r;
    return r;
}

// An inclusive-exclusive pixel rectangle [x0, x1) x [y0, y1).
struct Box {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    constexpr bool empty() const { return x0 >= x1 || y0 >= y1; }
    constexpr std::int64_t area() const {
        return empty() ? 0 : std::int64_t{x1 - x0} * std::int64_t{y1 - y0};
    }
    constexpr Box intersect(Box o) const {
        return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    }
    // The smallest box holding both; an empty box is ignored.
    constexpr Box unite(Box o) const {
        if (empty()) return o;
        if (o.empty()) return *this;
        return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
    }
};

// The scene's obstacles, looked up by the kernels: a solid mask as bytes, the same
// as bits in rows and in columns (so that a scan for the next solid cell along a
// row or a column reads 64 cells a word), and optionally a summed-area table, so
// that "is there any obstacle in this box" costs four reads.
class ObstacleMap {
public:
    // Masks and the summed-area table (4 bytes per pixel) over the whole image.
    explicit ObstacleMap(const Image& scene);

    // Masks only, and only near `active`, so the cost follows the lights' reach:
    // they hold within the active boxes grown by two pixels. Farther out cells read
    // as open and any() does not count them, so callers must not ask there.
    ObstacleMap(const Image& scene, const std::vector<Box>& active);

    int width() const { return width_; }
    int height() const { return height_; }
    Box bounds() const { return {0, 0, width_, height_}; }

    // Cells outside the image are open (the walk never needs them; see walk.hpp).
    bool solid(int x, int y) const {
        return x >= 0 && y >= 0 && x < width_ && y < height_ && (flags_[index(x, y)] & kSolid) != 0;
    }
    bool solid_unchecked(int x, int y) const { return (flags_[index(x, y)] & kSolid) != 0; }
    // Row y's flags, indexed by x (0 <= y < height), and the solid bit of a flag.
    const std::uint8_t* row(int y) const { return flags_.data() + index(0, y); }
    static constexpr bool is_solid_flag(std::uint8_t flags) { return (flags & kSolid) != 0; }

    // Calls fn(x) for each solid cell (x, y) with x0 <= x <= x1, in increasing x;
    // cells outside the image are open.
    template <class Fn>
    void for_each_solid_in_row(int y, int x0, int x1, Fn&& fn) const {
        if (y < 0 || y >= height_) return;
        scan(row_bits_, row_words_, y, std::max(x0, 0), std::min(x1, width_ - 1), fn);
    }
    // Calls fn(y) for each solid cell (x, y) with y0 <= y <= y1, in increasing y.
    template <class Fn>
    void for_each_solid_in_column(int x, int y0, int y1, Fn&& fn) const {
        if (x < 0 || x >= width_) return;
        scan(column_bits_, column_words_, x, std::max(y0, 0), std::min(y1, height_ - 1), fn);
    }

    // True when no obstacle lies in `box` clipped to the image: O(1) with the
    // summed-area table, O(area) without.
    bool clear(Box box) const;
    bool any() const { return count_ > 0; }

private:
    std::size_t index(int x, int y) const {
        return static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x);
    }
    std::uint32_t sum_at(int x, int y) const {  // obstacles in [0, x) x [0, y)
        return table_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_ + 1) +
                      static_cast<std::size_t>(x)];
    }
    // The set bits a..b (inclusive) of line `line` of a bit table, in order.
    template <class Fn>
    static void scan(const ZeroedArray<std::uint64_t>& bits, std::size_t words, int line, int a, int b, Fn& fn) {
        if (a > b) return;
        const std::uint64_t* w = bits.data() + static_cast<std::size_t>(line) * words;
        std::size_t k = static_cast<std::size_t>(a) >> 6;
        const std::size_t last = static_cast<std::size_t>(b) >> 6;
        std::uint64_t word = w[k] & (~std::uint64_t{0} << (a & 63));
        for (;;) {
            if (k == last) word &= ~std::uint64_t{0} >> (63 - (b & 63));
            while (word != 0) {
                fn(static_cast<int>((k << 6) + static_cast<std::size_t>(__builtin_ctzll(word))));
                word &= word - 1;
            }
            if (k == last) return;
            word = w[++k];
        }
    }

    int width_;
    int height_;
    void allocate();
    void mark_solid(const Image& scene, Box run);
    void build_bits(Box area);  // row and column bits from the flags of `area`
    void build_summed_area();

    std::uint64_t count_ = 0;
    static constexpr std::uint8_t kSolid = 1;
    // Zeroed storage (zeroed_array.hpp): with active boxes only their pages are written.
    ZeroedArray<std::uint8_t> flags_;  // kSolid per pixel
    std::size_t row_words_ = 0, column_words_ = 0;  // words per row, per column
    ZeroedArray<std::uint64_t> row_bits_;     // bit x of row y: (x, y) is solid
    ZeroedArray<std::uint64_t> column_bits_;  // bit y of column x: (x, y) is solid
    ZeroedArray<std::uint32_t> table_;  // (width + 1) x (height + 1) prefix sums
};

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

// Light accumulated over a box of pixels, row-major. What a cell holds depends on
// the kernel (8-bit saturating channels for the course model); engines only ever
// create, fill and shade buffers through a Kernel.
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

// A LightBuffer of `Cell`s; `Cell` must offer saturating_add(Cell, Cell), which
// must be commutative and associative so that the order in which lights are added
// never matters.
template <class Cell>
class Buffer final : public LightBuffer {
public:
    // Zeroed cells without a pass over them: in a fresh block, pages that no light
    // reaches are never touched, so the box may be much larger than what is lit (a
    // reused block is cleared with a memset; zeroed_array.hpp).
    explicit Buffer(Box box)
        : LightBuffer(box), cells_(static_cast<std::size_t>(std::max<std::int64_t>(box.area(), 0))) {}

    Cell& at(int x, int y) { return cells_[offset(x, y)]; }
    const Cell& at(int x, int y) const { return cells_[offset(x, y)]; }

private:
    ZeroedArray<Cell> cells_;
};

// Work for one light that does not depend on the region being lit (its visibility
// mask, say): built once by Kernel::plan and shared read-only by every thread.
class LightSetup {
public:
    virtual ~LightSetup() = default;
};

// What one light does to one box of pixels, and how the result is shaded: the
// only place that decides what a pixel receives. Engines call it from any number
// of threads at once, each on its own buffer or its own region, so implementations
// keep no mutable state.
class Kernel {
public:
    virtual ~Kernel() = default;

    // A zeroed buffer covering `box`.
    virtual std::unique_ptr<LightBuffer> make_buffer(Box box) const = 0;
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

// Course shading of point lights, one sample per pixel: the course model (rules
// 1-9) bit for bit with course visibility, and `--visibility exact` with exact
// visibility. With prune, the light's reach is cut exactly (beyond it every
// contribution truncates to 0) and the visibility sweep (visibility/sweep.hpp)
// decides which pixels within it are lit; without prune every open pair is decided
// by the rule itself (the course walk or the exact traversal): the reference path.
class CourseKernel final : public Kernel {
public:
    // `visibility` is course or exact.
    CourseKernel(const Image& scene, const ObstacleMap& obstacles, bool prune,
                 Visibility visibility = Visibility::course)
        : scene_(scene), obstacles_(obstacles), prune_(prune), visibility_(visibility) {}

    std::unique_ptr<LightBuffer> make_buffer(Box box) const override;
    Box reach(const PreparedLight& light) const override;
    void light(const PreparedLight& light, Box region, LightBuffer& buf, RenderStats& stats) const override;
    std::unique_ptr<const LightSetup> plan(const PreparedLight& light, RenderStats& stats) const override;
    void light(const PreparedLight& light, const LightSetup* plan, Box region, LightBuffer& buf,
               RenderStats& stats) const override;
    void shade(const LightBuffer& buf, Box region, Image& out) const override;

private:
    // The plan for rays from `light` to `receivers` (within its reach).
    std::unique_ptr<const LightSetup> plan_for(const PreparedLight& light, Box receivers, RenderStats& stats) const;

    const Image& scene_;
    const ObstacleMap& obstacles_;
    bool prune_;
    Visibility visibility_;
};

// The pixels [x0, x1) of row y of `box` within squared distance max_d2 of `from`:
// |dx| <= reach, the largest with dx^2 <= max_d2 - dy^2; x0 == x1 when none is
// (max_d2 = INT64_MAX: no cull).
inline std::pair<int, int> row_within(Box box, PixelLocation from, std::int64_t max_d2, int y) {
    const std::int64_t dy = y - from.y;
    const std::int64_t left = max_d2 - dy * dy;
    if (left < 0) return {box.x0, box.x0};
    constexpr std::int64_t kNoCull = std::int64_t{1} << 62;  // beyond any image's d^2
    const std::int64_t reach = left >= kNoCull ? kNoCull : integer_sqrt(left);
    const int x0 = static_cast<int>(std::max<std::int64_t>(box.x0, from.x - reach));
    const int x1 = static_cast<int>(std::min<std::int64_t>(box.x1, from.x + reach + 1));
    return {x0, std::max(x0, x1)};
}

// The loop every kernel runs over a light's box: visits each pixel the light could
// still change, counting the others into `stats` (pairs_considered, obstacle_pixels,
// culled_by_radius, saturated). A pixel is skipped when d^2 exceeds max_d2 (pass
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
        const std::uint8_t* flags = obstacles.row(y);
        Cell* cells = &acc.at(x0, y);  // cells[x - x0] is pixel (x, y)
        for (int x = x0; x < x1; ++x) {
            if (ObstacleMap::is_solid_flag(flags[x])) {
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

// Adds b's counters into a (the timings and thread count are left alone).
void add_counts(RenderStats& a, const RenderStats& b);

// Visits the pixels of `box` that `mask` holds, run by run along rows, calling
// add_run(cells, y, a, b) for each run [a, b) of row y, cells[k] being pixel
// (a + k, y) of acc; counts pairs_considered, culled_by_radius (pairs beyond
// max_d2), lit (pairs in runs) and shadowed (the rest within max_d2) into stats.
// The mask holds only pixels within max_d2; `Mask` is VisibilityMask
// (visibility/sweep.hpp; a template so that this header need not include it).
template <class Mask, class Cell, class AddRun>
void accumulate_runs(const Mask& mask, Box box, PixelLocation from, std::int64_t max_d2, Buffer<Cell>& acc,
                     RenderStats& stats, AddRun&& add_run) {
    if (box.empty()) return;
    std::uint64_t within = 0, count = 0;
    for (int y = box.y0; y < box.y1; ++y) {
        const auto [x0, x1] = row_within(box, from, max_d2, y);
        if (x0 >= x1) continue;
        within += static_cast<std::uint64_t>(x1 - x0);
        Cell* cells = &acc.at(x0, y);  // cells[x - x0] is pixel (x, y)
        mask.for_each_run(y, x0, x1, [&](int a, int b) {
            count += static_cast<std::uint64_t>(b - a);
            add_run(cells + (a - x0), y, a, b);
        });
    }
    stats.pairs_considered += static_cast<std::uint64_t>(box.area());
    stats.culled_by_radius += static_cast<std::uint64_t>(box.area()) - within;
    stats.lit += count;
    stats.shadowed += within - count;
}

}  // namespace raycaster::detail
