// The accuracy modes' model pieces (modes.hpp): precise shading's rounding, the
// modes' validation, how far a light reaches, and the sample pattern.
#include "modes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "format.hpp"

namespace raycaster::detail {
namespace {

std::int64_t make_odd(std::int64_t v) { return (v % 2 != 0) ? v : (v >= 0 ? v + 1 : v - 1); }

}  // namespace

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

LightPlan light_plan(const PreparedLight& prepared, const RenderOptions& options, Box image) {
    const Light& light = prepared.light;
    LightPlan p;
    // Area lights and sub-pixel samples exist only for exact visibility; course
    // visibility treats every light as a point at its pixel's centre.
    p.sampled = options.visibility == Visibility::exact && (options.samples > 1 || light.radius > 0);
    if (!options.prune) {
        // Analytic coverage sweeps the whole image (it has no per-pair reference path).
        p.max_d2 = options.coverage == Coverage::analytic ? farthest_d2(light.position, image)
                                                           : std::numeric_limits<std::int64_t>::max();
        p.reach = image;
        return p;
    }
    if (options.shading == Shading::course && !p.sampled) {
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
    const double k_min = options.shading == Shading::course
                             ? (1.0 - 1e-6) / brightest
                             : 0.5 / (static_cast<double>(brightest) * static_cast<double>(FixedColor::kOne));
    // exp(-d^2 / s) >= k_min  <=>  d^2 <= s * ln(1 / k_min), d measured between sample points.
    const double sample_d = std::sqrt(light.strength * std::log(1.0 / k_min)) * (1 + 1e-9);
    // A pixel sample lies within sqrt(2)/2 of its centre, a light sample within the radius
    // (plus its 1/q rounding) of the light's centre.
    const double centre_d = sample_d + (p.sampled ? light.radius + 0.7072 + 1e-3 : 0.0) + 1.0;
    const std::int64_t far = farthest_d2(light.position, image);
    const double centre_d2 = centre_d * centre_d;
    p.max_d2 = (std::isfinite(centre_d2) && centre_d2 < static_cast<double>(far))
                   ? static_cast<std::int64_t>(std::ceil(centre_d2))
                   : far;
    p.reach = box_within(light.position, p.max_d2, image);
    return p;
}

}  // namespace raycaster::detail
