#include "visibility/sweep.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <numeric>

#include "visibility/coverage.hpp"

#include "bits.hpp"
#include "raycaster/walk.hpp"

namespace raycaster::detail {

VisibilityMask::VisibilityMask(Box box) : box_(box.empty() ? Box{} : box) {
    if (box_.empty()) return;
    row_bits_ = (static_cast<std::size_t>(box_.x1 - box_.x0) + 63) / 64 * 64;
    words_ = ZeroedArray<std::uint64_t>(row_bits_ / 64 * static_cast<std::size_t>(box_.y1 - box_.y0));
}

void VisibilityMask::merge_transposed(const VisibilityMask& t) {
    if (t.set_.empty()) return;
    const std::size_t t_words = t.row_bits_ >> 6, words = row_bits_ >> 6;
    const std::size_t t_rows = static_cast<std::size_t>(t.box_.y1 - t.box_.y0);  // = this width
    const std::size_t rows = static_cast<std::size_t>(box_.y1 - box_.y0);        // = t's width
    std::uint64_t block[64];
    // Block (bx, by): t's rows 64 bx.. (our columns), t's word by (our rows 64 by..);
    // only the blocks that meet what t holds.
    const auto word_of = [](int at, int origin) { return static_cast<std::size_t>(at - origin) / 64; };
    const std::size_t bx0 = word_of(t.set_.y0, t.box_.y0), bx1 = word_of(t.set_.y1 - 1, t.box_.y0) + 1;
    const std::size_t by0 = word_of(t.set_.x0, t.box_.x0), by1 = word_of(t.set_.x1 - 1, t.box_.x0) + 1;
    for (std::size_t bx = bx0; bx < bx1; ++bx) {
        for (std::size_t by = by0; by < by1; ++by) {
            bool any = false;
            for (std::size_t r = 0; r < 64; ++r) {
                const std::size_t row = bx * 64 + r;
                block[r] = row < t_rows ? t.words_[row * t_words + by] : 0;
                any = any || block[r] != 0;
            }
            if (!any) continue;
            transpose64(block);
            for (std::size_t c = 0; c < 64 && by * 64 + c < rows; ++c) words_[(by * 64 + c) * words + bx] |= block[c];
        }
    }
    // t's pixel (y, x) is this one's (x, y).
    note(t.set_.y0, t.set_.x0, t.set_.y1, t.set_.x1);
}

namespace {

// `n` pixels set in the mask, the farthest at squared distance d2.
void note_set(SweepCounts& counts, std::int64_t d2, std::uint64_t n) {
    counts.pixels += n;
    counts.farthest_d2 = std::max(counts.farthest_d2, d2);
}

// A slope n / d with d > 0. Numerators and denominators stay below a few times the
// image size, so products of two fit in 64 bits with room to spare.
struct Slope {
    std::int64_t n = 0;
    std::int64_t d = 1;
};
bool operator<(Slope a, Slope b) { return a.n * b.d < b.n * a.d; }
bool operator<=(Slope a, Slope b) { return a.n * b.d <= b.n * a.d; }
bool same(Slope a, Slope b) { return a.n * b.d == b.n * a.d; }

// The closed range of lit slopes [lo, hi]; lo == hi is a ray between two cells that
// touch at a corner.
struct Window {
    Slope lo;
    Slope hi;
};

std::int64_t floor_div(std::int64_t a, std::int64_t b) { return a / b; }            // a >= 0, b > 0
std::int64_t ceil_div(std::int64_t a, std::int64_t b) { return (a + b - 1) / b; }   // a >= 0, b > 0

// A window's pixels at step i: j from a = ceil(lo i) to b = floor(hi i), with the
// remainders ra = a lo.d - lo.n i and rb = hi.n i - b hi.d, each in [0, d). Since
// 0 <= lo, hi <= 1, step i + 1's follow from them with an addition and at most one
// correction each: a window costs a division only in the step it is made.
struct WindowPixels {
    std::int64_t i = 0;  // the step they are for; 0: not known yet
    std::int64_t a = 0, ra = 0, b = 0, rb = 0;
};

WindowPixels pixels_at(const Window& w, std::int64_t i) {
    const std::int64_t a = ceil_div(w.lo.n * i, w.lo.d), b = floor_div(w.hi.n * i, w.hi.d);
    return {.i = i, .a = a, .ra = a * w.lo.d - w.lo.n * i, .b = b, .rb = w.hi.n * i - b * w.hi.d};
}

void advance(const Window& w, WindowPixels& p) {
    ++p.i;
    p.ra -= w.lo.n;
    if (p.ra < 0) p.ra += w.lo.d, ++p.a;
    p.rb += w.hi.n;
    if (p.rb >= w.hi.d) p.rb -= w.hi.d, ++p.b;
}

// Analytic coverage (coverage.hpp): pixel j of step i spans the slopes
// [(2j - 1) / (2i + 1), (2j + 1) / (2i - 1)], and its part in an octant is that
// range clipped to [0, 1]. For a window [lo, hi] (0 <= lo < hi <= 1):
//   the first pixel whose part meets (lo, hi):  (2j + 1) / (2i - 1) > lo;
//   the last one:                               (2j - 1) / (2i + 1) < hi.
// Both follow from the window's own pixels p at step i (a = ceil(lo i), b =
// floor(hi i)) without a division: pixel a's part meets (lo, hi), since
// (2a + 1) / (2i - 1) > a / i >= lo, and pixel a - 2's does not, since
// lo (2i - 1) > 2 (a - 1) - lo >= 2a - 3 (lo <= 1): the first is a - 1 or a.
// Likewise the last is b or b + 1 (hi <= 1).
std::int64_t first_touch(const Window& w, std::int64_t i, const WindowPixels& p) {
    return (2 * p.a - 1) * w.lo.d > w.lo.n * (2 * i - 1) ? p.a - 1 : p.a;
}
std::int64_t last_touch(const Window& w, std::int64_t i, const WindowPixels& p) {
    return (2 * p.b + 1) * w.hi.d < w.hi.n * (2 * i + 1) ? p.b + 1 : p.b;
}
//   the first whose whole part lies in [lo, hi]: max((2j - 1) / (2i + 1), 0) >= lo;
//   the last one:                               min((2j + 1) / (2i - 1), 1) <= hi.
// Both lie within two pixels of the first and last touching ones, since
// (2j + 3) / (2i + 1) >= (2j + 1) / (2i - 1) for j <= i - 1: they are found from
// those (`near`, within [0, i]) by cross-multiplication, without a division.
std::int64_t full_from(const Window& w, std::int64_t i, std::int64_t near) {
    if (w.lo.n == 0) return 0;
    const auto starts_in = [&](std::int64_t j) { return (2 * j - 1) * w.lo.d >= w.lo.n * (2 * i + 1); };
    std::int64_t j = std::max<std::int64_t>(near, 1);
    while (!starts_in(j)) ++j;  // at most two steps
    while (j > 1 && starts_in(j - 1)) --j;
    return j;
}
std::int64_t full_to(const Window& w, std::int64_t i, std::int64_t near) {
    if (w.hi.n >= w.hi.d) return i;
    const auto ends_in = [&](std::int64_t j) { return (2 * j + 1) * w.hi.d <= w.hi.n * (2 * i - 1); };
    std::int64_t j = std::min(near, i);
    while (j >= 0 && !ends_in(j)) --j;  // at most two steps
    while (j + 1 < i && ends_in(j + 1)) ++j;
    return j;
}

// What the octants of one coverage sweep hand back besides the fully lit runs.
struct CoverageSink {
    // The pixels on the eight rays where two octants meet (the light's row and
    // column, both ways, and the four diagonals), by line and major distance i:
    // each of the two octants that share one gives its half.
    struct Half {
        double f = 0;         // the lit area of the halves given so far
        std::uint8_t parts = 0;  // halves given (one per octant that lights some of it)
        std::uint8_t whole = 0;  // of which wholly lit (f = 1/2 each)
    };
    // Ready for a light of this reach: every half empty, no interior pixel. A
    // thread keeps its sink from one light to the next (allocating and clearing
    // the lines anew cost as much as a light's partial pixels), so only the lines
    // up to where the last light gave halves are cleared.
    void reset(std::size_t reach) {
        for (std::size_t line = 0; line < 8 && !halves.empty(); ++line) {
            std::fill_n(halves.begin() + static_cast<std::ptrdiff_t>(line * stride), last[line] + 1, Half{});
            last[line] = 0;
        }
        interior.clear();
        // Grown before the stride changes, so that a failed allocation leaves the
        // lines as the last light left them (and cleared).
        if (halves.size() < 8 * (reach + 1)) halves.resize(8 * (reach + 1));
        stride = reach + 1;
    }
    // Gives the memory back when the lines or the list of partial pixels take
    // more than kKept bytes (the lines: a reach of more than 8191 pixels), so that
    // what a thread keeps between lights stays small.
    void release_if_large() {
        if (halves.size() * sizeof(Half) > kKept) {
            halves = {};
            std::fill(std::begin(last), std::end(last), std::size_t{0});
        }
        if (interior.capacity() * sizeof(PartialPixel) > kKept) interior = {};
    }
    static constexpr std::size_t kKept = std::size_t{1} << 20;
    // Line `line`'s pixel i, to give a half to.
    Half& give(int line, std::int64_t i) {
        const auto at = static_cast<std::size_t>(i);
        last[line] = std::max(last[line], at);
        return halves[static_cast<std::size_t>(line) * stride + at];
    }
    const Half& half(int line, std::size_t i) const { return halves[static_cast<std::size_t>(line) * stride + i]; }
    std::size_t stride = 0;              // i = 0 .. reach on each line
    std::vector<Half> halves;            // line-major, at least 8 strides; empty past each line's last
    std::size_t last[8] = {};            // the farthest i given on each line (the rest are empty)
    std::vector<PartialPixel> interior;  // partial pixels inside an octant
};

// One octant: local (i, j) is the pixel at major distance i and minor distance j.
struct Octant {
    int sx = 1, sy = 1;      // the quadrant's directions
    bool transposed = false; // the major axis is y
    bool owns_axis = false;  // emits j = 0 (the light's row or column)
    bool owns_diagonal = false;  // emits j = i

    int x(PixelLocation l, std::int64_t i, std::int64_t j) const {
        return l.x + sx * static_cast<int>(transposed ? j : i);
    }
    int y(PixelLocation l, std::int64_t i, std::int64_t j) const {
        return l.y + sy * static_cast<int>(transposed ? i : j);
    }
};

// Calls fn(v) for the set bits v of `line` with a <= v <= b (0 <= a <= b <
// line.size), in increasing (scan_up) or decreasing (scan_down) order, until fn
// returns false.
template <class Fn>
void scan_up(const ObstacleMap::BitLine& line, int a, int b, Fn&& fn) {
    auto k = static_cast<std::size_t>(a) >> 6;
    const std::size_t last = static_cast<std::size_t>(b) >> 6;
    std::uint64_t word = line.words[k * line.stride] & (~std::uint64_t{0} << (a & 63));
    for (;;) {
        if (k == last) word &= ~std::uint64_t{0} >> (63 - (b & 63));
        for (; word != 0; word &= word - 1) {
            if (!fn(static_cast<int>((k << 6) + static_cast<std::size_t>(__builtin_ctzll(word))))) return;
        }
        if (k == last) return;
        word = line.words[++k * line.stride];
    }
}
template <class Fn>
void scan_down(const ObstacleMap::BitLine& line, int a, int b, Fn&& fn) {
    auto k = static_cast<std::size_t>(b) >> 6;
    const std::size_t first = static_cast<std::size_t>(a) >> 6;
    std::uint64_t word = line.words[k * line.stride] & (~std::uint64_t{0} >> (63 - (b & 63)));
    for (;;) {
        if (k == first) word &= ~std::uint64_t{0} << (a & 63);
        while (word != 0) {
            const int top = 63 - __builtin_clzll(word);
            if (!fn(static_cast<int>((k << 6) + static_cast<std::size_t>(top)))) return;
            word &= ~(std::uint64_t{1} << top);
        }
        if (k == first) return;
        word = line.words[--k * line.stride];
    }
}

// The blocked open interval of local cell (c, k), c >= 1.
Window blocked(SweepModel model, std::int64_t c, std::int64_t k) {
    if (model == SweepModel::course) return {{k, c + 1}, {k + 1, c}};
    return {{2 * k - 1, 2 * c + 1}, {2 * k + 1, 2 * c - 1}};
}

// The lists an octant sweep works in, kept from one octant to the next and from
// one light to the next (a faint light's octants are a few steps long, and
// allocating the lists would cost as much as the steps).
struct SweepLists {
    std::vector<Window> windows, next;
    std::vector<WindowPixels> pixels, next_pixels;  // windows[k]'s and next[k]'s (the centres' sweep)
    std::vector<std::int64_t> solids;    // scratch for cover_step()
};

class OctantSweep {
public:
    OctantSweep(const ObstacleMap& obstacles, PixelLocation light, const Octant& octant, SweepModel model,
                std::int64_t max_d2, Box targets, VisibilityMask& rows, VisibilityMask& columns,
                SweepCounts& counts, SweepLists& lists, CoverageSink* coverage = nullptr)
        : obstacles_(obstacles), light_(light), o_(octant), model_(model),
          lag_(model == SweepModel::course ? 2 : 1),
          max_d2_(max_d2), rows_(rows), columns_(columns), total_(counts),
          windows_(lists.windows), next_(lists.next), pixels_(lists.pixels), next_pixels_(lists.next_pixels),
          solids_(lists.solids), cov_(coverage) {
        windows_.clear();
        pixels_.clear();
        // The targets' extent in local coordinates: i in [i_lo, i_hi], j in [j_lo, j_hi].
        const auto range = [](int lo, int hi, int at, int s, std::int64_t& a, std::int64_t& b) {
            // scene coordinates [lo, hi) seen from `at` in direction s
            if (s > 0) a = lo - at, b = hi - 1 - at;
            else a = at - (hi - 1), b = at - lo;
        };
        if (o_.transposed) {
            range(targets.y0, targets.y1, light.y, o_.sy, i_lo_, i_hi_);
            range(targets.x0, targets.x1, light.x, o_.sx, j_lo_, j_hi_);
        } else {
            range(targets.x0, targets.x1, light.x, o_.sx, i_lo_, i_hi_);
            range(targets.y0, targets.y1, light.y, o_.sy, j_lo_, j_hi_);
        }
        // Coverage: both octants beside an axis or a diagonal give their half of its pixels.
        j_lo_ = std::max(j_lo_, std::int64_t{o_.owns_axis || cov_ ? 0 : 1});
        if (model_ == SweepModel::course) axis_open_ = o_.owns_axis;
        const auto far = static_cast<std::uint64_t>(std::max(obstacles.width(), obstacles.height())) + 1;
        coordinate_bits_ = 64 - __builtin_clzll(far);  // far < 2^k
    }

    void run() {
        if (j_hi_ < j_lo_) return;  // the targets lie beside this octant
        sweep();
        // What the steps counted and the box of the runs they emitted, once.
        total_ += counts_;
        if (first_i_ < 0) return;
        const int ia = o_.transposed ? o_.y(light_, first_i_, 0) : o_.x(light_, first_i_, 0);
        const int ib = o_.transposed ? o_.y(light_, last_i_, 0) : o_.x(light_, last_i_, 0);
        const int ja = o_.transposed ? o_.x(light_, 0, low_j_) : o_.y(light_, 0, low_j_);
        const int jb = o_.transposed ? o_.x(light_, 0, high_j_) : o_.y(light_, 0, high_j_);
        // Rows are the major axis in either mask (columns_ is transposed).
        (o_.transposed ? rows_ : columns_)
            .include(Box{.x0 = std::min(ja, jb), .y0 = std::min(ia, ib), .x1 = std::max(ja, jb) + 1,
                         .y1 = std::max(ia, ib) + 1});
    }

private:
    void sweep() {
        const std::int64_t reach = integer_sqrt(max_d2_);
        const std::int64_t last = std::min(reach, i_hi_);
        windows_.push_back({{0, 1}, {1, 1}});
        pixels_.push_back({});
        // floor(sqrt(max_d2 - i^2)), the reach's half-width at step i: it only
        // shrinks as i grows, so it is stepped down rather than taken anew.
        std::int64_t width = reach;
        for (std::int64_t i = 1; i <= last; ++i) {
            while (width * width > max_d2_ - i * i) --width;
            if (i - lag_ >= 1) cut(i - lag_);
            // Nothing left to light (far steps walk even what the windows shade).
            if (windows_.empty() && !axis_open_ && last <= kDriftFree) break;
            ++counts_.steps;
            // The pixels of step i that may be emitted: within the targets, the
            // octant and the light's reach.
            const std::int64_t j_cap = std::min({j_hi_, width, i});
            const bool emit = i >= i_lo_;
            if (axis_open_ && emit && j_lo_ == 0 && j_cap >= 0) emit_run(i, 0, 0);
            std::size_t kept = 0;
            for (std::size_t k = 0; k < windows_.size(); ++k) {
                const Window w = windows_[k];
                WindowPixels p = pixels_[k];
                if (p.i == i - 1 && p.i > 0) {
                    advance(w, p);
                } else {
                    p = pixels_at(w, i);
                }
                if (cov_) {  // kept while some pixel within the cap can still meet it
                    // first_touch(w, i) > j_cap: pixel j_cap's part ends at or below lo.
                    if ((2 * j_cap + 1) * w.lo.d <= w.lo.n * (2 * i - 1)) continue;
                    windows_[kept] = w;
                    pixels_[kept++] = p;
                    ++counts_.windows;
                    continue;
                }
                if (p.a > j_cap) continue;  // beyond the targets or the reach, now and for every later step
                windows_[kept] = w;
                pixels_[kept++] = p;
                ++counts_.windows;
                if (emit) emit_window(i, w, p.a, p.b, j_cap);
            }
            windows_.resize(kept);
            pixels_.resize(kept);
            if (cov_ && emit) cover_step(i, j_cap);
            if (emit && model_ == SweepModel::course && i > kDriftFree) walk_uncertain(i, j_cap);
        }
    }

    // Beyond this major distance the course walk's own error (it nudges 2e-8 off
    // each boundary it starts from, and those nudges add up along the way: at most
    // 4e-8 per unit of distance) may exceed the gap of 1 / i between a ray and a
    // lattice point it does not pass through, so pixels the sweep cannot certify
    // (near a window's end, or in shadow) are walked. Below it only rays exactly
    // through a lattice corner can differ (see emit_window).
    static constexpr std::int64_t kDriftFree = 3535;
    enum class Drift { none, unsure, short_of_corners };

    // Pixels j in [a, b] (the window's own, a = ceil(lo i), b = floor(hi i)) of step i.
    void emit_window(std::int64_t i, const Window& w, std::int64_t a, std::int64_t b, std::int64_t j_cap) {
        const std::int64_t j_floor = model_ == SweepModel::course ? std::max<std::int64_t>(j_lo_, 1) : j_lo_;
        const std::int64_t j_top = o_.owns_diagonal ? j_cap : std::min(j_cap, i - 1);
        if (model_ == SweepModel::exact) {
            const std::int64_t j0 = std::max(a, j_floor), j1 = std::min(b, j_top);
            if (j0 <= j1) emit_run(i, j0, j1);
            return;
        }
        // The course. A ray whose slope equals a window's end passes exactly through
        // the corner of the solid cell that made that end (0 and 1, the octant's own
        // ends, are the axis and the diagonal). The walk passes a corner diagonally
        // when it arrives within its 8e-8 corner tolerance, which also puts it back
        // on the line exactly. In local terms its error is this: a major step taken
        // from a major boundary (a major step right after another, or the first after
        // a corner) starts 2e-8 past it (walk.hpp's nudge) and so ends 2e-8 * slope
        // short on the minor axis; no other step moves it off the line. From corner
        // to corner, g = gcd(i, j) apart, there are (i - j) / g + 1 such steps, so it
        // arrives e = 2e-8 * (j / i) * ((i - j) / g + 1) short (at least 2e-8), give
        // or take the walk's own rounding (within_rounding). That is the same at
        // every corner while each is passed diagonally (the snap puts the walk back
        // on the line); once one is missed the walk only falls further short, so
        // the first corner decides. Where the rounding could reach e itself, the
        // walk could run ahead of the line instead, and it decides. So:
        //   - e below 8e-8 by more than that: every corner passed diagonally, as the
        //     window's closed end says: lit;
        //   - e above 8e-8 by more than that: every corner passed short, entering
        //     the side cell below it (local (a, b - 1), whose blocked interval ends
        //     at the ray's slope): shadowed exactly when a window's lower end is the
        //     ray's slope, lit when only its upper end is;
        //   - in between rounding could go either way: the walk decides.
        const auto drift = [this, i](std::int64_t j) {
            // The diagonal, where g = i, needs no gcd: each of its corners is one
            // step from the last (n = 2, not i + j: the snap puts the walk back on the
            // line at every one), and e = 2e-8 lies below 8e-8 by far more than two
            // steps' rounding. It ends every step of the window that reaches it.
            if (j == i) return Drift::none;
            // In units of 1e-8 / (g i): e and the tolerance.
            const std::int64_t g = std::gcd(i, j), e = 2 * j * (i - j + g), tolerance = 8 * g * i;
            if (within_rounding(e - tolerance, g * i, i + j) || within_rounding(e, g * i, i + j)) {
                return Drift::unsure;
            }
            return e < tolerance ? Drift::none : Drift::short_of_corners;
        };
        const bool on_lo = w.lo.n * i == a * w.lo.d;
        const bool on_hi = w.hi.n * i == b * w.hi.d;
        if (i > kDriftFree) {  // certain: a pixel or more inside the ends; walk_uncertain does the rest
            const std::int64_t j0 = std::max(a + 1, j_floor), j1 = std::min({b - 1, j_top, i - 1});
            if (j0 <= j1) emit_run(i, j0, j1);
            return;
        }
        std::int64_t j0 = std::max(a, j_floor), j1 = std::min(b, j_top);
        if (on_lo && j0 == a && a <= j1) {
            const Drift d = drift(a);
            if (d == Drift::unsure) walk(i, a);
            if (d != Drift::none) ++j0;  // walked, or shadowed by the side cell below the corner
        }
        if (on_hi && j1 == b && b >= j0 && drift(b) == Drift::unsure) walk(i, b), --j1;
        if (j0 <= j1) emit_run(i, j0, j1);
    }

    // Whether a walk's arrival at a corner, modelled as `delta` / gi units of 1e-8
    // beyond its tolerance, could fall on either side of it once the walk's own
    // rounding is counted, the walk having taken at most n = i + j steps from the
    // light. Every coordinate the walk holds lies within (-2^k, 2^k) (k:
    // coordinate_bits_), where a double's rounding errs by at most 2^(k - 54).
    // Between exact points (the light's corner, a corner passed diagonally) each
    // step rounds a product of at most 1 (one cell's advance, whose factors carry
    // a relative error of at most 2^-53 each, the direction's from atan2, cos and
    // sin a few times that) and a sum, and a nudge's sum: the position's error
    // grows by less than 2^-50 + 2^(k - 52) a step, about 1e-13 in a 512-pixel
    // image. The bound taken is four times that over n + 4 steps; within it the
    // walk decides. Worked in integers (128 bits: the right side reaches 2^99 for
    // i < 3536 and k <= 32): |delta| 1e-8 / gi <= 4 (n + 4) (2^-50 + 2^(k - 52)).
    bool within_rounding(std::int64_t delta, std::int64_t gi, std::int64_t n) const {
        __extension__ using u128 = unsigned __int128;
        const u128 off = static_cast<u128>(delta < 0 ? -delta : delta) << 52;
        const u128 bound = u128{4} * static_cast<u128>(n + 4) * (u128{4} + (u128{1} << coordinate_bits_)) *
                           static_cast<u128>(gi) * u128{100000000};
        return off <= bound;
    }

    // Coverage of step i (coverage.hpp): the pixels each window holds wholly become
    // runs, unless the solid cell below cuts them; the pixels a window end or such a
    // cell cuts get their area.
    void cover_step(std::int64_t i, std::int64_t j_cap) {
        // Each cut pixel is taken once, with every window that meets it, since no
        // pixel meets two windows. Two windows are apart by at least one cell's
        // blocked interval B (cell (c, k), c <= i - 1), and a pixel's part P at step
        // i would need P.lo < B.lo and B.hi < P.hi to meet both. With a = 2c, b = 2i,
        // u = 2k, v = 2j these are (u - 1)(b + 1) > (v - 1)(a + 1) and
        // (u + 1)(b - 1) < (v + 1)(a - 1); the second minus the first gives
        // u - v > b - a, so u >= v + b - a + 2, and then (u + 1)(b - 1) >=
        // (v + b - a + 3)(b - 1) > (v + 1)(a - 1), against the second: never.
        for (std::size_t n = 0; n < windows_.size(); ++n) {
            const Window& w = windows_[n];
            if (!(w.lo < w.hi)) continue;  // a zero-width window (between corners) lights no area
            const std::int64_t t0 = std::max(first_touch(w, i, pixels_[n]), j_lo_);
            const std::int64_t t1 = std::min(last_touch(w, i, pixels_[n]), j_cap);
            if (t0 > t1) continue;
            const std::int64_t f0 = std::max(full_from(w, i, t0), t0), f1 = std::min(full_to(w, i, t1), t1);
            if (f0 > f1) {
                for (std::int64_t j = t0; j <= t1; ++j) cover_pixel(i, j);
                continue;
            }
            // In increasing j: the cut ends, then the cells below, then the far end.
            for (std::int64_t j = t0; j < f0; ++j) cover_pixel(i, j);
            std::int64_t run = f0;
            if (f1 >= 1) {
                solid_cells(i, std::max<std::int64_t>(f0 - 1, 0), f1 - 1);
                for (const std::int64_t k : solids_) {
                    const std::int64_t j = k + 1;  // rule (b): rays into pixel j's bottom cross cell k
                    if (j < std::max<std::int64_t>(f0, 1) || j > f1) continue;
                    cover_full(i, run, j - 1);
                    cover_pixel(i, j);
                    run = j + 1;
                }
            }
            cover_full(i, run, f1);
            for (std::int64_t j = f1 + 1; j <= t1; ++j) cover_pixel(i, j);
        }
    }

    // Pixels j0..j1 of step i whose part this octant lights wholly.
    void cover_full(std::int64_t i, std::int64_t j0, std::int64_t j1) {
        if (j0 > j1) return;
        if (j0 == 0) cover_half(i, 0, 0.5, true), ++j0;
        if (j1 == i && j0 <= j1) cover_half(i, i, 0.5, true), --j1;
        if (j0 <= j1) emit_run(i, j0, j1);
    }

    void cover_half(std::int64_t i, std::int64_t j, double f, bool whole) {
        if (solid(i, j)) return;  // the partial list holds open pixels only
        // Lines 0-3: the axes +x, -x, +y, -y; 4-7: the diagonals of the quadrants.
        const int line = j == 0 ? (o_.transposed ? 2 + (o_.sy < 0) : (o_.sx < 0))
                                : 4 + (o_.sx < 0) + 2 * (o_.sy < 0);
        CoverageSink::Half& h = cov_->give(line, i);
        h.f += f;  // two terms at most: the same sum in either order
        ++h.parts;
        h.whole = static_cast<std::uint8_t>(h.whole + (whole ? 1 : 0));
    }

    // The lit area of pixel j's part at step i: rules (a) and (b) of coverage.hpp.
    void cover_pixel(std::int64_t i, std::int64_t j) {
        if (solid(i, j)) return;  // it shades to black whatever it receives
        const Slope part_lo = j == 0 ? Slope{0, 1} : Slope{2 * j - 1, 2 * i + 1};
        const Slope part_hi = j == i ? Slope{1, 1} : Slope{2 * j + 1, 2 * i - 1};
        // Rays below the near-edge corner cross cell (i, j - 1) first.
        const Slope from = (j >= 1 && solid(i, j - 1)) ? Slope{2 * j - 1, 2 * i - 1} : part_lo;
        if (!(from < part_hi)) return;
        auto it = std::partition_point(windows_.begin(), windows_.end(),
                                       [&from](const Window& w) { return !(from < w.hi); });
        // A(part_lo) = 0 for j >= 1 (the ray through the square's far bottom corner
        // passes below it) and A(0) = 1/2 for j = 0; A(part_hi) = 1 for j < i (the
        // ray through the near top corner passes above it): area_below gives these
        // exactly too, without the division.
        const auto area = [&](Slope s, bool at_lo, bool at_hi) {
            if (at_lo) return j == 0 ? 0.5 : 0.0;
            if (at_hi && j < i) return 1.0;
            return area_below(i, j, s.n, s.d);
        };
        double f = 0;
        bool any = false, whole = false;
        for (; it != windows_.end() && it->lo < part_hi; ++it) {
            const bool clipped_lo = it->lo < from, clipped_hi = part_hi < it->hi;
            const Slope a = clipped_lo ? from : it->lo;
            const Slope b = clipped_hi ? part_hi : it->hi;
            if (!(a < b)) continue;
            any = true;
            const bool at_lo = (clipped_lo || same(a, from)) && same(from, part_lo);
            const bool at_hi = clipped_hi || same(b, part_hi);
            whole = whole || (at_lo && at_hi);
            f += area(b, false, at_hi) - area(a, at_lo, false);
        }
        if (!any) return;  // wholly shadowed
        if (j == 0 || j == i) {
            cover_half(i, j, whole ? 0.5 : f, whole);
        } else if (whole) {
            emit_run(i, j, j);
        } else {
            cov_->interior.push_back({.x = o_.x(light_, i, j), .y = o_.y(light_, i, j), .f = f});
        }
    }

    // Far steps of the course: walks every pixel of step i that no window holds
    // at least one pixel inside its ends.
    void walk_uncertain(std::int64_t i, std::int64_t j_cap) {
        const std::int64_t j_floor = std::max<std::int64_t>(j_lo_, 1);
        const std::int64_t j_top = o_.owns_diagonal ? j_cap : std::min(j_cap, i - 1);
        std::int64_t j = j_floor;
        for (const Window& w : windows_) {
            const std::int64_t a = ceil_div(w.lo.n * i, w.lo.d) + 1;
            const std::int64_t b = std::min(floor_div(w.hi.n * i, w.hi.d) - 1, i - 1);
            if (a > b) continue;
            for (; j < a && j <= j_top; ++j) walk(i, j);
            j = std::max(j, b + 1);
        }
        for (; j <= j_top; ++j) walk(i, j);
    }

    void walk(std::int64_t i, std::int64_t j) {
        ++counts_.walks;
        const PixelLocation p{o_.x(light_, i, j), o_.y(light_, i, j)};
        const auto is_solid = [this](int x, int y) { return obstacles_.solid(x, y); };
        if (!course_visible(light_, p, is_solid, &counts_.walk_steps)) return;
        note_set(counts_, i * i + j * j, 1);
        if (o_.transposed) rows_.set(p.x, p.y);
        else columns_.set(p.y, p.x);
    }

    bool solid(std::int64_t c, std::int64_t k) const {
        return obstacles_.solid(o_.x(light_, c, k), o_.y(light_, c, k));
    }

    void emit_run(std::int64_t i, std::int64_t j0, std::int64_t j1) {
        ++counts_.runs;
        note_set(counts_, i * i + j1 * j1, j1 - j0 + 1);  // 0 <= j0 <= j1
        // The box of the runs, for the mask's bounds (run() grows them once: growing
        // them run by run was a tenth of a faint light's sweep). Steps only increase.
        if (first_i_ < 0) first_i_ = i;
        last_i_ = i;
        low_j_ = std::min(low_j_, j0);
        high_j_ = std::max(high_j_, j1);
        if (o_.transposed) {
            const int y = o_.y(light_, i, j0);
            const int xa = o_.x(light_, i, j0), xb = o_.x(light_, i, j1);
            rows_.set_bits(y, std::min(xa, xb), std::max(xa, xb) + 1);
        } else {
            const int x = o_.x(light_, i, j0);
            const int ya = o_.y(light_, i, j0), yb = o_.y(light_, i, j1);
            columns_.set_bits(x, std::min(ya, yb), std::max(ya, yb) + 1);
        }
    }

    // Removes from the windows the slopes blocked by the solid cells of step c.
    // Windows stay where they are until one is cut (most steps cut none); from
    // then on the step's windows are rebuilt in next_.
    void cut(std::int64_t c) {
        if (axis_open_ && solid(c, 0)) axis_open_ = false;
        bool rebuilt = false;
        for (std::size_t index = 0; index < windows_.size(); ++index) {
            const Window w = windows_[index];
            const WindowPixels p = pixels_[index];
            // Candidate cells: k with k / (c + 1) < hi and (k + 1) / c > lo for the
            // course, widened by one for exact's half-cell offsets; each solid one
            // is then tested exactly, so extra candidates cost only their test.
            // From the window's pixels at step s = c + lag - 1 (lo c > a - lag and
            // hi (c + 1) < b + 2 there), else by division.
            std::int64_t k0 = 0, k1 = 0;
            if (p.i == c + lag_ - 1 && p.i > 0) {
                k0 = std::max<std::int64_t>(0, p.a - lag_ - 1);
                k1 = p.b + 3;
            } else {
                k0 = std::max<std::int64_t>(0, floor_div(w.lo.n * c, w.lo.d) - 1);
                k1 = ceil_div(w.hi.n * (c + 1), w.hi.d) + 1;
            }
            Slope from = w.lo;
            bool open = true, cut_any = false;
            for_each_solid(c, k0, k1, [&](std::int64_t k) {
                const Window cell = blocked(model_, c, k);
                if (!(cell.lo < w.hi)) return false;  // this and every later cell lies above the window
                if (!(from < cell.hi)) return true;   // below what is left of the window
                ++counts_.cells;
                if (!rebuilt) {  // the windows before this one, untouched
                    next_.assign(windows_.begin(), windows_.begin() + static_cast<std::ptrdiff_t>(index));
                    next_pixels_.assign(pixels_.begin(), pixels_.begin() + static_cast<std::ptrdiff_t>(index));
                    rebuilt = true;
                }
                cut_any = true;
                if (from <= cell.lo) keep({from, cell.lo});
                from = cell.hi;
                open = from <= w.hi;
                return open;
            });
            if (!rebuilt) continue;  // untouched, and so is every window before it
            if (!cut_any) {
                keep(w, p);  // untouched: its pixels carry on
            } else if (open) {
                keep({from, w.hi});
            }
        }
        if (!rebuilt) return;
        windows_.swap(next_);
        pixels_.swap(next_pixels_);
    }

    // Calls fn(k) for each solid cell (c, k) with 0 <= k0 <= k <= k1, by increasing
    // k, until fn returns false: read 64 cells a word from the obstacle map's bits,
    // upwards or downwards as the octant runs.
    template <class Fn>
    void for_each_solid(std::int64_t c, std::int64_t k0, std::int64_t k1, Fn&& fn) const {
        // Step c's cells lie on a row where the major axis is y, else on a column.
        const ObstacleMap::BitLine line = o_.transposed ? obstacles_.row_line(o_.y(light_, c, 0))
                                                        : obstacles_.column_line(o_.x(light_, c, 0));
        const std::int64_t at = o_.transposed ? light_.x : light_.y;
        const int s = o_.transposed ? o_.sx : o_.sy;
        // Cell k's coordinate on the line is at + s k; [a, b] is k0..k1's, clipped.
        const std::int64_t a = std::max<std::int64_t>(s > 0 ? at + k0 : at - k1, 0);
        const std::int64_t b = std::min<std::int64_t>(s > 0 ? at + k1 : at - k0, line.size - 1);
        if (a > b) return;
        if (s > 0) {
            scan_up(line, static_cast<int>(a), static_cast<int>(b), [&](int v) { return fn(v - at); });
        } else {
            scan_down(line, static_cast<int>(a), static_cast<int>(b), [&](int v) { return fn(at - v); });
        }
    }

    // The solid cells (c, k) with k0 <= k <= k1 into solids_, by increasing k.
    void solid_cells(std::int64_t c, std::int64_t k0, std::int64_t k1) {
        solids_.clear();
        for_each_solid(c, k0, k1, [&](std::int64_t k) {
            solids_.push_back(k);
            return true;
        });
    }

    void keep(Window w, WindowPixels p = {}) {
        // The course's windows emit j >= 1 only: one that holds nothing but slope 0
        // can never emit again.
        if (model_ == SweepModel::course && w.hi.n == 0) return;
        next_.push_back(w);
        next_pixels_.push_back(p);
    }

    const ObstacleMap& obstacles_;
    PixelLocation light_;
    Octant o_;
    SweepModel model_;
    // The steps by which a solid cell's shadow trails it: the course walk stops
    // short of P's 3 x 3 block, so cells at major distance i - 1 never block P.
    std::int64_t lag_;
    std::int64_t max_d2_;
    VisibilityMask& rows_;     // the y-major octants' pixels
    VisibilityMask& columns_;  // the x-major octants' pixels, transposed
    SweepCounts& total_;  // the sweep's counts, added to once run() is done
    SweepCounts counts_;  // this octant's (kept apart: the steps count into locals the compiler may hold)
    // The steps and minor distances of the runs emitted (first_i_ < 0: none yet).
    std::int64_t first_i_ = -1, last_i_ = -1;
    std::int64_t low_j_ = std::numeric_limits<std::int64_t>::max(), high_j_ = -1;
    std::int64_t i_lo_ = 0, i_hi_ = 0, j_lo_ = 0, j_hi_ = 0;
    // k with every coordinate of a walk in the image, or a pixel beside it, below
    // 2^k in magnitude (within_rounding).
    int coordinate_bits_ = 0;
    bool axis_open_ = false;  // course: no solid cell yet on the light's row or column (this octant's side)
    std::vector<Window>& windows_;
    std::vector<Window>& next_;
    std::vector<WindowPixels>& pixels_;
    std::vector<WindowPixels>& next_pixels_;
    std::vector<std::int64_t>& solids_;
    CoverageSink* cov_ = nullptr;  // set: analytic coverage instead of centres
};

}  // namespace

void add_sweep_counts(RenderStats& stats, const SweepCounts& counts) {
    stats.sweep_steps += counts.steps;
    stats.sweep_windows += counts.windows;
    stats.sweep_runs += counts.runs;
    stats.sweep_cells += counts.cells;
    stats.sweep_clear_quadrants += counts.clear_quadrants;
    stats.walks += counts.walks;
    stats.steps += counts.walk_steps;
}

namespace {

// What light_if_clear found in a quadrant.
enum class Quadrant {
    beside,  // `box` holds none of it: nothing to light, nothing to sweep
    clear,   // no obstacle near: lit whole
    swept,   // an obstacle near: its octants must be swept
};

// The quadrant of directions (sx, sy) seen from `light` (its row and column
// included), within `box` and the light's reach. A walk to a pixel tests only
// cells of the box spanned by the light and the pixel (walk.hpp; an exact segment
// stays inside it too), so if no obstacle lies in the union of those boxes over the
// quadrant's pixels within the reach, every one of them is lit under either model.
// That union is the quarter disc of the reach itself (a pixel's box holds only
// pixels nearer on both axes), not its square: with the assignment's faint lights
// (8 of 42 on large.png) it makes 2 more quadrants of 32 clear. It is tested grown
// by one pixel as a margin, as for a whole reach (kernel.cpp). Sets those pixels in
// `lit` when it returns Quadrant::clear, nothing otherwise.
Quadrant light_if_clear(const ObstacleMap& obstacles, PixelLocation light, int sx, int sy, Box box,
                        std::int64_t max_d2, VisibilityMask& lit, SweepCounts& counts) {
    const std::int64_t reach = integer_sqrt(max_d2);
    const auto span = [reach](int at, int s, int lo, int hi) {  // [at, at + s reach] within [lo, hi)
        const std::int64_t far = at + s * reach;
        return s > 0 ? std::pair<int, int>{std::max(at, lo), static_cast<int>(std::min<std::int64_t>(far + 1, hi))}
                     : std::pair<int, int>{static_cast<int>(std::max<std::int64_t>(far, lo)), std::min(at + 1, hi)};
    };
    const auto [x0, x1] = span(light.x, sx, box.x0, box.x1);
    const auto [y0, y1] = span(light.y, sy, box.y0, box.y1);
    if (x0 >= x1 || y0 >= y1) return Quadrant::beside;
    // Local row y (Y = light.y + sy y) of the grown quarter disc spans local x (X =
    // light.x + sx x) from -1 to one past the end of disc row max(y - 1, 0), the
    // reach's half-width there, stepped down as y grows; the quadrant's pixels in
    // `box` end at local x_far and y_far, and so does what their walks test.
    const int x_far = sx > 0 ? x1 - 1 - light.x : light.x - x0;
    const int y_far = sy > 0 ? y1 - 1 - light.y : light.y - y0;
    std::int64_t half = reach;
    for (std::int64_t y = -1; y <= y_far + 1; ++y) {
        const std::int64_t above = std::max<std::int64_t>(y - 1, 0);
        while (half * half > max_d2 - above * above) --half;
        const int row = light.y + sy * static_cast<int>(y);
        const int end = static_cast<int>(std::min<std::int64_t>(half, x_far)) + 1;
        if (row < 0 || row >= obstacles.height()) continue;
        const int a = std::max(sx > 0 ? light.x - 1 : light.x - end, 0);
        const int b = std::min(sx > 0 ? light.x + end + 1 : light.x + 2, obstacles.width());
        if (a < b && any_set(obstacles.row_bits(row), a, b)) return Quadrant::swept;
    }
    // Each row of the quadrant within the reach (the radius cull's rows).
    RowsWithin rows(Box{x0, y0, x1, y1}, light, max_d2);
    Box set{.x0 = x1, .y0 = y1, .x1 = x0, .y1 = y0};  // the runs' box, grown as they come
    for (int y = y0; y < y1; ++y) {
        const auto [a, b] = rows.at(y);
        if (a >= b) continue;
        lit.set_bits(y, a, b);
        set = {.x0 = std::min(set.x0, a), .y0 = std::min(set.y0, y), .x1 = std::max(set.x1, b), .y1 = y + 1};
        const std::int64_t dy = y - light.y, far_dx = std::max(std::abs(a - light.x), std::abs(b - 1 - light.x));
        note_set(counts, dy * dy + far_dx * far_dx, static_cast<std::uint64_t>(b - a));
    }
    lit.include(set);
    return Quadrant::clear;
}

// The eight octant sweeps of `box` (non-empty) into `lit`, with `coverage` when
// analytic coverage asks for it; the light's own pixel (no octant holds it) is
// always reached, since its own cell never blocks.
void sweep_octants(const ObstacleMap& obstacles, PixelLocation light, Box box, std::int64_t max_d2,
                   SweepModel model, VisibilityMask& lit, SweepCounts& counts, CoverageSink* coverage = nullptr) {
    VisibilityMask columns(Box{box.y0, box.x0, box.y1, box.x1});
    // Kept by each thread from one sweep to the next (a faint light's eight sweeps
    // are short enough that allocating the lists anew would be a good part of them).
    thread_local SweepLists lists;
    if (box.x0 <= light.x && light.x < box.x1 && box.y0 <= light.y && light.y < box.y1) {
        lit.set(light.x, light.y);
        note_set(counts, 0, 1);
    }
    // The light's row belongs to the octants going down (sy = 1), its column to
    // those going right (sx = 1), the diagonals to the x-major ones.
    for (int sy : {1, -1}) {
        for (int sx : {1, -1}) {
            if (coverage == nullptr) {
                const Quadrant q = light_if_clear(obstacles, light, sx, sy, box, max_d2, lit, counts);
                if (q == Quadrant::clear) ++counts.clear_quadrants;
                if (q != Quadrant::swept) continue;
            }
            for (bool transposed : {false, true}) {
                const Octant octant{.sx = sx,
                                    .sy = sy,
                                    .transposed = transposed,
                                    .owns_axis = transposed ? sx > 0 : sy > 0,
                                    .owns_diagonal = !transposed};
                OctantSweep(obstacles, light, octant, model, max_d2, box, lit, columns, counts, lists, coverage).run();
            }
        }
    }
    lit.merge_transposed(columns);
}

}  // namespace

VisibilityMask sweep_visibility(const ObstacleMap& obstacles, PixelLocation light, Box targets,
                                std::int64_t max_d2, SweepModel model, SweepCounts& counts) {
    const Box box = targets.intersect(obstacles.bounds());
    VisibilityMask lit(box);
    if (box.empty() || max_d2 < 0) return lit;
    sweep_octants(obstacles, light, box, max_d2, model, lit, counts);
    return lit;
}

CoverageMap sweep_coverage(const ObstacleMap& obstacles, PixelLocation light, Box targets, std::int64_t max_d2,
                           SweepCounts& counts) {
    const Box box = targets.intersect(obstacles.bounds());
    CoverageMap map{.full = VisibilityMask(box), .partial = {}, .row_start = {}};
    if (box.empty() || max_d2 < 0) return map;
    thread_local CoverageSink sink;
    sink.reset(static_cast<std::size_t>(integer_sqrt(max_d2)));
    sweep_octants(obstacles, light, box, max_d2, SweepModel::exact, map.full, counts, &sink);
    // A pixel where two octants meet is wholly lit when both halves are.
    static constexpr int kStep[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
    for (int line = 0; line < 8; ++line) {
        for (std::size_t i = 1; i <= sink.last[line]; ++i) {
            const CoverageSink::Half& h = sink.half(line, i);
            if (h.parts == 0) continue;
            const int x = light.x + kStep[line][0] * static_cast<int>(i);
            const int y = light.y + kStep[line][1] * static_cast<int>(i);
            if (h.whole == 2) {
                map.full.set(x, y);
            } else {
                sink.interior.push_back({.x = x, .y = y, .f = h.f});
            }
        }
    }
    // Grouped by row (a counting sort), for the kernel's regions.
    const std::size_t rows = static_cast<std::size_t>(box.y1 - box.y0);
    map.row_start.assign(rows + 1, 0);
    for (const PartialPixel& p : sink.interior) ++map.row_start[static_cast<std::size_t>(p.y - box.y0) + 1];
    for (std::size_t r = 0; r < rows; ++r) map.row_start[r + 1] += map.row_start[r];
    map.partial.resize(sink.interior.size());
    for (const PartialPixel& p : sink.interior) map.partial[map.row_start[static_cast<std::size_t>(p.y - box.y0)]++] = p;
    sink.release_if_large();
    // Each row's start moved to the next row's: shift back.
    for (std::size_t r = rows; r > 0; --r) map.row_start[r] = map.row_start[r - 1];
    map.row_start[0] = 0;
    return map;
}

}  // namespace raycaster::detail
