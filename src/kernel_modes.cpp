#include "kernel_modes.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "format.hpp"
#include "raycaster/color.hpp"
#include "raycaster/walk.hpp"
#include "visibility/pair_rule.hpp"
#include "visibility/coverage.hpp"
#include "visibility/exact.hpp"
#include "visibility/sweep.hpp"

namespace raycaster::detail {
namespace {

// No obstacle anywhere: nothing to decide. The kernel picks this strategy instead
// of running any visibility code when the scene has no obstacles.
struct Unblocked {
    Unblocked(const ObstacleMap&, PixelLocation, Box, bool) {}
    bool visible(PixelLocation, VisibilityCounts&, std::uint64_t&) const { return true; }
};

// Adding one light's share to a cell. Course shading truncates each light to 8 bits
// (rule 2 with k rounded to float); precise shading keeps 32 fractional bits.
void add_light(Color& sum, Color color, double k) {
    sum = saturating_add(sum, contribution(color, static_cast<float>(k)));
}
std::uint64_t fixed_channel(std::uint8_t c, double k) {
    // 0 <= c * k <= 255, so the rounded value is at most kCap: no overflow.
    return static_cast<std::uint64_t>(std::llround(static_cast<double>(c) * k * static_cast<double>(FixedColor::kOne)));
}
void add_light(FixedColor& sum, Color color, double k) {
    sum = saturating_add(sum,
                         FixedColor{fixed_channel(color.r, k), fixed_channel(color.g, k), fixed_channel(color.b, k)});
}
bool saturated(Color c) { return c == kWhite; }
bool saturated(const FixedColor& c) { return c.saturated(); }

}  // namespace

// The sub-pixel points of a sampled render, in units of 1/q pixel. q = 2 N m with m
// even: pixel samples sit at odd multiples of m inside the pixel and light samples at
// odd coordinates, so no point ever lies on a cell boundary (boundaries are the
// multiples of q, which are even).
struct SamplePattern {
    static constexpr std::int64_t kSubdivision = 64;  // m: light samples snap to 1/(2 N m) pixel
    std::int64_t q = 0;
    std::vector<SubPoint> pixel_offsets;  // N x N, from the pixel's top-left corner
    std::vector<SubPoint> light_offsets;  // from the light pixel's top-left corner
    std::size_t pairs = 0;                // pairs per (pixel, light)
    Box light_cells;                      // cells holding light samples, relative to the light's cell
};

namespace {

std::int64_t make_odd(std::int64_t v) { return (v % 2 != 0) ? v : (v >= 0 ? v + 1 : v - 1); }

SamplePattern make_pattern(int n, double radius) {
    SamplePattern s;
    const std::int64_t m = SamplePattern::kSubdivision;
    s.q = 2 * n * m;
    for (int iy = 0; iy < n; ++iy) {
        for (int ix = 0; ix < n; ++ix) s.pixel_offsets.push_back({(2 * ix + 1) * m, (2 * iy + 1) * m});
    }
    const std::int64_t centre = s.q / 2;  // even, never a multiple of q
    if (radius == 0) {
        s.light_offsets.push_back({centre, centre});
    } else {
        // M x M stratified points of the square mapped onto the disk by the concentric
        // (equal-area) map, so every stratum carries the same weight. M = 2N (4 for
        // N = 1): the light is sampled more finely than the pixel, and M^2 is a
        // multiple of N^2, so the M^2 pairs use every pixel sample equally often.
        const int mm = n == 1 ? 4 : 2 * n;
        const double big_r = radius * static_cast<double>(s.q);
        constexpr double quarter_pi = 0.78539816339744830962;
        for (int j = 0; j < mm; ++j) {
            for (int i = 0; i < mm; ++i) {
                const double u = static_cast<double>(2 * i + 1 - mm) / mm;
                const double v = static_cast<double>(2 * j + 1 - mm) / mm;
                double r, phi;
                if (u == 0 && v == 0) {
                    r = 0, phi = 0;  // the centre (odd M)
                } else if (std::fabs(u) > std::fabs(v)) {
                    r = u, phi = quarter_pi * (v / u);
                } else {
                    r = v, phi = 2 * quarter_pi - quarter_pi * (u / v);
                }
                // The positions are computed in floating point once; what they see is
                // then decided in integers.
                const std::int64_t ox = make_odd(std::llround(big_r * r * std::cos(phi)));
                const std::int64_t oy = make_odd(std::llround(big_r * r * std::sin(phi)));
                s.light_offsets.push_back({centre + ox, centre + oy});
            }
        }
    }
    const std::size_t k = s.light_offsets.size();
    s.pairs = std::max(s.pixel_offsets.size(), k);  // k is 1 or a multiple of N^2
    // Pair p uses pixel sample p % N^2 and light sample p: shuffle the light samples
    // once, by a fixed Fisher-Yates with an integer hash, so that a pixel sample's
    // place in its pixel does not correlate with its light sample's place in the disk
    // (a correlation would bias penumbrae). Fixed, so every pixel and every run pairs
    // alike.
    std::uint64_t state = 0x9E3779B97F4A7C15ull;
    const auto next = [&state] {  // splitmix64
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    };
    for (std::size_t i = k; i > 1; --i) std::swap(s.light_offsets[i - 1], s.light_offsets[next() % i]);
    const auto floor_div = [](std::int64_t a, std::int64_t q) { return a >= 0 ? a / q : -((-a + q - 1) / q); };
    Box cells{0, 0, 0, 0};
    for (const SubPoint& o : s.light_offsets) {
        const Box c{static_cast<int>(floor_div(o.x, s.q)), static_cast<int>(floor_div(o.y, s.q)),
                    static_cast<int>(floor_div(o.x, s.q)) + 1, static_cast<int>(floor_div(o.y, s.q)) + 1};
        cells = cells.unite(c);
    }
    s.light_cells = cells;
    return s;
}

// What plan() builds once per light and every region then reads.
struct ModesSetup final : LightSetup {
    LightPlan plan;
    std::optional<SamplePattern> pattern;  // sampled lights only
    std::optional<VisibilityMask> lit;    // course or exact visibility over the whole reach, with pruning
    std::optional<CoverageMap> coverage;  // analytic coverage over the whole reach (a scene with obstacles)
};

SweepModel sweep_model(Visibility v) { return v == Visibility::exact ? SweepModel::exact : SweepModel::course; }

std::int64_t far_d2(PixelLocation at, Box image) {
    const std::int64_t fx = std::max<std::int64_t>(at.x - image.x0, image.x1 - 1 - at.x);
    const std::int64_t fy = std::max<std::int64_t>(at.y - image.y0, image.y1 - 1 - at.y);
    return fx * fx + fy * fy;
}

Box box_within(PixelLocation at, std::int64_t d2, Box image) {
    auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(d2)));
    while (r * r > d2) --r;
    while ((r + 1) * (r + 1) <= d2) ++r;
    const auto clamp = [](std::int64_t v, int lo, int hi) {
        return static_cast<int>(std::clamp<std::int64_t>(v, lo, hi));
    };
    return Box{clamp(at.x - r, image.x0, image.x1), clamp(at.y - r, image.y0, image.y1),
               clamp(at.x + r + 1, image.x0, image.x1), clamp(at.y + r + 1, image.y0, image.y1)};
}

}  // namespace

std::uint8_t precise_shade_channel(std::uint64_t illumination, std::uint8_t scene) {
    const std::uint64_t i = std::min(illumination, FixedColor::kCap);
    // i * s <= 255 * 2^32 * 255 < 2^56: exact in 64 bits.
    const std::uint64_t denominator = 255 * FixedColor::kOne;
    return static_cast<std::uint8_t>((i * scene + denominator / 2) / denominator);
}

void validate_modes(const RenderOptions& options, const std::vector<Light>& lights) {
    if (options.samples < 1 || options.samples > kMaxSamples) {
        throw std::invalid_argument("samples must be between 1 and " + std::to_string(kMaxSamples) + ", got " +
                                    std::to_string(options.samples));
    }
    if (options.samples > 1 && options.visibility != Visibility::exact) {
        throw std::invalid_argument("samples " + std::to_string(options.samples) + " needs visibility 'exact' (got '" +
                                    std::string(visibility_name(options.visibility)) +
                                    "'): every sample is decided by the exact rule");
    }
    if (options.coverage == Coverage::analytic) {
        const auto refuse = [](const std::string& what) {
            throw std::invalid_argument("coverage 'analytic' " + what);
        };
        if (options.visibility != Visibility::exact) {
            refuse("needs visibility 'exact', got '" + std::string(visibility_name(options.visibility)) + "'");
        }
        if (options.shading != Shading::precise) {
            refuse("needs shading 'precise', got '" + std::string(shading_name(options.shading)) + "'");
        }
        if (options.samples != 1) {
            refuse("replaces sampling: samples must be 1, got " + std::to_string(options.samples));
        }
        for (std::size_t i = 0; i < lights.size(); ++i) {
            if (lights[i].radius != 0) {
                refuse("covers point lights only: light " + std::to_string(i) + " has radius " +
                       format_double(lights[i].radius) + " (sample area lights with --samples instead)");
            }
        }
    }
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const double r = lights[i].radius;
        if (!(std::isfinite(r) && r >= 0 && r <= kMaxLightRadius)) {
            throw std::invalid_argument("light " + std::to_string(i) + ": radius must be finite, >= 0 and <= " +
                                        format_double(kMaxLightRadius) + ", got " + format_double(r));
        }
    }
}

ModesKernel::ModesKernel(const Image& scene, const ObstacleMap& obstacles, const RenderOptions& options)
    : scene_(scene), obstacles_(obstacles), options_(options) {}

LightPlan ModesKernel::light_plan(const PreparedLight& prepared) const {
    const Light& light = prepared.light;
    const Box image = obstacles_.bounds();
    LightPlan p;
    // Area lights and sub-pixel samples exist only for exact visibility; course
    // visibility treats every light as a point at its pixel's centre.
    p.sampled = options_.visibility == Visibility::exact && (options_.samples > 1 || light.radius > 0);
    if (!options_.prune) {
        // Analytic coverage sweeps the whole image (it has no per-pair reference path).
        p.max_d2 = options_.coverage == Coverage::analytic ? far_d2(light.position, image)
                                                           : std::numeric_limits<std::int64_t>::max();
        p.reach = image;
        return p;
    }
    if (options_.shading == Shading::course && !p.sampled) {
        // The course's own exact cull (kernel.cpp): beyond max_d2 a contribution truncates to 0.
        p.max_d2 = prepared.max_d2;
        p.reach = prepared.reach;
        return p;
    }
    const int brightest = std::max({light.color.r, light.color.g, light.color.b});
    if (brightest == 0) return p;
    // The smallest falloff that can still change a cell: 1 / brightest for 8-bit
    // shading (scaled down by a safety factor for the float rounding of k), half a
    // fixed-point unit for precise shading.
    const double k_min = options_.shading == Shading::course
                             ? (1.0 - 1e-6) / brightest
                             : 0.5 / (static_cast<double>(brightest) * static_cast<double>(FixedColor::kOne));
    // exp(-d^2 / s) >= k_min  <=>  d^2 <= s * ln(1 / k_min), d measured between sample points.
    const double sample_d = std::sqrt(light.strength * std::log(1.0 / k_min)) * (1 + 1e-9);
    // A pixel sample lies within sqrt(2)/2 of its centre, a light sample within the radius
    // (plus its 1/q rounding) of the light's centre.
    const double centre_d = sample_d + (p.sampled ? light.radius + 0.7072 + 1e-3 : 0.0) + 1.0;
    const std::int64_t far = far_d2(light.position, image);
    const double centre_d2 = centre_d * centre_d;
    p.max_d2 = (std::isfinite(centre_d2) && centre_d2 < static_cast<double>(far))
                   ? static_cast<std::int64_t>(std::ceil(centre_d2))
                   : far;
    p.reach = box_within(light.position, p.max_d2, image);
    return p;
}

std::unique_ptr<LightBuffer> ModesKernel::make_buffer(Box box, Image&) const {
    if (options_.shading == Shading::precise) return std::make_unique<Buffer<FixedColor>>(box);
    return std::make_unique<Buffer<Color>>(box);
}

Box ModesKernel::reach(const PreparedLight& light) const {
    const LightPlan p = light_plan(light);
    return p.max_d2 < 0 ? Box{} : p.reach;
}

void ModesKernel::light(const PreparedLight& light, Box region, LightBuffer& buf, RenderStats& stats) const {
    this->light(light, nullptr, region, buf, stats);
}

std::unique_ptr<const LightSetup> ModesKernel::plan(const PreparedLight& light, RenderStats& stats) const {
    auto setup = std::make_unique<ModesSetup>();
    setup->plan = light_plan(light);
    if (setup->plan.max_d2 < 0) return setup;
    if (setup->plan.sampled) {
        setup->pattern.emplace(make_pattern(options_.samples, light.light.radius));
    } else if (options_.coverage == Coverage::analytic) {
        if (obstacles_.any()) {
            SweepCounts counts;
            setup->coverage.emplace(
                sweep_coverage(obstacles_, light.light.position, setup->plan.reach, setup->plan.max_d2, counts));
            add_sweep_counts(stats, counts);
        }
    } else if (options_.prune && obstacles_.any()) {
        SweepCounts counts;
        setup->lit.emplace(sweep_visibility(obstacles_, light.light.position, setup->plan.reach, setup->plan.max_d2,
                                             sweep_model(options_.visibility), counts));
        add_sweep_counts(stats, counts);
    }
    return setup;
}

void ModesKernel::light(const PreparedLight& light, const LightSetup* setup, Box region, LightBuffer& buf,
                        RenderStats& stats) const {
    if (options_.shading == Shading::precise) {
        light_cell(light, setup, region, static_cast<Buffer<FixedColor>&>(buf), stats);
    } else {
        light_cell(light, setup, region, static_cast<Buffer<Color>&>(buf), stats);
    }
}

template <class Cell>
void ModesKernel::light_cell(const PreparedLight& light, const LightSetup* setup, Box region, Buffer<Cell>& acc,
                             RenderStats& stats) const {
    // Engines pass back only setups that plan() made, so the cast is safe.
    const auto* shared = static_cast<const ModesSetup*>(setup);
    const LightPlan p = shared ? shared->plan : light_plan(light);
    if (p.max_d2 < 0) return;
    const Box box = region.intersect(p.reach);
    if (box.empty()) return;
    const PixelLocation from = light.light.position;
    if (p.sampled) {
        if (shared && shared->pattern) {
            light_sampled(light, p, *shared->pattern, box, acc, stats);
        } else {
            light_sampled(light, p, make_pattern(options_.samples, light.light.radius), box, acc, stats);
        }
        return;
    }
    // One centre-to-centre pair per pixel; a scene without obstacles runs no visibility code.
    if (!obstacles_.any()) {
        const std::uint64_t lit = stats.lit, shadowed = stats.shadowed;
        light_point(light, p, Unblocked(obstacles_, from, box, options_.prune), box, acc, stats);
        if (options_.coverage == Coverage::analytic) {  // every pixel wholly lit: f = 1
            stats.coverage_full += stats.lit - lit;
            stats.coverage_empty += stats.shadowed - shadowed;
        }
        return;
    }
    const auto add = [&light, from](Cell* cells, int y, int a, int b) {
        const std::int64_t dy = y - from.y;
        for (int x = a; x < b; ++x) {
            const std::int64_t dx = x - from.x;
            const auto d2 = static_cast<double>(dx * dx + dy * dy);
            add_light(cells[x - a], light.light.color, std::exp(-d2 / light.light.strength));
        }
    };
    if (options_.coverage == Coverage::analytic) {
        std::optional<CoverageMap> own;
        const CoverageMap* map = shared && shared->coverage ? &*shared->coverage : nullptr;
        if (!map) {  // only this region's pixels
            SweepCounts counts;
            own.emplace(sweep_coverage(obstacles_, from, box, p.max_d2, counts));
            add_sweep_counts(stats, counts);
            map = &*own;
        }
        // Wholly lit pixels as exact visibility lights them, then the partial ones:
        // the contribution at the centre times f.
        const std::uint64_t lit = stats.lit, shadowed = stats.shadowed;
        accumulate_runs(map->full, box, from, p.max_d2, acc, stats, add);
        std::uint64_t partial = 0;
        for (int y = box.y0; y < box.y1; ++y) {
            const std::int64_t dy = y - from.y;
            map->for_each_partial(y, box.x0, box.x1, [&](int x, double f) {
                ++partial;
                const std::int64_t dx = x - from.x;
                const auto d2 = static_cast<double>(dx * dx + dy * dy);
                add_light(acc.at(x, y), light.light.color, std::exp(-d2 / light.light.strength) * f);
            });
        }
        // accumulate_runs counted the partial pixels (within reach, not wholly lit) as shadowed.
        stats.coverage_full += stats.lit - lit;
        stats.lit += partial;
        stats.shadowed -= partial;
        stats.coverage_partial += partial;
        stats.coverage_empty += stats.shadowed - shadowed;
        return;
    }
    if (!options_.prune) {
        light_point(light, p, PairRule(obstacles_, from, options_.visibility), box, acc, stats);
    } else if (shared && shared->lit) {
        accumulate_runs(*shared->lit, box, from, p.max_d2, acc, stats, add);
    } else {  // only this region's pixels
        SweepCounts counts;
        const VisibilityMask own =
            sweep_visibility(obstacles_, from, box, p.max_d2, sweep_model(options_.visibility), counts);
        add_sweep_counts(stats, counts);
        accumulate_runs(own, box, from, p.max_d2, acc, stats, add);
    }
}

template <class Cell, class Strategy>
void ModesKernel::light_point(const PreparedLight& prepared, const LightPlan& p, const Strategy& visibility, Box box,
                              Buffer<Cell>& acc, RenderStats& stats) const {
    const Light& light = prepared.light;
    const PixelLocation from = light.position;
    VisibilityCounts counts;
    std::uint64_t adjacent = 0;
    const auto full = [](const Cell& c) { return saturated(c); };
    for_each_receiver(obstacles_, acc, box, from, p.max_d2, options_.prune, full, stats,
                      [&](int x, int y, std::int64_t d2, Cell& sum) {
        if (!visibility.visible({x, y}, counts, adjacent)) {
            ++stats.shadowed;
            return;
        }
        ++stats.lit;
        add_light(sum, light.color, std::exp(-static_cast<double>(d2) / light.strength));
    });
    stats.adjacent += adjacent;
    stats.clear_boxes += counts.shortcuts;
    stats.walks += counts.traversals;
    stats.steps += counts.steps;
}

template <class Cell>
void ModesKernel::light_sampled(const PreparedLight& prepared, const LightPlan& p, const SamplePattern& pattern,
                                Box box, Buffer<Cell>& acc, RenderStats& stats) const {
    const Light& light = prepared.light;
    const PixelLocation from = light.position;
    const std::int64_t q = pattern.q;
    const double q2 = static_cast<double>(q) * static_cast<double>(q);
    const std::size_t pixel_count = pattern.pixel_offsets.size();
    const std::size_t light_count = pattern.light_offsets.size();
    const bool occluders = obstacles_.any();
    const Box light_cells{from.x + pattern.light_cells.x0, from.y + pattern.light_cells.y0,
                          from.x + pattern.light_cells.x1, from.y + pattern.light_cells.y1};
    VisibilityCounts counts;
    const auto full = [](const Cell& c) { return saturated(c); };
    for_each_receiver(obstacles_, acc, box, from, p.max_d2, options_.prune, full, stats,
                      [&](int x, int y, std::int64_t, Cell& sum) {
        // Every segment lies in the box spanned by the pixel and the light samples'
        // cells; with no obstacle there (other than possibly none), none can be blocked.
        const bool check =
            occluders && !(options_.prune && obstacles_.clear(light_cells.unite({x, y, x + 1, y + 1})));
        if (occluders && !check) ++stats.clear_boxes;
        double k_sum = 0;  // summed in pair order: the same for every engine and thread
        for (std::size_t i = 0; i < pattern.pairs; ++i) {
            const SubPoint po = pattern.pixel_offsets[i % pixel_count];
            const SubPoint lo = pattern.light_offsets[i % light_count];
            const SubPoint a{std::int64_t{from.x} * q + lo.x, std::int64_t{from.y} * q + lo.y};
            const SubPoint b{std::int64_t{x} * q + po.x, std::int64_t{y} * q + po.y};
            if (check && !exact_segment_clear(obstacles_, a, b, q, from, counts)) continue;
            const auto ex = static_cast<double>(b.x - a.x);
            const auto ey = static_cast<double>(b.y - a.y);
            k_sum += std::exp(-((ex * ex + ey * ey) / q2) / light.strength);
        }
        if (k_sum == 0) {
            ++stats.shadowed;
            return;
        }
        add_light(sum, light.color, k_sum / static_cast<double>(pattern.pairs));
    });
    stats.walks += counts.traversals;
    stats.steps += counts.steps;
}

void ModesKernel::shade(const LightBuffer& buf, Box region, Image& out) const {
    for (int y = region.y0; y < region.y1; ++y) {
        for (int x = region.x0; x < region.x1; ++x) {
            if (obstacles_.solid_unchecked(x, y)) {
                out.at(x, y) = kBlack;
                continue;
            }
            const Color s = scene_.at(x, y);
            if (options_.shading == Shading::precise) {
                const FixedColor& i = static_cast<const Buffer<FixedColor>&>(buf).at(x, y);
                out.at(x, y) = {precise_shade_channel(i.r, s.r), precise_shade_channel(i.g, s.g),
                                precise_shade_channel(i.b, s.b)};
            } else {
                out.at(x, y) = raycaster::shade(static_cast<const Buffer<Color>&>(buf).at(x, y), s);
            }
        }
    }
}

}  // namespace raycaster::detail
