#include "kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <optional>

#ifdef __SSE2__
#include <emmintrin.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <tmmintrin.h>  // SSSE3, used where the CPU has it (mark_solid)
#endif

#include "raycaster/color.hpp"
#include "raycaster/walk.hpp"
#include "bits.hpp"
#include "engines/spans.hpp"
#include "engines/threads.hpp"
#include "falloff_steps.hpp"
#include "visibility/exact.hpp"
#include "visibility/pair_rule.hpp"
#include "visibility/sweep.hpp"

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
        any_.store(true, std::memory_order_relaxed);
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

}  // namespace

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
    const bool wide = vectorised();
    std::uint64_t found = 0;  // some bit of every word found
    for (int y = run.y0; y < run.y1; ++y) {
        const Color* px = scene.pixels().data() + static_cast<std::size_t>(y) * w;
        std::uint64_t* bits = row_bits_.data() + static_cast<std::size_t>(y) * row_words_;
        // A word of bits at a time, without a branch per pixel (dense scenes mix
        // solid and open cells unpredictably).
        for (int x = run.x0; x < run.x1;) {
            const int end = std::min(run.x1, (x | 63) + 1);  // the end of x's word
            std::uint64_t word = 0;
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
            column_bits_[(bx * 64 + c) * column_words_ + by] = block[c];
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
        bool any = false;
        for_each_solid_in_row(y, b.x0, b.x1 - 1, [&](int) { any = true; });
        if (any) return false;
    }
    return true;
}

PreparedLight prepare_light(const Light& light, Box image) {
    PreparedLight p{light, -1, {}};
    const std::uint8_t brightest = std::max({light.color.r, light.color.g, light.color.b});
    const PixelLocation at = light.position;
    // The farthest pixel of the image from the light bounds the search.
    const std::int64_t fx = std::max<std::int64_t>(at.x - image.x0, image.x1 - 1 - at.x);
    const std::int64_t fy = std::max<std::int64_t>(at.y - image.y0, image.y1 - 1 - at.y);
    const std::int64_t far_d2 = fx * fx + fy * fy;
    auto visible_at = [&](std::int64_t d2) { return scale_channel(brightest, falloff(d2, light.strength)) >= 1; };
    if (brightest == 0 || image.empty() || !visible_at(0)) return p;
    if (visible_at(far_d2)) {
        p.max_d2 = far_d2;
    } else {  // visible_at(lo) and !visible_at(hi): bisect for the last visible d^2
        std::int64_t lo = 0, hi = far_d2;
        // The rule in real numbers puts it at strength * ln(brightest); float
        // rounding moves it only a little, so a bracket a few steps either side
        // usually holds it (each test is checked: a miss only widens the search).
        const double guess = light.strength * std::log(static_cast<double>(brightest));
        if (guess >= 0 && guess < static_cast<double>(far_d2)) {
            const auto g = static_cast<std::int64_t>(guess);
            const std::int64_t slack = 2 + g / (std::int64_t{1} << 20);
            const std::int64_t a = std::max<std::int64_t>(0, g - slack), b = std::min(far_d2, g + slack);
            if (visible_at(a)) lo = a;
            if (!visible_at(b)) hi = b;
        }
        while (hi - lo > 1) {
            const std::int64_t mid = lo + (hi - lo) / 2;
            (visible_at(mid) ? lo : hi) = mid;
        }
        p.max_d2 = lo;
    }
    const std::int64_t r = integer_sqrt(p.max_d2);
    const auto clamp = [](std::int64_t v, int lo, int hi) {
        return static_cast<int>(std::clamp<std::int64_t>(v, lo, hi));
    };
    p.reach = Box{clamp(at.x - r, image.x0, image.x1), clamp(at.y - r, image.y0, image.y1),
                  clamp(at.x + r + 1, image.x0, image.x1), clamp(at.y + r + 1, image.y0, image.y1)};
    return p;
}

using CourseBuffer = Buffer<Color>;

std::unique_ptr<LightBuffer> CourseKernel::make_buffer(Box box, Image& out) const {
    return std::make_unique<CourseBuffer>(box, out.pixels().data(), out.width());
}

Box CourseKernel::reach(const PreparedLight& light) const { return prune_ ? light.reach : obstacles_.bounds(); }

namespace {

// With pruning, the sweep decides which pixels the light reaches. Rule 2's
// contribution is read from a table by d^2 when the light's reach holds few d^2
// (a faint light), or from steps over many pixels, and otherwise computed with
// exp() per pixel: whichever takes the fewest exp() calls.
enum class Rule2Path { table, steps, exp };

// The mask of a light with no obstacle in reach: every pixel is lit (accumulate_runs
// keeps to the pixels within max_d2).
struct WholeReach {
    template <class Fn>
    void for_each_run(int, int from, int to, Fn&& fn) const {
        if (from < to) fn(from, to);
    }
};

// Building the steps costs about four exp() per level (measured: 10 us for a
// white light, 255 levels): with fewer receivers than that, exp() per pixel is cheaper.
constexpr std::int64_t kStepsReceiversPerLevel = 4;

// The cheapest way to rule 2 for `light` over `receivers`: a table costs max_d2 + 1
// exp() calls, the steps about four per level, exp() per pixel one per receiver.
Rule2Path rule2_path(const PreparedLight& prepared, Box receivers) {
    const Light& light = prepared.light;
    const std::int64_t step_cost = kStepsReceiversPerLevel * FalloffSteps::levels(light.color);
    if (prepared.max_d2 < std::min(receivers.area(), step_cost)) return Rule2Path::table;
    if (light.strength <= FalloffSteps::kMaxStrength && receivers.area() >= step_cost) return Rule2Path::steps;
    return Rule2Path::exp;
}

struct CourseSetup final : LightSetup {
    bool whole_reach = false;  // no obstacle near: every pixel within max_d2 is lit
    VisibilityMask lit;        // otherwise the pixels the sweep found lit
    std::vector<Color> by_d2;  // by_d2[d2] for d2 <= max_d2 and one black entry after them, or empty
    const FalloffSteps* steps = nullptr;  // the kernel's shared steps, own_steps, or none
    std::optional<FalloffSteps> own_steps;
};

}  // namespace

// The rule-2 tables that lights share: the falloff factors by d^2 of each strength
// that a table light has, and the steps of each colour and strength that a steps
// light has (the assignment's layout gives all its lights one strength). Each is
// built by the first thread that needs it, as long as the farthest reach among its
// lights needs: a table is exact up to the d^2 it is built for.
struct CourseKernel::Rule2 {
    struct Shared {
        Rule2Path path = Rule2Path::exp;  // table or steps
        Color color;                      // steps only: a table holds only the falloff factor
        double strength = 0;
        std::int64_t max_d2 = -1;
        // Built once, by the first thread that asks (not std::call_once: glibc's
        // ends every first call with a futex wake, a system call per render).
        std::atomic<bool> built{false};
        std::mutex building;
        std::vector<float> falloff;          // table: falloff(d2, strength) for d2 <= max_d2
        std::optional<FalloffSteps> steps;   // steps

        bool serves(Rule2Path p, const Light& light) const {
            return p == path && strength == light.strength && (path == Rule2Path::table || color == light.color);
        }
        void build() {
            if (path == Rule2Path::steps) {
                steps.emplace(color, strength, max_d2);
                return;
            }
            falloff.resize(static_cast<std::size_t>(max_d2) + 1);
            for (std::int64_t d2 = 0; d2 <= max_d2; ++d2) {
                falloff[static_cast<std::size_t>(d2)] = raycaster::falloff(d2, strength);
            }
        }
    };
    std::vector<std::unique_ptr<Shared>> shared;

    // The table for `light` on `path` that reaches at least max_d2, built now if it
    // was not; nullptr when there is none.
    Shared* find(Rule2Path path, const Light& light, std::int64_t max_d2) const {
        for (const auto& t : shared) {
            if (!t->serves(path, light) || t->max_d2 < max_d2) continue;
            if (!t->built.load(std::memory_order_acquire)) {
                const std::lock_guard<std::mutex> lock(t->building);
                if (!t->built.load(std::memory_order_relaxed)) {
                    t->build();  // a throw leaves it unbuilt, for the next caller
                    t->built.store(true, std::memory_order_release);
                }
            }
            return t.get();
        }
        return nullptr;
    }
};

CourseKernel::CourseKernel(const Image& scene, const ObstacleMap& obstacles,
                           const std::vector<PreparedLight>& lights, bool prune, Visibility visibility)
    : scene_(scene), obstacles_(obstacles), prune_(prune), visibility_(visibility) {
    auto rule2 = std::make_unique<Rule2>();
    for (const PreparedLight& p : lights) {
        if (!prune_ || p.max_d2 < 0 || reach(p).empty()) continue;
        const Rule2Path path = rule2_path(p, reach(p));
        if (path == Rule2Path::exp) continue;
        auto it = std::find_if(rule2->shared.begin(), rule2->shared.end(),
                               [&](const auto& t) { return t->serves(path, p.light); });
        if (it == rule2->shared.end()) {
            it = rule2->shared.insert(it, std::make_unique<Rule2::Shared>());
            (*it)->path = path;
            (*it)->color = p.light.color;
            (*it)->strength = p.light.strength;
        }
        (*it)->max_d2 = std::max((*it)->max_d2, p.max_d2);
    }
    rule2_ = std::move(rule2);
}

CourseKernel::~CourseKernel() = default;

namespace {

#ifdef __SSE2__
// Stores step(at) into bytes [at, at + 16) of `out` for every vector step of n >= 16
// bytes, where step computes those bytes from their values as they are and from
// nothing else `out` holds. The last sixteen bytes are computed first and stored
// last: where they overlap the loop's last step they are the same, so the loop
// needs no byte-by-byte end.
template <class Step>
void each_sixteen_bytes(std::uint8_t* out, std::size_t n, Step&& step) {
    const __m128i tail = step(n - 16);
    for (std::size_t at = 0; at + 16 <= n; at += 16) _mm_storeu_si128(reinterpret_cast<__m128i*>(out + at), step(at));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + n - 16), tail);
}
#endif

// cells[i] = saturating_add(cells[i], add[i]) for i < n: rule 3, sixteen channels
// at a time where SSE2 is there (its unsigned saturating byte add is rule 3).
void add_saturating(Color* cells, const Color* add, std::size_t n) {
    static_assert(sizeof(Color) == 3, "Color is three packed bytes");
    auto* c = reinterpret_cast<std::uint8_t*>(cells);
    const auto* a = reinterpret_cast<const std::uint8_t*>(add);
    const std::size_t bytes = 3 * n;
#ifdef __SSE2__
    if (bytes >= 16) {
        each_sixteen_bytes(c, bytes, [&](std::size_t at) {  // a byte's sum depends only on its own two bytes
            return _mm_adds_epu8(_mm_loadu_si128(reinterpret_cast<const __m128i*>(c + at)),
                                 _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + at)));
        });
        return;
    }
#endif
    for (std::size_t i = 0; i < bytes; ++i) c[i] = saturating_add(c[i], a[i]);
}

}  // namespace

std::unique_ptr<const LightSetup> CourseKernel::plan_for(const PreparedLight& prepared, Box receivers,
                                                        RenderStats& stats) const {
    if (!prune_ || prepared.max_d2 < 0 || receivers.empty()) return nullptr;
    auto plan = std::make_unique<CourseSetup>();
    // A reach with no obstacle in it, nor in the pixel around it that a walk from
    // its edge may test (walk.hpp), is lit whole under either model: no sweep.
    const Box reach = prepared.reach;
    if (obstacles_.any() && obstacles_.clear(Box{reach.x0 - 1, reach.y0 - 1, reach.x1 + 1, reach.y1 + 1})) {
        plan->whole_reach = true;
    } else {
        SweepCounts counts;
        plan->lit = sweep_visibility(obstacles_, prepared.light.position, receivers, prepared.max_d2,
                                     visibility_ == Visibility::exact ? SweepModel::exact : SweepModel::course,
                                     counts);
        add_sweep_counts(stats, counts);
    }
    const Light& light = prepared.light;
    const Rule2Path path = rule2_path(prepared, receivers);
    Rule2::Shared* shared = path == Rule2Path::exp ? nullptr : rule2_->find(path, light, prepared.max_d2);
    switch (path) {
        case Rule2Path::table:
            // One entry more, so that accumulate may read each entry as four bytes.
            plan->by_d2.resize(static_cast<std::size_t>(prepared.max_d2) + 2);
            if (shared) {
                contributions(light.color, shared->falloff.data(), plan->by_d2.size() - 1, plan->by_d2.data());
                break;
            }
            for (std::int64_t d2 = 0; d2 <= prepared.max_d2; ++d2) {
                plan->by_d2[static_cast<std::size_t>(d2)] = contribution(light.color, falloff(d2, light.strength));
            }
            break;
        case Rule2Path::steps:
            if (shared) {
                plan->steps = &*shared->steps;
            } else {
                plan->steps = &plan->own_steps.emplace(light.color, light.strength, prepared.max_d2);
            }
            break;
        case Rule2Path::exp: break;
    }
    return plan;
}

std::unique_ptr<const LightSetup> CourseKernel::plan(const PreparedLight& prepared, RenderStats& stats) const {
    return plan_for(prepared, reach(prepared), stats);
}

void CourseKernel::light(const PreparedLight& prepared, Box region, LightBuffer& buffer, RenderStats& stats) const {
    const auto own = plan_for(prepared, region.intersect(reach(prepared)), stats);
    light(prepared, own.get(), region, buffer, stats);
}

namespace {

// Rule 2 added into acc for the pixels of `box` that `lit` holds (within the
// light's reach), run by run: from the plan's steps, its table, or exp().
template <class Mask>
void accumulate(const Mask& lit, const CourseSetup* plan, const PreparedLight& prepared, Box box, CourseBuffer& acc,
                std::vector<Color>& line, RenderStats& stats) {
    const Light& light = prepared.light;
    const PixelLocation from = light.position;
    if (plan->steps) {
        FalloffSteps::Cursor cursor(*plan->steps);
        accumulate_runs(lit, box, from, prepared.max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
            const std::int64_t dy = y - from.y;
            Color* out = line.data() - a;  // out[x] is pixel x
            const int mid = std::clamp(from.x, a, b);
            std::int64_t dx = a - from.x, d2 = dx * dx + dy * dy;
            // The cursor is left where the last run ended: the first read of each
            // half may move it either way.
            if (a < mid) cursor.at(d2);
            for (int x = a; x < mid; ++x, d2 += 2 * dx + 1, ++dx) out[x] = cursor.down(d2);
            if (mid < b) cursor.at(d2);
            for (int x = mid; x < b; ++x, d2 += 2 * dx + 1, ++dx) out[x] = cursor.up(d2);
            add_saturating(cells, line.data(), static_cast<std::size_t>(b - a));
        });
    } else if (!plan->by_d2.empty()) {
        // Each pixel's three bytes copied as four (the table and the line have a
        // spare entry at the end): the fourth byte is overwritten by the next pixel's.
        const auto* table = reinterpret_cast<const std::uint8_t*>(plan->by_d2.data());
        accumulate_runs(lit, box, from, prepared.max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
            const std::int64_t dy = y - from.y;
            auto* out = reinterpret_cast<std::uint8_t*>(line.data());
            std::int64_t dx = a - from.x, d2 = dx * dx + dy * dy;
            for (int x = a; x < b; ++x, d2 += 2 * dx + 1, ++dx, out += 3) {
                std::uint32_t v;
                std::memcpy(&v, table + 3 * d2, 4);
                std::memcpy(out, &v, 4);
            }
            add_saturating(cells, line.data(), static_cast<std::size_t>(b - a));
        });
    } else {
        accumulate_runs(lit, box, from, prepared.max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
            const std::int64_t dy = y - from.y;
            for (int x = a; x < b; ++x) {
                const std::int64_t dx = x - from.x, d2 = dx * dx + dy * dy;
                line[static_cast<std::size_t>(x - a)] = contribution(light.color, falloff(d2, light.strength));
            }
            add_saturating(cells, line.data(), static_cast<std::size_t>(b - a));
        });
    }
}

}  // namespace

void CourseKernel::light(const PreparedLight& prepared, const LightSetup* light_plan, Box region,
                         LightBuffer& buffer, RenderStats& totals) const {
    auto& acc = static_cast<CourseBuffer&>(buffer);
    const Light& light = prepared.light;
    const PixelLocation from = light.position;
    if (prune_ && prepared.max_d2 < 0) return;
    const Box box = region.intersect(reach(prepared));
    if (box.empty()) return;
    // Counted locally: the buffer's byte stores could alias the caller's counters
    // and would keep the compiler from holding them in registers.
    RenderStats stats;
    const auto* plan = static_cast<const CourseSetup*>(light_plan);
    if (!prune_) {
        // The reference path: every open pair decided by the rule.
        const PairRule rule(obstacles_, from, visibility_);
        VisibilityCounts counts;
        std::uint64_t adjacent = 0;
        for_each_receiver(obstacles_, acc, box, from, std::numeric_limits<std::int64_t>::max(), false,
                          [](Color) { return false; }, stats, [&](int x, int y, std::int64_t d2, Color& sum) {
            if (!rule.visible({x, y}, counts, adjacent)) {
                ++stats.shadowed;
                return;
            }
            ++stats.lit;
            sum = saturating_add(sum, contribution(light.color, falloff(d2, light.strength)));
        });
        stats.adjacent += adjacent;
        stats.clear_boxes += counts.shortcuts;
        stats.walks += counts.traversals;
        stats.steps += counts.steps;
        add_counts(totals, stats);
        return;
    }
    // With pruning the plan says which pixels are lit (plan_for makes one whenever
    // the light reaches anything): the whole reach, or its sweep's mask.
    if (plan == nullptr) return;
    // Each run's contributions into a line, then added to the cells as bytes. Along
    // a row d^2 falls towards the light's column and rises after it, so the steps'
    // cursor only ever moves one way in each half.
    thread_local std::vector<Color> line;  // each thread's, kept: a faint light's rows are short
    const auto width = static_cast<std::size_t>(box.x1 - box.x0);
    if (line.size() < width + 1) line.resize(width + 1);  // a spare entry for the table's four-byte copies
    if (plan->whole_reach) {
        accumulate(WholeReach{}, plan, prepared, box, acc, line, stats);
        stats.clear_boxes += stats.lit;
    } else {
        accumulate(plan->lit, plan, prepared, box, acc, line, stats);
    }
    add_counts(totals, stats);
}



// shade_channel(i, s) is floor(i * s / 255) for every pair of bytes (color_test
// checks all 65536 against the float rule), and for x = i * s <= 65025,
// floor(x / 255) = (x + (x >> 8) + 1) >> 8, which SSE2 does for eight channels at
// once in 16-bit lanes (x + (x >> 8) + 1 <= 65280 does not overflow them).
void shade_channels(std::uint8_t* light, const std::uint8_t* scene, std::size_t n) {
#ifdef __SSE2__
    const __m128i zero = _mm_setzero_si128(), one = _mm_set1_epi16(1);
    const auto by_255 = [&](__m128i x) {
        return _mm_srli_epi16(_mm_add_epi16(_mm_add_epi16(x, _mm_srli_epi16(x, 8)), one), 8);
    };
    const auto shaded = [&](std::size_t at) {
        const __m128i i = _mm_loadu_si128(reinterpret_cast<const __m128i*>(light + at));
        const __m128i s = _mm_loadu_si128(reinterpret_cast<const __m128i*>(scene + at));
        const __m128i lo = _mm_mullo_epi16(_mm_unpacklo_epi8(i, zero), _mm_unpacklo_epi8(s, zero));
        const __m128i hi = _mm_mullo_epi16(_mm_unpackhi_epi8(i, zero), _mm_unpackhi_epi8(s, zero));
        return _mm_packus_epi16(by_255(lo), by_255(hi));
    };
    if (n >= 16) {
        each_sixteen_bytes(light, n, shaded);  // a channel's shade depends only on its own light and scene value
        return;
    }
#endif
    for (std::size_t k = 0; k < n; ++k) {
        const unsigned x = unsigned{light[k]} * unsigned{scene[k]};
        light[k] = static_cast<std::uint8_t>((x + (x >> 8) + 1) >> 8);
    }
}

namespace {

#ifdef __SSE2__
// min(c * k, 255) in float for sixteen factors, four a vector, truncated by
// cvttps2dq (the values lie in [0, 255], where it agrees with the scalar
// conversion) and packed to sixteen bytes.
inline __m128i scaled_bytes(__m128 c, const float* k) {
    const __m128 cap = _mm_set1_ps(255.0f);
    __m128i q[4];
    for (std::size_t j = 0; j < 4; ++j) {
        q[j] = _mm_cvttps_epi32(_mm_min_ps(_mm_mul_ps(c, _mm_loadu_ps(k + 4 * j)), cap));
    }
    return _mm_packus_epi16(_mm_packs_epi32(q[0], q[1]), _mm_packs_epi32(q[2], q[3]));
}
#endif

#if defined(__SSE2__) && (defined(__x86_64__) || defined(__i386__))
// The byte shuffle that puts channel `channel` of pixels 0..15 (one vector) into
// output vector `part` of the 48 interleaved bytes: byte p of the part is byte
// 16 part + p of the pixels, pixel (16 part + p) / 3's channel (16 part + p) % 3.
struct Interleave {
    alignas(16) std::int8_t index[3][3][16];  // [part][channel][byte]
    constexpr Interleave() : index{} {
        for (int part = 0; part < 3; ++part) {
            for (int channel = 0; channel < 3; ++channel) {
                for (int p = 0; p < 16; ++p) {
                    const int q = 16 * part + p;
                    index[part][channel][p] = static_cast<std::int8_t>(q % 3 == channel ? q / 3 : -1);
                }
            }
        }
    }
};
constexpr Interleave kInterleave;

// Sixteen pixels a step, their channels interleaved by SSSE3's byte shuffle.
__attribute__((target("ssse3"))) std::size_t contributions_ssse3(Color color, const float* k, std::size_t n,
                                                                 Color* out) {
    const __m128 c[3] = {_mm_set1_ps(static_cast<float>(color.r)), _mm_set1_ps(static_cast<float>(color.g)),
                         _mm_set1_ps(static_cast<float>(color.b))};
    auto* bytes = reinterpret_cast<std::uint8_t*>(out);
    std::size_t i = 0;
    for (; i + 16 <= n; i += 16) {
        const __m128i ch[3] = {scaled_bytes(c[0], k + i), scaled_bytes(c[1], k + i), scaled_bytes(c[2], k + i)};
        for (int part = 0; part < 3; ++part) {
            __m128i v = _mm_setzero_si128();
            for (int channel = 0; channel < 3; ++channel) {
                const __m128i index =
                    _mm_load_si128(reinterpret_cast<const __m128i*>(kInterleave.index[part][channel]));
                v = _mm_or_si128(v, _mm_shuffle_epi8(ch[channel], index));
            }
            _mm_storeu_si128(reinterpret_cast<__m128i*>(bytes + 3 * i + 16 * static_cast<std::size_t>(part)), v);
        }
    }
    return i;
}
#endif

}  // namespace

bool contributions_vectorised() {
#if defined(__SSE2__) && (defined(__x86_64__) || defined(__i386__))
    static const bool yes = __builtin_cpu_supports("ssse3");
    return yes;
#else
    return false;
#endif
}

void contributions(Color color, const float* k, std::size_t n, Color* out) {
    static_assert(sizeof(Color) == 3, "Color is three packed bytes");
    std::size_t i = 0;
#if defined(__SSE2__) && (defined(__x86_64__) || defined(__i386__))
    if (contributions_vectorised()) i = contributions_ssse3(color, k, n, out);
#endif
    for (; i < n; ++i) out[i] = contribution(color, k[i]);
}

void CourseKernel::shade(const LightBuffer& buffer, Box region, Image& out) const {
    // The buffer is `out` itself (make_buffer): each pixel's light becomes its colour.
    (void)buffer;
    static_assert(sizeof(Color) == 3, "Color is three packed bytes");
    if (region.empty()) return;
    const auto n = static_cast<std::size_t>(region.x1 - region.x0);
    for (int y = region.y0; y < region.y1; ++y) {
        Color* light = &out.at(region.x0, y);
        const Color* scene = scene_.pixels().data() +
                             static_cast<std::size_t>(y) * static_cast<std::size_t>(scene_.width()) +
                             static_cast<std::size_t>(region.x0);
        shade_channels(reinterpret_cast<std::uint8_t*>(light), reinterpret_cast<const std::uint8_t*>(scene), 3 * n);
        // The sweep may have lit solid pixels (sweep.hpp): they are black.
        obstacles_.for_each_solid_run(y, region.x0, region.x1, [&](int a, int b) {
            std::memset(static_cast<void*>(&out.at(a, y)), 0, 3 * static_cast<std::size_t>(b - a));
        });
    }
}

void add_counts(RenderStats& a, const RenderStats& b) {
    a.pairs_considered += b.pairs_considered;
    a.obstacle_pixels += b.obstacle_pixels;
    a.culled_by_radius += b.culled_by_radius;
    a.saturated += b.saturated;
    a.adjacent += b.adjacent;
    a.clear_boxes += b.clear_boxes;
    a.walks += b.walks;
    a.steps += b.steps;
    a.shadowed += b.shadowed;
    a.lit += b.lit;
    a.sweep_steps += b.sweep_steps;
    a.sweep_windows += b.sweep_windows;
    a.sweep_runs += b.sweep_runs;
    a.sweep_cells += b.sweep_cells;
    a.sweep_clear_quadrants += b.sweep_clear_quadrants;
    a.coverage_full += b.coverage_full;
    a.coverage_empty += b.coverage_empty;
    a.coverage_partial += b.coverage_partial;
}

}  // namespace raycaster::detail
