// The accuracy modes that the 8-bit kernel (kernel.hpp) does not cover, as one
// Kernel: precise shading (fixed point, rounded once) under course or exact
// visibility, N x N stratified samples per pixel, and area lights of a given radius.
// (Course shading of point lights at one sample, under either visibility, is
// CourseKernel's.)
//
// What a render does is planned once per light (LightPlan), so that a scene only
// pays for what it calls for:
//   - no obstacles in the scene: no visibility work at all, every open pixel in
//     reach is lit;
//   - samples == 1 and radius == 0: one centre-to-centre pair per pixel, decided by
//     the visibility sweep (visibility/sweep.hpp), no sampling code runs;
//   - analytic coverage (point lights, one sample): the coverage sweep
//     (visibility/coverage.hpp) gives the wholly lit pixels as runs and the partial
//     ones with their lit fraction f; a pixel receives the contribution at its
//     centre times f (f = 1: the same bits as exact visibility);
//   - otherwise: sampled pairs, each decided by the exact rule on sub-pixel points.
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
#include <memory>
#include <vector>

#include "kernel.hpp"
#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "raycaster/render.hpp"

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

// The largest radius (pixels) an area light may have: keeps sample coordinates far
// inside 64-bit range and the sample pattern meaningful.
// The largest N for --samples (N x N points per pixel).
inline constexpr int kMaxSamples = 64;

// Throws std::invalid_argument naming the field and value when options or lights
// ask for something the modes cannot do: samples outside 1..kMaxSamples, samples > 1
// without exact visibility (sampling is defined with exact visibility per sample),
// or a light radius that is not finite, is negative or exceeds kMaxLightRadius.
void validate_modes(const RenderOptions& options, const std::vector<Light>& lights);

// How one light is simulated, decided once from the options and the light.
struct LightPlan {
    bool sampled = false;      // false: one centre-to-centre pair per pixel
    std::int64_t max_d2 = -1;  // pixels whose centre is farther (squared) get nothing; -1: nothing at all
    Box reach;                 // the pixels within max_d2, clipped to the image
};

struct SamplePattern;  // the sub-pixel points of a sampled render (kernel_modes.cpp)

class ModesKernel final : public Kernel {
public:
    // Precondition: validate_modes(options, lights) passed for every light rendered;
    // `scene` and `obstacles` outlive the kernel.
    ModesKernel(const Image& scene, const ObstacleMap& obstacles, const RenderOptions& options);

    // Buffers of their own: the sums are wider than a pixel (precise) or shaded
    // per pixel.
    std::unique_ptr<LightBuffer> make_buffer(Box box, Image& out) const override;
    Box reach(const PreparedLight& light) const override;
    void light(const PreparedLight& light, Box region, LightBuffer& buf, RenderStats& stats) const override;
    // The per-light work shared by every region: the plan, the sample pattern, and
    // for one sample per pixel the sweep's lit pixels over the light's whole reach.
    std::unique_ptr<const LightSetup> plan(const PreparedLight& light, RenderStats& stats) const override;
    void light(const PreparedLight& light, const LightSetup* setup, Box region, LightBuffer& buf,
               RenderStats& stats) const override;
    void shade(const LightBuffer& buf, Box region, Image& out) const override;

    LightPlan light_plan(const PreparedLight& light) const;

private:
    template <class Cell>
    void light_cell(const PreparedLight& light, const LightSetup* setup, Box region, Buffer<Cell>& acc,
                    RenderStats& stats) const;
    template <class Cell, class Strategy>
    void light_point(const PreparedLight& light, const LightPlan& plan, const Strategy& visibility, Box box,
                     Buffer<Cell>& acc, RenderStats& stats) const;
    template <class Cell>
    void light_sampled(const PreparedLight& light, const LightPlan& plan, const SamplePattern& pattern, Box box,
                       Buffer<Cell>& acc, RenderStats& stats) const;

    const Image& scene_;
    const ObstacleMap& obstacles_;
    RenderOptions options_;
};

}  // namespace raycaster::detail
