#include "kernel.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

#ifdef __SSE2__
#include <emmintrin.h>
#endif
#if defined(__x86_64__) || defined(__i386__)
#include <tmmintrin.h>  // SSSE3, used where the CPU has it (contributions)
#endif

#include "raycaster/color.hpp"
#include "falloff_steps.hpp"
#include "modes.hpp"
#include "visibility/coverage.hpp"
#include "visibility/exact.hpp"
#include "visibility/pair_rule.hpp"
#include "visibility/sweep.hpp"

namespace raycaster::detail {

PreparedLight prepare_light(const Light& light, Box image) {
    PreparedLight p{light, -1, {}};
    const std::uint8_t brightest = std::max({light.color.r, light.color.g, light.color.b});
    const PixelLocation at = light.position;
    // The farthest pixel of the image from the light bounds the search.
    const std::int64_t far_d2 = farthest_d2(at, image);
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
    p.reach = box_within(at, p.max_d2, image);
    return p;
}

std::int64_t farthest_d2(PixelLocation at, Box image) {
    const std::int64_t fx = std::max<std::int64_t>(at.x - image.x0, image.x1 - 1 - at.x);
    const std::int64_t fy = std::max<std::int64_t>(at.y - image.y0, image.y1 - 1 - at.y);
    return fx * fx + fy * fy;
}

Box box_within(PixelLocation at, std::int64_t d2, Box image) {
    const std::int64_t r = integer_sqrt(d2);
    const auto clamp = [](std::int64_t v, int lo, int hi) {
        return static_cast<int>(std::clamp<std::int64_t>(v, lo, hi));
    };
    return Box{clamp(at.x - r, image.x0, image.x1), clamp(at.y - r, image.y0, image.y1),
               clamp(at.x + r + 1, image.x0, image.x1), clamp(at.y + r + 1, image.y0, image.y1)};
}

namespace {

// With pruning, course shading's rule 2 for a point light's lit runs is read from
// a table by d^2 when the light's reach holds few d^2 (a faint light), or from steps
// over many pixels, and otherwise computed with exp() per pixel: whichever takes
// the fewest exp() calls.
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

// The cheapest way to rule 2 for `light` over `receivers` pixels at d^2 up to
// max_d2: a table costs max_d2 + 1 exp() calls, the steps about four per level
// searched, exp() per pixel one per receiver.
Rule2Path rule2_path(std::int64_t max_d2, const Light& light, std::int64_t receivers) {
    const std::int64_t step_cost =
        kStepsReceiversPerLevel * FalloffSteps::levels(light.color, light.strength, max_d2);
    if (max_d2 < std::min(receivers, step_cost)) return Rule2Path::table;
    if (light.strength <= FalloffSteps::kMaxStrength && receivers >= step_cost) return Rule2Path::steps;
    return Rule2Path::exp;
}

// One pair's share added to a cell, for falloff factor k (exp(-d^2 / strength),
// times a lit fraction or averaged over sample pairs). Course shading truncates
// each light to 8 bits (rule 2 with k rounded to float); precise shading keeps 32
// fractional bits.
void add_light(Color& sum, Color color, double k) {
    sum = saturating_add(sum, contribution(color, static_cast<float>(k)));
}
std::uint64_t fixed_channel(std::uint8_t c, double k) {
    // 0 <= c * k <= 255, so the rounded value is at most kCap: no overflow.
    return round_non_negative(static_cast<double>(c) * k * static_cast<double>(FixedColor::kOne));
}
void add_light(FixedColor& sum, Color color, double k) {
    sum = saturating_add(sum,
                         FixedColor{fixed_channel(color.r, k), fixed_channel(color.g, k), fixed_channel(color.b, k)});
}
bool saturated(Color c) { return c == kWhite; }
bool saturated(const FixedColor& c) { return c.saturated(); }

// Whether a light's lit runs take course shading's rule 2 from a table, steps or
// exp() (LightKernel::Rule2): course shading of a point that reaches something,
// with pruning.
bool course_runs(const RenderOptions& options, const LightPlan& plan) {
    return options.shading == Shading::course && options.prune && !plan.sampled && plan.max_d2 >= 0;
}

double falloff_at(const Light& light, std::int64_t d2) { return std::exp(-static_cast<double>(d2) / light.strength); }

// How a plan decides which of its light's pixels are lit.
enum class Decide {
    rule,         // every open pair by the rule (no pruning)
    samples,      // every sample pair's segment by the exact traversal
    whole_reach,  // nothing to decide: no obstacle in or beside the reach
    sweep,        // the visibility sweep's mask
    coverage,     // the coverage sweep's wholly and partly lit pixels
};

// What plan_for decides once per light and every region then reads.
struct KernelPlan final : LightSetup {
    LightPlan scope;  // how far the light reaches (modes.hpp); max_d2 < 0: nowhere
    Decide decide = Decide::rule;
    VisibilityMask lit;                    // sweep
    std::optional<CoverageMap> coverage;   // coverage
    std::optional<SamplePattern> pattern;  // samples
    // Course shading of lit runs: rule 2 by d^2 (for d2 <= max_d2, and one black
    // entry after them), or the steps (the kernel's shared ones or own_steps), or
    // neither: exp() per pixel.
    ZeroedArray<Color> by_d2;
    const FalloffSteps* steps = nullptr;
    std::optional<FalloffSteps> own_steps;
};

}  // namespace

// The rule-2 tables that lights share: the falloff factors by d^2 of each strength
// that a table light has, and the steps of each colour and strength that a steps
// light has (the assignment's layout gives all its lights one strength). Each is
// built by the first thread that needs it, as long as the farthest reach among its
// lights needs: a table is exact up to the d^2 it is built for.
struct LightKernel::Rule2 {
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
        void ensure_built() {
            if (built.load(std::memory_order_acquire)) return;
            const std::lock_guard<std::mutex> lock(building);
            if (built.load(std::memory_order_relaxed)) return;
            build();  // a throw leaves it unbuilt, for the next caller
            built.store(true, std::memory_order_release);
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

    // The table for `light` on `path` that reaches at least max_d2 (built or not);
    // nullptr when there is none.
    Shared* match(Rule2Path path, const Light& light, std::int64_t max_d2) const {
        for (const auto& t : shared) {
            if (t->serves(path, light) && t->max_d2 >= max_d2) return t.get();
        }
        return nullptr;
    }
};

LightKernel::LightKernel(const Image& scene, const ObstacleMap& obstacles, const std::vector<PreparedLight>& lights,
                         const RenderOptions& options)
    : scene_(scene), obstacles_(obstacles), options_(options) {
    auto rule2 = std::make_unique<Rule2>();
    for (const PreparedLight& p : lights) {
        const LightPlan lp = light_plan(p, options_, obstacles_.bounds());
        if (!course_runs(options_, lp) || lp.reach.empty()) continue;
        const Rule2Path path = rule2_path(lp.max_d2, p.light, lp.reach.area());
        if (path == Rule2Path::exp) continue;
        auto it = std::find_if(rule2->shared.begin(), rule2->shared.end(),
                               [&](const auto& t) { return t->serves(path, p.light); });
        if (it == rule2->shared.end()) {
            it = rule2->shared.insert(it, std::make_unique<Rule2::Shared>());
            (*it)->path = path;
            (*it)->color = p.light.color;
            (*it)->strength = p.light.strength;
        }
        (*it)->max_d2 = std::max((*it)->max_d2, lp.max_d2);
    }
    rule2_ = std::move(rule2);
}

LightKernel::~LightKernel() = default;

std::unique_ptr<LightBuffer> LightKernel::make_buffer(Box box, Image& out, Summing summing) const {
    if (options_.shading == Shading::precise) return std::make_unique<Buffer<FixedColor>>(box);
    if (summing == Summing::apart) return std::make_unique<Buffer<Color>>(box);
    return std::make_unique<Buffer<Color>>(box, out.pixels().data(), out.width());
}

Box LightKernel::reach(const PreparedLight& light) const {
    const LightPlan p = light_plan(light, options_, obstacles_.bounds());
    return p.max_d2 < 0 ? Box{} : p.reach;
}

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
    for (std::size_t i = 0; i < bytes; ++i) c[i] = raycaster::saturating_add(c[i], a[i]);
}

}  // namespace

std::unique_ptr<const LightSetup> LightKernel::plan_for(const PreparedLight& prepared, Box receivers,
                                                       RenderStats& stats) const {
    auto plan = std::make_unique<KernelPlan>();
    plan->scope = light_plan(prepared, options_, obstacles_.bounds());
    const LightPlan& p = plan->scope;
    if (p.max_d2 < 0 || receivers.empty()) return plan;  // it lights nothing there
    const Light& light = prepared.light;
    if (p.sampled) {
        plan->decide = Decide::samples;
        plan->pattern.emplace(make_pattern(options_.samples, light.radius));
        return plan;
    }
    const bool analytic = options_.coverage == Coverage::analytic;
    if (!options_.prune && !analytic) {  // analytic coverage has no per-pair rule: it sweeps the whole image
        plan->decide = Decide::rule;
        return plan;
    }
    // A reach with no obstacle in it, nor in the pixel around it that a walk from
    // its edge may test (walk.hpp), is lit whole under either model (and every
    // pixel in it wholly): no sweep.
    const Box r = p.reach;
    // What the lit runs will hold: every pixel of the receivers within the reach,
    // or, after a visibility sweep, the pixels it set, out to the farthest of them.
    std::int64_t lit_d2 = p.max_d2;
    std::int64_t lit_pixels = receivers.area();
    if (!obstacles_.any() || obstacles_.clear(Box{r.x0 - 1, r.y0 - 1, r.x1 + 1, r.y1 + 1})) {
        plan->decide = Decide::whole_reach;
    } else if (analytic) {
        plan->decide = Decide::coverage;
        SweepCounts counts;
        plan->coverage.emplace(sweep_coverage(obstacles_, light.position, receivers, p.max_d2, counts));
        add_sweep_counts(stats, counts);
    } else {
        plan->decide = Decide::sweep;
        SweepCounts counts;
        plan->lit = sweep_visibility(obstacles_, light.position, receivers, p.max_d2,
                                     options_.visibility == Visibility::exact ? SweepModel::exact : SweepModel::course,
                                     counts);
        add_sweep_counts(stats, counts);
        lit_d2 = std::min(lit_d2, counts.farthest_d2);
        lit_pixels = static_cast<std::int64_t>(counts.pixels);
    }
    if (!course_runs(options_, p) || lit_d2 < 0) return plan;
    // Course shading's rule 2 for the runs, exact for d^2 up to lit_d2: a table,
    // steps, or exp() per pixel. Shared steps cover their lights' whole reach; a
    // light whose lit pixels end nearer takes steps of its own when those need
    // fewer searches, unless the shared ones are built already.
    const Rule2Path path = rule2_path(lit_d2, light, lit_pixels);
    Rule2::Shared* shared = path == Rule2Path::exp ? nullptr : rule2_->match(path, light, lit_d2);
    if (shared && path == Rule2Path::steps && !shared->built.load(std::memory_order_acquire) &&
        FalloffSteps::levels(light.color, light.strength, lit_d2) <
            FalloffSteps::levels(light.color, light.strength, shared->max_d2)) {
        shared = nullptr;
    }
    if (shared) shared->ensure_built();
    switch (path) {
        case Rule2Path::table:
            // One entry more, so that the runs may read each entry as four bytes.
            plan->by_d2 = ZeroedArray<Color>(static_cast<std::size_t>(lit_d2) + 2);
            if (shared) {
                contributions(light.color, shared->falloff.data(), plan->by_d2.size() - 1, plan->by_d2.data());
                break;
            }
            for (std::int64_t d2 = 0; d2 <= lit_d2; ++d2) {
                plan->by_d2[static_cast<std::size_t>(d2)] = contribution(light.color, falloff(d2, light.strength));
            }
            break;
        case Rule2Path::steps:
            if (shared) {
                plan->steps = &*shared->steps;
            } else {
                plan->steps = &plan->own_steps.emplace(light.color, light.strength, lit_d2);
            }
            break;
        case Rule2Path::exp: break;
    }
    return plan;
}

std::unique_ptr<const LightSetup> LightKernel::plan(const PreparedLight& prepared, RenderStats& stats) const {
    return plan_for(prepared, reach(prepared), stats);
}

void LightKernel::light(const PreparedLight& prepared, Box region, LightBuffer& buffer, RenderStats& stats) const {
    const auto own = plan_for(prepared, region.intersect(reach(prepared)), stats);
    light(prepared, own.get(), region, buffer, stats);
}

void LightKernel::light(const PreparedLight& prepared, const LightSetup* plan, Box region, LightBuffer& buffer,
                        RenderStats& stats) const {
    if (plan == nullptr) {  // every plan this kernel makes is a KernelPlan; engines pass back only those
        light(prepared, region, buffer, stats);
        return;
    }
    if (options_.shading == Shading::precise) {
        light_cells(prepared, *plan, region, static_cast<Buffer<FixedColor>&>(buffer), stats);
    } else {
        light_cells(prepared, *plan, region, static_cast<Buffer<Color>&>(buffer), stats);
    }
}

namespace {

// The calling thread's line of contributions, with room for `width` pixels and a
// spare entry for the table's four-byte copies; kept from one light to the next (a
// faint light's rows are short).
std::vector<Color>& line_of(std::size_t width) {
    thread_local std::vector<Color> line;
    if (line.size() < width + 1) line.resize(width + 1);
    return line;
}

// Course shading's rule 2 added into acc for the pixels of `box` that `lit` holds
// (within the light's reach), run by run: each run's contributions into a line,
// from the plan's steps, its table or exp(), then added to the cells as bytes.
template <class Mask>
void add_runs(const Mask& lit, const KernelPlan& plan, const Light& light, Box box, Buffer<Color>& acc,
              RenderStats& stats) {
    const PixelLocation from = light.position;
    const std::int64_t max_d2 = plan.scope.max_d2;
    std::vector<Color>& line = line_of(static_cast<std::size_t>(box.x1 - box.x0));
    if (plan.steps) {
        // Each pixel's step looked up by its d^2 (falloff_steps.hpp). A cursor
        // carried along the row, stepping as d^2 passed each step's end, took the
        // branch the CPU mispredicts most where the channels' levels interleave:
        // with the assignment's 8 coloured lights of 1e5, large_empty.png took 3.20
        // ms with the cursor and 1.48 ms with the look-up, large.png 1.72 and 1.10
        // ms; one white light (one channel's levels), 188-211 us and 202-215 us
        // (render loops, AMD EPYC, 2026-12-22).
        const FalloffSteps& steps = *plan.steps;
        accumulate_runs(lit, box, from, max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
            const std::int64_t dy = y - from.y;
            Color* out = line.data() - a;  // out[x] is pixel x
            std::int64_t dx = a - from.x, d2 = dx * dx + dy * dy;
            for (int x = a; x < b; ++x, d2 += 2 * dx + 1, ++dx) out[x] = steps.at(d2);
            add_saturating(cells, line.data(), static_cast<std::size_t>(b - a));
        });
    } else if (!plan.by_d2.empty()) {
        // Each pixel's three bytes copied as four (the table and the line have a
        // spare entry at the end): the fourth byte is overwritten by the next pixel's.
        const auto* table = reinterpret_cast<const std::uint8_t*>(plan.by_d2.data());
        accumulate_runs(lit, box, from, max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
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
        accumulate_runs(lit, box, from, max_d2, acc, stats, [&](Color* cells, int y, int a, int b) {
            const std::int64_t dy = y - from.y;
            for (int x = a; x < b; ++x) {
                const std::int64_t dx = x - from.x, d2 = dx * dx + dy * dy;
                line[static_cast<std::size_t>(x - a)] = contribution(light.color, falloff(d2, light.strength));
            }
            add_saturating(cells, line.data(), static_cast<std::size_t>(b - a));
        });
    }
}

// Precise shading's rule 2 for the same runs: exp() per pixel, in fixed point.
template <class Mask>
void add_runs(const Mask& lit, const KernelPlan& plan, const Light& light, Box box, Buffer<FixedColor>& acc,
              RenderStats& stats) {
    const PixelLocation from = light.position;
    accumulate_runs(lit, box, from, plan.scope.max_d2, acc, stats, [&](FixedColor* cells, int y, int a, int b) {
        const std::int64_t dy = y - from.y;
        for (int x = a; x < b; ++x) {
            const std::int64_t dx = x - from.x;
            add_light(cells[x - a], light.color, falloff_at(light, dx * dx + dy * dy));
        }
    });
}

// Every open pair of `box` decided by the rule itself: the reference path.
template <class Cell>
void light_by_rule(const ObstacleMap& obstacles, Visibility visibility, const Light& light, std::int64_t max_d2,
                   Box box, Buffer<Cell>& acc, RenderStats& stats) {
    const PixelLocation from = light.position;
    const PairRule rule(obstacles, from, visibility);
    VisibilityCounts counts;
    std::uint64_t adjacent = 0;
    for_each_receiver(obstacles, acc, box, from, max_d2, false, [](const Cell&) { return false; }, stats,
                      [&](int x, int y, std::int64_t d2, Cell& sum) {
        if (!rule.visible({x, y}, counts, adjacent)) {
            ++stats.shadowed;
            return;
        }
        ++stats.lit;
        add_light(sum, light.color, falloff_at(light, d2));
    });
    stats.adjacent += adjacent;
    stats.clear_boxes += counts.shortcuts;
    stats.walks += counts.traversals;
    stats.steps += counts.steps;
}

// Every sample pair of every pixel of `box` (modes.hpp), each segment decided by
// the exact traversal unless no obstacle lies in the box it spans.
template <class Cell>
void light_by_samples(const ObstacleMap& obstacles, bool prune, const Light& light, const LightPlan& scope,
                      const SamplePattern& pattern, Box box, Buffer<Cell>& acc, RenderStats& stats) {
    const PixelLocation from = light.position;
    const std::int64_t q = pattern.q;
    const double q2 = static_cast<double>(q) * static_cast<double>(q);
    const std::size_t pixel_count = pattern.pixel_offsets.size();
    const std::size_t light_count = pattern.light_offsets.size();
    const bool occluders = obstacles.any();
    const Box light_cells{from.x + pattern.light_cells.x0, from.y + pattern.light_cells.y0,
                          from.x + pattern.light_cells.x1, from.y + pattern.light_cells.y1};
    VisibilityCounts counts;
    const auto full = [](const Cell& c) { return saturated(c); };
    for_each_receiver(obstacles, acc, box, from, scope.max_d2, prune, full, stats,
                      [&](int x, int y, std::int64_t, Cell& sum) {
        // Every segment lies in the box spanned by the pixel and the light samples'
        // cells; with no obstacle there, none can be blocked.
        const bool check = occluders && !(prune && obstacles.clear(light_cells.unite({x, y, x + 1, y + 1})));
        if (occluders && !check) ++stats.clear_boxes;
        double k_sum = 0;  // summed in pair order: the same for every engine and thread
        for (std::size_t i = 0; i < pattern.pairs; ++i) {
            const SubPoint po = pattern.pixel_offsets[i % pixel_count];
            const SubPoint lo = pattern.light_offsets[i % light_count];
            const SubPoint a{std::int64_t{from.x} * q + lo.x, std::int64_t{from.y} * q + lo.y};
            const SubPoint b{std::int64_t{x} * q + po.x, std::int64_t{y} * q + po.y};
            if (check && !exact_segment_clear(obstacles, a, b, q, from, counts)) continue;
            const auto ex = static_cast<double>(b.x - a.x);
            const auto ey = static_cast<double>(b.y - a.y);
            k_sum += std::exp(-((ex * ex + ey * ey) / q2) / light.strength);
        }
        if (k_sum == 0) {
            ++stats.shadowed;
            return;
        }
        ++stats.lit;
        add_light(sum, light.color, k_sum / static_cast<double>(pattern.pairs));
    });
    stats.walks += counts.traversals;
    stats.steps += counts.steps;
}

}  // namespace

template <class Cell>
void LightKernel::light_cells(const PreparedLight& prepared, const LightSetup& setup, Box region, Buffer<Cell>& acc,
                              RenderStats& totals) const {
    const auto& plan = static_cast<const KernelPlan&>(setup);
    const LightPlan& scope = plan.scope;
    if (scope.max_d2 < 0) return;
    const Box box = region.intersect(scope.reach);
    if (box.empty()) return;
    // Counted locally: the buffer's byte stores could alias the caller's counters
    // and would keep the compiler from holding them in registers.
    RenderStats stats;
    const Light& light = prepared.light;
    switch (plan.decide) {
        case Decide::rule:
            light_by_rule(obstacles_, options_.visibility, light, scope.max_d2, box, acc, stats);
            break;
        case Decide::samples:
            light_by_samples(obstacles_, options_.prune, light, scope, *plan.pattern, box, acc, stats);
            break;
        case Decide::whole_reach:
            add_runs(WholeReach{}, plan, light, box, acc, stats);
            // Pairs lit by the clear-box test, where there was one (a scene without
            // obstacles needs none).
            if (obstacles_.any()) stats.clear_boxes += stats.lit;
            if (options_.coverage == Coverage::analytic) {  // every pixel wholly lit: f = 1
                stats.coverage_full += stats.lit;
                stats.coverage_empty += stats.shadowed;
            }
            break;
        case Decide::sweep:
            add_runs(plan.lit, plan, light, box, acc, stats);
            break;
        case Decide::coverage: {
            // Wholly lit pixels as exact visibility lights them, then the partial
            // ones: the contribution at the centre times f.
            add_runs(plan.coverage->full, plan, light, box, acc, stats);
            std::uint64_t partial = 0;
            const PixelLocation from = light.position;
            plan.coverage->for_each_partial(box, [&](int x, int y, double f) {
                ++partial;
                const std::int64_t dx = x - from.x, dy = y - from.y;
                acc.touch(y, x, x + 1);
                add_light(acc.at(x, y), light.color, falloff_at(light, dx * dx + dy * dy) * f);
            });
            // add_runs counted the partial pixels (within reach, not wholly lit) as shadowed.
            stats.coverage_full += stats.lit;
            stats.lit += partial;
            stats.shadowed -= partial;
            stats.coverage_partial += partial;
            stats.coverage_empty += stats.shadowed;
            break;
        }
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

namespace {

// The pixels of row y of `region` that some light added to (Buffer::touch): the
// rest hold nothing and stay black.
template <class Cell>
std::pair<int, int> lit_span(const Buffer<Cell>& acc, Box region, int y) {
    const auto [a, b] = acc.touched(y);
    return {std::max(a, region.x0), std::min(b, region.x1)};
}

}  // namespace

void LightKernel::shade(const LightBuffer& buffer, Box region, Image& out) const {
    static_assert(sizeof(Color) == 3, "Color is three packed bytes");
    if (region.empty()) return;
    if (options_.shading == Shading::precise) {
        const auto& acc = static_cast<const Buffer<FixedColor>&>(buffer);
        for (int y = region.y0; y < region.y1; ++y) {
            const auto [x0, x1] = lit_span(acc, region, y);
            for (int x = x0; x < x1; ++x) {
                if (obstacles_.solid_unchecked(x, y)) continue;  // black, as `out` is already
                const Color s = scene_.at(x, y);
                const FixedColor& i = acc.at(x, y);
                out.at(x, y) = {precise_shade_channel(i.r, s.r), precise_shade_channel(i.g, s.g),
                                precise_shade_channel(i.b, s.b)};
            }
        }
        return;
    }
    // Each pixel's light becomes its colour, in `out` itself (make_buffer), where a
    // buffer summing apart first copies it.
    const auto& acc = static_cast<const Buffer<Color>&>(buffer);
    for (int y = region.y0; y < region.y1; ++y) {
        const auto [x0, x1] = lit_span(acc, region, y);
        if (x0 >= x1) continue;
        Color* light = &out.at(x0, y);
        if (acc.own_cells()) {
            std::memcpy(static_cast<void*>(light), &acc.at(x0, y), 3 * static_cast<std::size_t>(x1 - x0));
        }
        const Color* scene = scene_.pixels().data() +
                             static_cast<std::size_t>(y) * static_cast<std::size_t>(scene_.width()) +
                             static_cast<std::size_t>(x0);
        shade_channels(reinterpret_cast<std::uint8_t*>(light), reinterpret_cast<const std::uint8_t*>(scene),
                       3 * static_cast<std::size_t>(x1 - x0));
        // The sweep may have lit solid pixels (sweep.hpp): they are black.
        obstacles_.for_each_solid_run(y, x0, x1, [&](int a, int b) {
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
