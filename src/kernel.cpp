#include "kernel.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

#include "raycaster/color.hpp"
#include "raycaster/walk.hpp"
#include "bits.hpp"
#include "engines/spans.hpp"
#include "falloff_steps.hpp"
#include "visibility/exact.hpp"
#include "visibility/pair_rule.hpp"
#include "visibility/sweep.hpp"

namespace raycaster::detail {

ObstacleMap::ObstacleMap(const Image& scene) : width_(scene.width()), height_(scene.height()) {
    allocate();
    mark_solid(scene, bounds());
    build_bits(bounds());
    build_summed_area();
}

ObstacleMap::ObstacleMap(const Image& scene, const std::vector<Box>& active)
    : width_(scene.width()), height_(scene.height()) {
    allocate();
    std::vector<Box> wider = active;
    for (Box& b : wider) b = Box{b.x0 - 2, b.y0 - 2, b.x1 + 2, b.y1 + 2};
    Box marked;
    for_each_covered_run(wider, bounds(), [&](Box run) {
        mark_solid(scene, run);
        marked = marked.unite(run);
    });
    build_bits(marked);
}

void ObstacleMap::allocate() {
    flags_ = ZeroedArray<std::uint8_t>(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_));
    row_words_ = (static_cast<std::size_t>(width_) + 63) / 64;
    column_words_ = (static_cast<std::size_t>(height_) + 63) / 64;
    row_bits_ = ZeroedArray<std::uint64_t>(row_words_ * static_cast<std::size_t>(height_));
    column_bits_ = ZeroedArray<std::uint64_t>(column_words_ * static_cast<std::size_t>(width_));
}

void ObstacleMap::mark_solid(const Image& scene, Box run) {
    for (int y = run.y0; y < run.y1; ++y) {
        const Color* px = scene.pixels().data() + index(run.x0, y);
        std::uint8_t* f = flags_.data() + index(run.x0, y);
        const int n = run.x1 - run.x0;
        std::uint64_t count = 0;
        for (int i = 0; i < n; ++i) {
            const std::uint8_t s = is_obstacle(px[i]) ? kSolid : 0;
            f[i] = s;
            count += s;
        }
        count_ += count;
    }
}

void ObstacleMap::build_bits(Box area) {
    if (area.empty() || count_ == 0) return;
    // Rows: the flags of `area` packed 16 at a time (cells outside the marked runs
    // are 0), then the columns as the 64 x 64 blocks of the rows, transposed.
    for (int y = area.y0; y < area.y1; ++y) {
        const std::uint8_t* f = flags_.data() + index(0, y);
        std::uint64_t* bits = row_bits_.data() + static_cast<std::size_t>(y) * row_words_;
        const auto set16 = [bits](int x, std::uint64_t mask) {  // bits x..x + 15 from mask
            const auto w = static_cast<std::size_t>(x) >> 6;
            const int off = x & 63;
            bits[w] |= mask << off;
            if (off > 48) bits[w + 1] |= mask >> (64 - off);
        };
        int x = area.x0;
#ifdef __SSE2__
        for (; x + 16 <= area.x1; x += 16) {
            const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(f + x));
            const int mask = _mm_movemask_epi8(_mm_cmpgt_epi8(v, _mm_setzero_si128()));
            if (mask != 0) set16(x, static_cast<std::uint64_t>(mask));
        }
#endif
        for (; x < area.x1; ++x) {
            if (f[x] & kSolid) bits[static_cast<std::size_t>(x) >> 6] |= std::uint64_t{1} << (x & 63);
        }
    }
    std::uint64_t block[64];
    const auto by0 = static_cast<std::size_t>(area.y0) / 64, by1 = (static_cast<std::size_t>(area.y1) + 63) / 64;
    const auto bx0 = static_cast<std::size_t>(area.x0) / 64, bx1 = (static_cast<std::size_t>(area.x1) + 63) / 64;
    const auto height = static_cast<std::size_t>(height_), width = static_cast<std::size_t>(width_);
    for (std::size_t by = by0; by < by1; ++by) {
        for (std::size_t bx = bx0; bx < bx1; ++bx) {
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
}

void ObstacleMap::build_summed_area() {
    const std::size_t w = static_cast<std::size_t>(width_);
    table_ = ZeroedArray<std::uint32_t>((w + 1) * (static_cast<std::size_t>(height_) + 1));
    for (int y = 0; y < height_; ++y) {
        std::uint32_t row = 0;
        const std::uint8_t* f = flags_.data() + static_cast<std::size_t>(y) * w;
        const std::uint32_t* above = &table_[static_cast<std::size_t>(y) * (w + 1)];
        std::uint32_t* here = &table_[static_cast<std::size_t>(y + 1) * (w + 1)];
        for (std::size_t x = 0; x < w; ++x) {
            row += f[x] & kSolid;
            here[x + 1] = above[x + 1] + row;
        }
    }
}

bool ObstacleMap::clear(Box box) const {
    const Box b = box.intersect(bounds());
    if (b.empty() || count_ == 0) return true;
    if (!table_.empty()) {
        return sum_at(b.x1, b.y1) - sum_at(b.x0, b.y1) - sum_at(b.x1, b.y0) + sum_at(b.x0, b.y0) == 0;
    }
    for (int y = b.y0; y < b.y1; ++y) {
        const std::uint8_t* f = flags_.data() + index(b.x0, y);
        for (int x = 0; x < b.x1 - b.x0; ++x) {
            if (f[x] & kSolid) return false;
        }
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

std::unique_ptr<LightBuffer> CourseKernel::make_buffer(Box box) const { return std::make_unique<CourseBuffer>(box); }

Box CourseKernel::reach(const PreparedLight& light) const { return prune_ ? light.reach : obstacles_.bounds(); }

namespace {

// With pruning, the sweep decides which pixels the light reaches. Rule 2's
// contribution is read from a table by d^2 when the light's reach holds few d^2
// (a faint light), or from steps over many pixels, and otherwise computed with
// exp() per pixel: whichever takes the fewest exp() calls.
struct CourseSetup final : LightSetup {
    VisibilityMask lit;
    std::vector<Color> by_d2;  // by_d2[d2] for d2 <= max_d2, or empty
    std::optional<FalloffSteps> steps;
};

// Building the steps costs about four exp() per level (measured: 10 us for a
// white light, 255 levels): with fewer receivers than that, exp() per pixel is cheaper.
constexpr std::int64_t kStepsReceiversPerLevel = 4;

}  // namespace


namespace {

// cells[i] = saturating_add(cells[i], add[i]) for i < n: rule 3, sixteen channels
// at a time where SSE2 is there (its unsigned saturating byte add is rule 3).
void add_saturating(Color* cells, const Color* add, std::size_t n) {
    static_assert(sizeof(Color) == 3, "Color is three packed bytes");
    auto* c = reinterpret_cast<std::uint8_t*>(cells);
    const auto* a = reinterpret_cast<const std::uint8_t*>(add);
    const std::size_t bytes = 3 * n;
    std::size_t i = 0;
#ifdef __SSE2__
    for (; i + 16 <= bytes; i += 16) {
        const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(c + i));
        const __m128i y = _mm_loadu_si128(reinterpret_cast<const __m128i*>(a + i));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(c + i), _mm_adds_epu8(x, y));
    }
#endif
    for (; i < bytes; ++i) c[i] = saturating_add(c[i], a[i]);
}

}  // namespace

std::unique_ptr<const LightSetup> CourseKernel::plan_for(const PreparedLight& prepared, Box receivers,
                                                        RenderStats& stats) const {
    if (!prune_ || prepared.max_d2 < 0 || receivers.empty()) return nullptr;
    auto plan = std::make_unique<CourseSetup>();
    SweepCounts counts;
    plan->lit = sweep_visibility(obstacles_, prepared.light.position, receivers, prepared.max_d2,
                                 visibility_ == Visibility::exact ? SweepModel::exact : SweepModel::course, counts);
    add_sweep_counts(stats, counts);
    // The cheapest way to rule 2: a table costs max_d2 + 1 exp() calls, the steps
    // about four per level, exp() per pixel one per receiver.
    const Light& light = prepared.light;
    const std::int64_t step_cost = kStepsReceiversPerLevel * FalloffSteps::levels(light.color);
    if (prepared.max_d2 < std::min(receivers.area(), step_cost)) {
        plan->by_d2.resize(static_cast<std::size_t>(prepared.max_d2) + 1);
        for (std::int64_t d2 = 0; d2 <= prepared.max_d2; ++d2) {
            plan->by_d2[static_cast<std::size_t>(d2)] = contribution(light.color, falloff(d2, light.strength));
        }
    } else if (light.strength <= FalloffSteps::kMaxStrength &&
               receivers.area() >= step_cost) {
        plan->steps.emplace(light.color, light.strength, prepared.max_d2);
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
    // With pruning the plan's mask says which pixels are lit (plan_for builds one
    // whenever the light reaches anything), and only those are visited.
    if (plan == nullptr) return;
    // Each run's contributions into a line, then added to the cells as bytes. Along
    // a row d^2 falls towards the light's column and rises after it, so the steps'
    // cursor only ever moves one way in each half.
    std::vector<Color> line(static_cast<std::size_t>(box.x1 - box.x0));
    if (plan->steps) {
        FalloffSteps::Cursor cursor(*plan->steps);
        accumulate_runs(plan->lit, box, from, prepared.max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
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
    } else {
        const Color* table = plan->by_d2.empty() ? nullptr : plan->by_d2.data();
        accumulate_runs(plan->lit, box, from, prepared.max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
            const std::int64_t dy = y - from.y;
            for (int x = a; x < b; ++x) {
                const std::int64_t dx = x - from.x, d2 = dx * dx + dy * dy;
                line[static_cast<std::size_t>(x - a)] =
                    table ? table[d2] : contribution(light.color, falloff(d2, light.strength));
            }
            add_saturating(cells, line.data(), static_cast<std::size_t>(b - a));
        });
    }
    add_counts(totals, stats);
}

namespace {

// Rule 4 for every pair (illumination, scene value), indexed by i * 256 + s: built
// with shade_channel itself, so a lookup is the rule, bit for bit.
const std::uint8_t* shade_table() {
    static const std::vector<std::uint8_t> table = [] {
        std::vector<std::uint8_t> t(256 * 256);
        for (int i = 0; i < 256; ++i)
            for (int s = 0; s < 256; ++s)
                t[static_cast<std::size_t>(i * 256 + s)] =
                    shade_channel(static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(s));
        return t;
    }();
    return table.data();
}

}  // namespace

void CourseKernel::shade(const LightBuffer& buffer, Box region, Image& out) const {
    const auto& acc = static_cast<const CourseBuffer&>(buffer);
    const std::uint8_t* table = shade_table();
    if (region.empty()) return;
    const int n = region.x1 - region.x0;
    for (int y = region.y0; y < region.y1; ++y) {  // by row pointers: index [k] is pixel (x0 + k, y)
        const std::uint8_t* flags = obstacles_.row(y) + region.x0;
        const Color* light = &acc.at(region.x0, y);
        const Color* scene = &scene_.pixels()[static_cast<std::size_t>(y) * static_cast<std::size_t>(scene_.width()) +
                                              static_cast<std::size_t>(region.x0)];
        Color* shaded = &out.at(region.x0, y);
        for (int k = 0; k < n; ++k) {
            const Color i = light[k], s = scene[k];
            const Color lit{table[i.r * 256 + s.r], table[i.g * 256 + s.g], table[i.b * 256 + s.b]};
            shaded[k] = ObstacleMap::is_solid_flag(flags[k]) ? kBlack : lit;
        }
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
    a.coverage_full += b.coverage_full;
    a.coverage_empty += b.coverage_empty;
    a.coverage_partial += b.coverage_partial;
}

}  // namespace raycaster::detail
