// Visibility as one integer sweep per light: which pixels a light reaches, under
// the course's walk or under exact visibility, decided without a single walk.
//
// Both models are lattice problems about one fixed origin. Mirror the scene so
// that a pixel P lies at (u, v) from the light with u, v >= 0, and call the
// larger of the two the major distance i and the other the minor j (an octant:
// the major axis is x or y). Cell (c, k) in these local coordinates is the scene
// cell at major distance c and minor distance k, and a ray to P has slope
// s = j / i in [0, 1].
//
//   Course walk (walk.hpp, rule 8). The walk starts at L's cell corner and runs
//   parallel to the centre-to-centre line: in local coordinates along the segment
//   from (0, 0) to the lattice point (u, v) (for a negative direction the course
//   tests the cell on the far side of each boundary, which is the same as moving
//   the origin to the cell's other corner). It tests the cells whose interior
//   that segment crosses, in order, and stops on entering P's 3 x 3 block, which
//   happens at major coordinate i - 1. So an obstacle at (c, k) blocks P exactly
//   when c <= i - 2 and the open slope interval (k / (c + 1), (k + 1) / c)
//   contains s. L's own cell is never tested; the light's row and column (s = 0,
//   where the segment runs along cell edges) are the straight run of cells
//   between L and P's block, tested directly. Where the segment passes exactly
//   through a lattice corner, the walk goes diagonally (its 8 * epsilon corner
//   tolerance): a slope equal to an interval's end is not blocked, and two cells
//   that touch at a corner leave a zero-width window between them.
//
//   Exact visibility (exact.hpp). The open segment between the centres crosses
//   no obstacle interior: in local coordinates around L's centre, cell (c, k)
//   covers [c - 1/2, c + 1/2] x [k - 1/2, k + 1/2] and blocks the open slope
//   interval ((2k - 1) / (2c + 1), (2k + 1) / (2c - 1)), for every c <= i - 1.
//
// So per octant the sweep walks outward one major step at a time, keeping the
// slopes that are still lit as a sorted list of closed windows [lo, hi] between
// rationals with small integers. At step i it emits, for each window, the pixels
// j with lo <= j / i <= hi (compared by cross-multiplication, in 64-bit integers),
// and then cuts out of the windows the intervals of the solid cells of the column
// that the next step must see (a lag of two steps for the course, one for exact).
// Only the cells a window can see are read. The sweep stops when no window is
// left or the light's reach ends. No floating point and no division decides
// anything; cost is one step per emitted run plus one per solid cell that a
// window reaches.
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

#include "bits.hpp"
#include "kernel.hpp"
#include "raycaster/light.hpp"

namespace raycaster::detail {

enum class SweepModel : std::uint8_t {
    course,  // the course walk, bit for bit
    exact,   // the open segment between pixel centres
};

// What one sweep did, for RenderStats.
struct SweepCounts {
    std::uint64_t steps = 0;    // octant steps swept (one column or row of one octant)
    std::uint64_t windows = 0;  // windows visited, summed over the steps
    std::uint64_t runs = 0;     // lit runs emitted
    std::uint64_t cells = 0;    // solid cells that cut a window
    std::uint64_t walks = 0;    // course walks for the pixels the sweep cannot decide
    std::uint64_t walk_steps = 0;  // steps taken by those walks
    std::uint64_t clear_quadrants = 0;  // quadrants lit whole without a sweep: no obstacle near
    // What sweep_visibility's mask holds, for choosing how to add rule 2 to it (not
    // summed into RenderStats): the pixels it set, counted run by run (a pixel set
    // twice counts twice), and the largest d^2 among them (-1: none).
    std::uint64_t pixels = 0;
    std::int64_t farthest_d2 = -1;

    // Adds another sweep's (or octant's) counts to these.
    SweepCounts& operator+=(const SweepCounts& o) {
        steps += o.steps;
        windows += o.windows;
        runs += o.runs;
        cells += o.cells;
        walks += o.walks;
        walk_steps += o.walk_steps;
        clear_quadrants += o.clear_quadrants;
        pixels += o.pixels;
        farthest_d2 = std::max(farthest_d2, o.farthest_d2);
        return *this;
    }
};

// One bit per pixel of a box, row-major: which pixels a light reaches.
class VisibilityMask {
public:
    VisibilityMask() = default;
    explicit VisibilityMask(Box box);

    Box box() const { return box_; }
    bool test(int x, int y) const {
        const std::size_t bit = bit_index(x, y);
        return ((words_[bit >> 6] >> (bit & 63)) & 1u) != 0;
    }
    void set(int x, int y) {
        const std::size_t bit = bit_index(x, y);
        words_[bit >> 6] |= std::uint64_t{1} << (bit & 63);
        note(x, y, x + 1);
    }
    // Sets pixels [x0, x1) of row y (inside the box).
    void set_run(int y, int x0, int x1);
    // The same without growing set_bounds(), for a caller that sets many runs and
    // then grows it once with include(), by a box holding them all.
    void set_bits(int y, int x0, int x1);
    void include(Box b) {
        if (!b.empty()) note(b.x0, b.y0, b.x1, b.y1);
    }

    // Calls fn(x0, x1) for each maximal run [x0, x1) of set pixels of row y
    // within [from, to) (clipped to the box), left to right.
    template <class Fn>
    void for_each_run(int y, int from, int to, Fn&& fn) const;

    // Sets every pixel (x, y) whose bit (y, x) is set in `transposed`, a mask of the
    // transposed box.
    void merge_transposed(const VisibilityMask& transposed);

    // A box holding every pixel set so far (empty when none is): readers skip the
    // rows and columns outside it, so that reading a mask costs what it holds.
    Box set_bounds() const { return set_.empty() ? Box{} : set_; }

private:
    // set_ grown to hold [x0, x1) x [y0, y1) (not empty): no test for an empty set_,
    // whose sentinel ends lose every comparison (a sweep notes every run it emits).
    void note(int x0, int y0, int x1, int y1) {
        set_ = {.x0 = std::min(set_.x0, x0), .y0 = std::min(set_.y0, y0), .x1 = std::max(set_.x1, x1),
                .y1 = std::max(set_.y1, y1)};
    }
    void note(int x0, int y, int x1) { note(x0, y, x1, y + 1); }

    std::size_t bit_index(int x, int y) const {
        return static_cast<std::size_t>(y - box_.y0) * row_bits_ + static_cast<std::size_t>(x - box_.x0);
    }

    Box box_;
    // set_bounds(); empty, the ends that every set pixel moves.
    Box set_{.x0 = std::numeric_limits<int>::max(), .y0 = std::numeric_limits<int>::max(),
             .x1 = std::numeric_limits<int>::min(), .y1 = std::numeric_limits<int>::min()};
    std::size_t row_bits_ = 0;  // bits per row, a multiple of 64
    ZeroedArray<std::uint64_t> words_;  // zeroed_array.hpp: warm blocks reused from one light to the next
};

// The pixels of `targets` (clipped to the image) within squared distance max_d2
// (>= 0) of `light` that `light` reaches under `model`, set in the returned mask,
// whose box is `targets` clipped to the image. (The octants whose major axis is x
// emit columns: they are kept in a transposed mask while sweeping, so that every
// emitted run is a range of bits, and merged in 64 x 64 blocks at the end.) Pixels within one pixel of the light
// are always reached; solid pixels may be set too (they shade to black whatever
// they receive). Reads obstacles only inside the box spanned by the light and the
// targets, grown by one pixel. Precondition: `light` lies in the image.
VisibilityMask sweep_visibility(const ObstacleMap& obstacles, PixelLocation light, Box targets,
                                std::int64_t max_d2, SweepModel model, SweepCounts& counts);

// Adds what a sweep did to a render's statistics.
void add_sweep_counts(RenderStats& stats, const SweepCounts& counts);

inline void VisibilityMask::set_run(int y, int x0, int x1) {
    if (x0 >= x1) return;
    note(x0, y, x1);
    set_bits(y, x0, x1);
}

inline void VisibilityMask::set_bits(int y, int x0, int x1) {
    if (x0 >= x1) return;
    std::uint64_t* row = words_.data() + static_cast<std::size_t>(y - box_.y0) * (row_bits_ >> 6);
    const auto a = static_cast<std::size_t>(x0 - box_.x0), b = static_cast<std::size_t>(x1 - box_.x0);  // [a, b)
    const std::size_t wa = a >> 6, wb = (b - 1) >> 6;
    const std::uint64_t first = ~std::uint64_t{0} << (a & 63);
    const std::uint64_t last = ~std::uint64_t{0} >> (63 - ((b - 1) & 63));
    if (wa == wb) {
        row[wa] |= first & last;
        return;
    }
    row[wa] |= first;
    for (std::size_t w = wa + 1; w < wb; ++w) row[w] = ~std::uint64_t{0};
    row[wb] |= last;
}

template <class Fn>
void VisibilityMask::for_each_run(int y, int from, int to, Fn&& fn) const {
    const Box set = set_bounds();
    const int lo = std::max(from, set.x0) - box_.x0;
    const int hi = std::min(to, set.x1) - box_.x0;
    if (lo >= hi || y < set.y0 || y >= set.y1) return;
    const std::uint64_t* row = words_.data() + static_cast<std::size_t>(y - box_.y0) * (row_bits_ >> 6);
    for_each_set_run(row, lo, hi, [&](int a, int b) { fn(box_.x0 + a, box_.x0 + b); });
}

}  // namespace raycaster::detail
