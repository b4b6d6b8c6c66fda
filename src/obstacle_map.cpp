// The obstacle map: the scene's solid cells as row and column bits, built band by
// band by the threads of a render, and its summed-area table.
#include "obstacle_map.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>  // SSSE3 and AVX-512BW with BMI2, each used where the CPU has it (mark_solid)
#endif

#include "bits.hpp"
#include "engines/spans.hpp"
#include "engines/threads.hpp"
#include "raycaster/color.hpp"

namespace raycaster::detail {
ObstacleMap::ObstacleMap(const Image& scene)
    : width_(scene.width()), height_(scene.height()), scene_(&scene), areas_{bounds()} {
    allocate();
    build();
    build_summed_area();
}

ObstacleMap::ObstacleMap(const Image& scene, const std::vector<Box>& active)
    : ObstacleMap(scene, active, Deferred{}) {
    build();
}

ObstacleMap::ObstacleMap(const Image& scene, const std::vector<Box>& active, Deferred)
    : width_(scene.width()), height_(scene.height()), scene_(&scene) {
    allocate();
    for (const Box& b : active) {
        const Box wider = Box{b.x0 - 2, b.y0 - 2, b.x1 + 2, b.y1 + 2}.intersect(bounds());
        if (!wider.empty()) areas_.push_back(wider);
    }
}

void ObstacleMap::build() {
    const std::size_t parts = column_words_;  // one per band of 64 rows, as a column's words are
    for (std::size_t p; (p = next_part_.fetch_add(1, std::memory_order_relaxed)) < parts;) {
        // Counted even if building it throws (say bad_alloc), so that no thread
        // waits for it for ever: the exception fails the render, whose threads
        // finish with what they have.
        struct Counted {
            std::atomic<std::size_t>& built;
            ~Counted() { built.fetch_add(1, std::memory_order_release); }
        } counted{.built = parts_built_};
        build_part(p);
    }
    // Parts another thread is still building: a band of 64 rows takes microseconds.
    spin_until([&] { return parts_built_.load(std::memory_order_acquire) >= parts; });
}

void ObstacleMap::build_part(std::size_t part) {
    const int y0 = static_cast<int>(part) * 64;
    const Box band{0, y0, width_, std::min(height_, y0 + 64)};
    bool found = false;
    for_each_covered_run(areas_, band, [&](Box run) { found = mark_solid(*scene_, run) || found; });
    if (found) {
        if (!any_.load(std::memory_order_relaxed)) any_.store(true, std::memory_order_relaxed);
        build_columns(part);
    }
}

void ObstacleMap::allocate() {
    row_words_ = (static_cast<std::size_t>(width_) + 63) / 64;
    column_words_ = (static_cast<std::size_t>(height_) + 63) / 64;
    row_bits_ = ZeroedArray<std::uint64_t>(row_words_ * static_cast<std::size_t>(height_));
    column_bits_ = ZeroedArray<std::uint64_t>(column_words_ * static_cast<std::size_t>(width_));
}

namespace {

// Rule 1 bounds the sum of a pixel's channels: a pixel is solid when r + g + b is
// at most this (taken from is_obstacle itself, so that the two cannot disagree:
// the largest single channel that is solid on its own); -1 when nothing is.
constexpr int largest_solid_sum() {
    int c = 255;
    while (c >= 0 && !is_obstacle(Color{.r = static_cast<std::uint8_t>(c)})) --c;
    return c;
}

#if defined(__x86_64__) || defined(__i386__)
// The solid bits of the 16 pixels at px (48 bytes), bit k for pixel k: the three
// channels gathered into a vector each (SSSE3's byte shuffle), summed with
// saturation (a sum that saturates is far above the bound) and compared with it.
__attribute__((target("ssse3"))) std::uint32_t solid16(const Color* px) {
    const auto* p = reinterpret_cast<const __m128i*>(px);
    const __m128i v0 = _mm_loadu_si128(p), v1 = _mm_loadu_si128(p + 1), v2 = _mm_loadu_si128(p + 2);
    constexpr char z = -1;  // a shuffle index that yields 0
    // Channel c of pixel k is byte 3k + c of the 48: each channel's bytes from the
    // three vectors (no lambda: it would not inherit the target).
    const __m128i r = _mm_or_si128(
        _mm_or_si128(_mm_shuffle_epi8(v0, _mm_setr_epi8(0, 3, 6, 9, 12, 15, z, z, z, z, z, z, z, z, z, z)),
                     _mm_shuffle_epi8(v1, _mm_setr_epi8(z, z, z, z, z, z, 2, 5, 8, 11, 14, z, z, z, z, z))),
        _mm_shuffle_epi8(v2, _mm_setr_epi8(z, z, z, z, z, z, z, z, z, z, z, 1, 4, 7, 10, 13)));
    const __m128i g = _mm_or_si128(
        _mm_or_si128(_mm_shuffle_epi8(v0, _mm_setr_epi8(1, 4, 7, 10, 13, z, z, z, z, z, z, z, z, z, z, z)),
                     _mm_shuffle_epi8(v1, _mm_setr_epi8(z, z, z, z, z, 0, 3, 6, 9, 12, 15, z, z, z, z, z))),
        _mm_shuffle_epi8(v2, _mm_setr_epi8(z, z, z, z, z, z, z, z, z, z, z, 2, 5, 8, 11, 14)));
    const __m128i b = _mm_or_si128(
        _mm_or_si128(_mm_shuffle_epi8(v0, _mm_setr_epi8(2, 5, 8, 11, 14, z, z, z, z, z, z, z, z, z, z, z)),
                     _mm_shuffle_epi8(v1, _mm_setr_epi8(z, z, z, z, z, 1, 4, 7, 10, 13, z, z, z, z, z, z))),
        _mm_shuffle_epi8(v2, _mm_setr_epi8(z, z, z, z, z, z, z, z, z, z, 0, 3, 6, 9, 12, 15)));
    const __m128i sum = _mm_adds_epu8(_mm_adds_epu8(r, g), b);
    const __m128i bound = _mm_set1_epi8(static_cast<char>(largest_solid_sum()));
    // sum <= bound exactly where min(sum, bound) == sum.
    return static_cast<std::uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_min_epu8(sum, bound), sum)));
}

#endif

// pext of 64-bit words exists on x86-64 only.
#if defined(__x86_64__)
// The 64 bytes of p + at..at + 63 whose sum with the next two is at most `bound`,
// as a mask (bit i: byte at + i).
__attribute__((target("avx512bw"))) std::uint64_t triple_sums_within(const std::uint8_t* p, int at, __m512i bound) {
    const __m512i sum = _mm512_adds_epu8(_mm512_adds_epu8(_mm512_loadu_si512(p + at), _mm512_loadu_si512(p + at + 1)),
                                         _mm512_loadu_si512(p + at + 2));
    return _mm512_cmple_epu8_mask(sum, bound);
}

// Every third bit from bit `first` on.
constexpr std::uint64_t every_third_bit(int first) {
    std::uint64_t m = 0;
    for (int i = first; i < 64; i += 3) m |= std::uint64_t{1} << i;
    return m;
}

// The solid bits of the 64 pixels at px (192 bytes), bit k for pixel k, reading
// two bytes past them (the caller's to provide). Summed with saturation at every
// byte offset i, bytes i, i + 1 and i + 2 are pixel k's r + g + b where i = 3k:
// the mask of sums within the bound, taken 64 offsets at a time, holds pixel k's
// bit at offset 3k, and BMI2's pext gathers every third one: offsets 0, 3, .., 63
// (pixels 0-21), then 66, .., 126 (22-42) and 129, .., 189 (43-63).
__attribute__((target("avx512bw,bmi2"))) std::uint64_t solid64(const Color* px) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(px);
    const __m512i bound = _mm512_set1_epi8(static_cast<char>(largest_solid_sum()));
    return _pext_u64(triple_sums_within(p, 0, bound), every_third_bit(0)) |
           _pext_u64(triple_sums_within(p, 64, bound), every_third_bit(2)) << 22 |
           _pext_u64(triple_sums_within(p, 128, bound), every_third_bit(1)) << 43;
}

#endif

}  // namespace

bool ObstacleMap::wide_vectorised() {
#if defined(__x86_64__)
    static const bool yes =
        largest_solid_sum() >= 0 && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("bmi2");
    return yes;
#else
    return false;
#endif
}

bool ObstacleMap::vectorised() {
#if defined(__x86_64__) || defined(__i386__)
    static const bool yes = largest_solid_sum() >= 0 && __builtin_cpu_supports("ssse3");
    return yes;
#else
    return false;
#endif
}

bool ObstacleMap::mark_solid(const Image& scene, Box run) {
    static_assert(sizeof(Color) == 3, "Color is three packed bytes");
    const std::size_t w = static_cast<std::size_t>(width_);
    const bool wide = vectorised(), wider = wide_vectorised();
    std::uint64_t found = 0;  // some bit of every word found
    for (int y = run.y0; y < run.y1; ++y) {
        const Color* px = scene.pixels().data() + static_cast<std::size_t>(y) * w;
        std::uint64_t* bits = row_bits_.data() + static_cast<std::size_t>(y) * row_words_;
        // A word of bits at a time, without a branch per pixel (dense scenes mix
        // solid and open cells unpredictably).
        for (int x = run.x0; x < run.x1;) {
            const int word_end = (x | 63) + 1;  // the end of x's word
            const int end = std::min(run.x1, word_end);
            std::uint64_t word = 0;
#if defined(__x86_64__)
            if (wider && (x & 63) == 0 && end == word_end && (end < width_ || y + 1 < height_)) {
                // A whole word at once: its 64 pixels, and two bytes after them
                // (the next pixel's, in this row or the next), lie in the image.
                word = solid64(px + x);
            } else if (wider && word_end <= width_ && (word_end < width_ || y + 1 < height_)) {
                // Part of a word (a faint light's reach), read whole as above and the
                // cells outside [x, end) masked off: the map of large.png for the
                // assignment's 8 lights of 42 took 3.15-3.23 us against 3.40 in groups
                // of sixteen (a loop, AMD EPYC, 2026-12-22).
                word = solid64(px + (x & ~63)) & (~std::uint64_t{0} << (x & 63)) &
                       (~std::uint64_t{0} >> (63 - ((end - 1) & 63)));
            } else
#endif
#if defined(__x86_64__) || defined(__i386__)
            if (wide) {
                // Sixteen at a time from x's group of sixteen (aligned in the row) as
                // long as the group lies in the row, the cells outside [x, end)
                // masked off; the row's last partial group one by one.
                const int last_group = width_ & ~15;  // groups at or past it overrun the row
                int g = x & ~15;
                for (; g < end && g < last_group; g += 16) word |= std::uint64_t{solid16(px + g)} << (g & 63);
                for (int k = std::max(g, x); k < end; ++k) word |= std::uint64_t{is_obstacle(px[k])} << (k & 63);
                const std::uint64_t from = ~std::uint64_t{0} << (x & 63);
                const std::uint64_t to = ~std::uint64_t{0} >> (63 - ((end - 1) & 63));
                word &= from & to;
            } else
#endif
            {
                for (int k = x; k < end; ++k) word |= std::uint64_t{is_obstacle(px[k])} << (k & 63);
            }
            bits[static_cast<std::size_t>(end - 1) >> 6] |= word;
            found |= word;
            x = end;
        }
    }
    return found != 0;
}

void ObstacleMap::build_columns(std::size_t by) {
    // The columns as the 64 x 64 blocks of the rows, transposed: the blocks of
    // this band of rows that meet an area.
    const std::size_t block_columns = row_words_;
    std::vector<bool> wanted(block_columns, false);
    const int y0 = static_cast<int>(by) * 64, y1 = y0 + 64;
    for (const Box& a : areas_) {
        if (a.y1 <= y0 || a.y0 >= y1) continue;
        for (auto bx = static_cast<std::size_t>(a.x0) / 64; bx <= static_cast<std::size_t>(a.x1 - 1) / 64; ++bx) {
            wanted[bx] = true;
        }
    }
    std::uint64_t block[64];
    const auto height = static_cast<std::size_t>(height_), width = static_cast<std::size_t>(width_);
    for (std::size_t bx = 0; bx < block_columns; ++bx) {
        if (!wanted[bx]) continue;
        bool any = false;
        for (std::size_t r = 0; r < 64; ++r) {  // block[r] bit c: cell (64 bx + c, 64 by + r)
            const std::size_t y = by * 64 + r;
            block[r] = y < height ? row_bits_[y * row_words_ + bx] : 0;
            any = any || block[r] != 0;
        }
        if (!any) continue;
        transpose64(block);  // block[c] bit r: the same cell
        for (std::size_t c = 0; c < 64 && bx * 64 + c < width; ++c) {
            column_bits_[by * width + bx * 64 + c] = block[c];
        }
    }
}

void ObstacleMap::build_summed_area() {
    const std::size_t w = static_cast<std::size_t>(width_);
    table_ = ZeroedArray<std::uint32_t>((w + 1) * (static_cast<std::size_t>(height_) + 1));
    for (int y = 0; y < height_; ++y) {
        std::uint32_t row = 0;
        const std::uint64_t* bits = row_bits(y);
        const std::uint32_t* above = &table_[static_cast<std::size_t>(y) * (w + 1)];
        std::uint32_t* here = &table_[static_cast<std::size_t>(y + 1) * (w + 1)];
        for (std::size_t x = 0; x < w; ++x) {
            row += static_cast<std::uint32_t>((bits[x >> 6] >> (x & 63)) & 1u);
            here[x + 1] = above[x + 1] + row;
        }
    }
}

bool ObstacleMap::clear(Box box) const {
    const Box b = box.intersect(bounds());
    if (b.empty() || !any_) return true;
    if (!table_.empty()) {
        return sum_at(b.x1, b.y1) - sum_at(b.x0, b.y1) - sum_at(b.x1, b.y0) + sum_at(b.x0, b.y0) == 0;
    }
    for (int y = b.y0; y < b.y1; ++y) {
        if (any_set(row_bits(y), b.x0, b.x1)) return false;
    }
    return true;
}

}  // namespace raycaster::detail
