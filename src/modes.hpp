// What the accuracy modes add to the course model, for the one kernel (kernel.hpp)
// to use: precise shading's cells and its rounding, the sub-pixel sample pattern of
// sampled lights, and how far a light reaches under each mode.
//
// Precise shading (fixed point, rounded once) works under course or exact
// visibility; N x N stratified samples per pixel and area lights of a given radius
// need exact visibility; analytic coverage (point lights, one sample) lights a
// partly visible pixel by its lit fraction f (visibility/coverage.hpp), the
// contribution at its centre times f.
//
// Sampling. A pixel's N x N samples sit at the centres of an N x N grid over the
// pixel. A point light is one sample at its pixel's centre; an area light of radius
// r is M x M points (M = 2N, or 4 when N = 1) of a stratified grid mapped onto the
// disk of radius r by the concentric equal-area map. A (pixel, light) pair averages
// max(N^2, M^2) sample pairs: pair p joins pixel sample p mod N^2 with light sample p
// of a fixed shuffle, so every sample carries the same weight and pixel and disk
// positions are not correlated. Points are snapped to 1/(2 N 64) pixel at odd
// coordinates, so no sample ever lies on a cell boundary; each segment is then
// decided by exact_segment_clear (integers only). The falloff is averaged over the
// visible pairs, exp(-d^2 / strength) with d between the two sample points.
// Course visibility treats every light as a point (radius ignored) and needs
// samples == 1.
//
// Determinism: every (pixel, light) contribution is computed from start to end by
// one call, in a fixed order, and buffers add integers with a saturating add that
// is commutative and associative. So the result never depends on the engine, the
// thread count or the order in which threads add their lights.
#pragma once

#include <cstdint>
#include <vector>

#include "kernel.hpp"
#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "raycaster/render.hpp"
#include "visibility/exact.hpp"

namespace raycaster::detail {

// Precise shading's cell: per channel, light in units of 2^-32 of one 8-bit step,
// capped at 255 (anything above shades to white anyway). For non-negative values
// min(a + b, cap) is commutative and associative, so the order lights are added in never matters.
struct FixedColor {
    static constexpr int kFractionBits = 32;
    static constexpr std::uint64_t kOne = std::uint64_t{1} << kFractionBits;
    static constexpr std::uint64_t kCap = 255 * kOne;

    std::uint64_t r = 0, g = 0, b = 0;

    friend constexpr bool operator==(FixedColor, FixedColor) = default;
    bool saturated() const { return r == kCap && g == kCap && b == kCap; }
};

// x rounded to the nearest integer, halves up: std::llround for 0 <= x < 2^52,
// inline (the library call was 8% of an analytic render). The truncation t is
// floor(x), and x - t is exact there, so the comparison with 1/2 is too. (Signed,
// because converting a double to a signed 64-bit integer is one instruction on
// x86-64 and to an unsigned one is a branch around two.)
constexpr std::uint64_t round_non_negative(double x) {
    const auto t = static_cast<std::int64_t>(x);
    return static_cast<std::uint64_t>(t) + (x - static_cast<double>(t) >= 0.5 ? 1 : 0);
}

constexpr std::uint64_t saturating_add(std::uint64_t a, std::uint64_t b) {
    // a, b <= kCap < 2^40, so the sum cannot wrap.
    return std::min(a + b, FixedColor::kCap);
}
constexpr FixedColor saturating_add(FixedColor a, FixedColor b) {
    return {saturating_add(a.r, b.r), saturating_add(a.g, b.g), saturating_add(a.b, b.b)};
}

// One channel of precise shading: round(min(I, 255) * s / 255) for illumination I
// (in fixed point) and scene value s, in integer arithmetic, halves rounded up.
std::uint8_t precise_shade_channel(std::uint64_t illumination, std::uint8_t scene);

// The largest N for --samples (N x N points per pixel).
inline constexpr int kMaxSamples = 64;

// Throws std::invalid_argument naming the field and value when options or lights
// ask for something the modes cannot do: samples outside 1..kMaxSamples, samples > 1
// without exact visibility (sampling is defined with exact visibility per sample),
// or a light radius that is not finite, is negative or exceeds kMaxLightRadius.
void validate_modes(const RenderOptions& options, const std::vector<Light>& lights);

// How far one light reaches under the options, and whether it is sampled.
struct LightPlan {
    bool sampled = false;      // false: one centre-to-centre pair per pixel
    std::int64_t max_d2 = -1;  // pixels whose centre is farther (squared) get nothing; -1: nothing at all
    Box reach;                 // the pixels within max_d2, clipped to the image
};

// Course shading of a point (one sample): the light's own exact cull (kernel.hpp's
// prepare_light), or the whole image without pruning. Otherwise the distance
// beyond which no sample pair can still change a cell.
LightPlan light_plan(const PreparedLight& light, const RenderOptions& options, Box image);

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

// The pattern of n x n samples per pixel for a light of `radius`.
SamplePattern make_pattern(int n, double radius);

}  // namespace raycaster::detail
