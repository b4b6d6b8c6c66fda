// The obstacle map: the scene's solid cells (rule 1) as bits, built once per render.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "bits.hpp"
#include "box.hpp"
#include "raycaster/image.hpp"
#include "raycaster/zeroed_array.hpp"

namespace raycaster::detail {

// The scene's obstacles, looked up by the kernel and the visibility sweeps: solid
// cells as bits in rows and
// in columns (so that a scan for the next solid cell along a row or a column reads
// 64 cells a word), and optionally a summed-area table, so that "is there any
// obstacle in this box" costs four reads.
class ObstacleMap {
public:
    // Bits and the summed-area table (4 bytes per pixel) over the whole image.
    explicit ObstacleMap(const Image& scene);

    // Bits only, and only near `active`, so the cost follows the lights' reach:
    // they hold within the active boxes grown by two pixels. Farther out cells read
    // as open and any() does not count them, so callers must not ask there.
    ObstacleMap(const Image& scene, const std::vector<Box>& active);

    // As above, but built only by build(), which the threads of an engine share.
    // `scene` must outlive the building.
    struct Deferred {};
    ObstacleMap(const Image& scene, const std::vector<Box>& active, Deferred);

    // Builds the parts (bands of 64 rows) that no thread has taken yet, then waits
    // until every part is built: a thread may read the map once this returns. Any
    // number of threads may call it, at once and more than once; a thread that comes
    // late finds it all built and returns at once.
    void build();

    int width() const { return width_; }
    int height() const { return height_; }
    Box bounds() const { return {0, 0, width_, height_}; }

    // Cells outside the image are open (the walk never needs them; see walk.hpp).
    bool solid(int x, int y) const {
        return x >= 0 && y >= 0 && x < width_ && y < height_ && solid_unchecked(x, y);
    }
    bool solid_unchecked(int x, int y) const {
        const std::uint64_t word = row_bits(y)[static_cast<std::size_t>(x) >> 6];
        return ((word >> (x & 63)) & 1u) != 0;
    }
    // Row y's bits (0 <= y < height): bit x & 63 of word x >> 6 is cell (x, y).
    const std::uint64_t* row_bits(int y) const {
        return row_bits_.data() + static_cast<std::size_t>(y) * row_words_;
    }

    // Calls fn(a, b) for each run [a, b) of solid cells of row y within [x0, x1),
    // left to right (0 <= y < height, 0 <= x0, x1 <= width).
    template <class Fn>
    void for_each_solid_run(int y, int x0, int x1, Fn&& fn) const {
        for_each_set_run(row_bits(y), x0, x1, fn);
    }

    // Row y's or column x's cells as a line of bits: cell v (0 <= v < size) is bit
    // v & 63 of words[(v >> 6) * stride]. Outside the image, a line of no cells.
    struct BitLine {
        const std::uint64_t* words = nullptr;
        std::size_t stride = 1;
        int size = 0;
    };
    BitLine row_line(int y) const {
        if (y < 0 || y >= height_) return {};
        return {.words = row_bits(y), .stride = 1, .size = width_};
    }
    BitLine column_line(int x) const {
        if (x < 0 || x >= width_) return {};
        return {.words = column_bits_.data() + x, .stride = static_cast<std::size_t>(width_), .size = height_};
    }

    // Whether the bits are found sixteen pixels at a time (SSSE3, where the CPU has
    // it) rather than one by one, and whether whole words of 64 are found at once
    // (AVX-512BW and BMI2, where the CPU has them; the rest of a row sixteen or one
    // at a time); all give the same bits.
    static bool vectorised();
    static bool wide_vectorised();

    // True when no obstacle lies in `box` clipped to the image: O(1) with the
    // summed-area table, O(area) without.
    bool clear(Box box) const;
    bool any() const { return any_.load(std::memory_order_relaxed); }

private:
    std::uint32_t sum_at(int x, int y) const {  // obstacles in [0, x) x [0, y)
        return table_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_ + 1) +
                      static_cast<std::size_t>(x)];
    }

    int width_;
    int height_;
    void allocate();
    void build_part(std::size_t part);
    bool mark_solid(const Image& scene, Box run);  // the row bits of `run`; true if some cell is solid
    void build_columns(std::size_t block_row);     // the column bits of areas_ in rows 64 block_row..
    void build_summed_area();

    const Image* scene_ = nullptr;  // while building
    std::vector<Box> areas_;        // where the bits hold (within the image)
    // Each on a cache line of its own: a thread that has built its parts polls
    // parts_built_ while the others take and count theirs. Sharing one line, the
    // two threads' parts of large.png took 2.9-3.6 us each against 2.1 on one
    // thread, and the map 12.3 us against 13.7; apart, 2.6-3.0 and 10.7 (a loop,
    // AMD EPYC, 2 vCPUs, 2026-12-22).
    alignas(64) std::atomic<std::size_t> next_part_{0};
    alignas(64) std::atomic<std::size_t> parts_built_{0};
    alignas(64) std::atomic<bool> any_{false};  // some cell is solid
    // Zeroed storage (zeroed_array.hpp): with active boxes only their pages are written.
    alignas(64) std::size_t row_words_ = 0;  // words per row (on a line apart from any_)
    std::size_t column_words_ = 0;          // words per column
    ZeroedArray<std::uint64_t> row_bits_;  // bit x & 63 of word y * row_words + x / 64: (x, y) is solid
    // Bit y & 63 of word (y / 64) * width + x: (x, y) is solid. Band-major (a
    // band's words for every column together, a column's at a stride of width), so
    // that threads building different bands of rows write to different cache lines.
    ZeroedArray<std::uint64_t> column_bits_;
    ZeroedArray<std::uint32_t> table_;  // (width + 1) x (height + 1) prefix sums
};

}  // namespace raycaster::detail
