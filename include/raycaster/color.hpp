// Colour and the course's colour arithmetic (rules 1-4 of the model).
//
// Every function here reproduces the assignment's arithmetic exactly, including
// where it rounds to float and where it truncates to 8 bits. Do not "simplify"
// an expression: each cast is part of the model.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace raycaster {

// Three 8-bit channels. Used for scene pixels, light colours and illumination.
struct Color {
    std::uint8_t r = 0;
    std::uint8_t g = 0;
    std::uint8_t b = 0;

    friend constexpr bool operator==(Color, Color) = default;
};

inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kWhite{255, 255, 255};

// Rule 1: a pixel is solid when red + green + blue < 10.
constexpr bool is_obstacle(Color c) { return int{c.r} + int{c.g} + int{c.b} < 10; }

// Rule 2, first half: the falloff factor exp(-d2 / strength), evaluated in double
// and then rounded to float (the course stores it as float).
inline float falloff(std::int64_t d2, double strength) {
    return static_cast<float>(std::exp(-static_cast<double>(d2) / strength));
}

// Rule 2, second half: one channel of a light's contribution, min(c * k, 255) in
// float, truncated to 8 bits.
inline std::uint8_t scale_channel(std::uint8_t c, float k) {
    return static_cast<std::uint8_t>(std::min(static_cast<float>(c) * k, 255.0f));
}

inline Color contribution(Color light, float k) {
    return {scale_channel(light.r, k), scale_channel(light.g, k), scale_channel(light.b, k)};
}

// Rule 3: per-channel saturating addition. For non-negative values it is
// commutative and associative (min(a + b, 255) summed in any order equals
// min(sum, 255)), which is why the parallel engines may add in any order.
constexpr std::uint8_t saturating_add(std::uint8_t a, std::uint8_t b) {
    const int s = int{a} + int{b};
    return static_cast<std::uint8_t>(s > 255 ? 255 : s);
}

constexpr Color saturating_add(Color a, Color b) {
    return {saturating_add(a.r, b.r), saturating_add(a.g, b.g), saturating_add(a.b, b.b)};
}

// Rule 4: one channel of the final colour from illumination i and scene value s:
// v = (i / 255f) * s / 255f, left to right in float, clamped to [0, 1], then
// truncated from 255 * v.
inline std::uint8_t shade_channel(std::uint8_t illumination, std::uint8_t scene) {
    float v = static_cast<float>(illumination) / 255.0f;
    v = v * static_cast<float>(scene);
    v = v / 255.0f;
    v = std::clamp(v, 0.0f, 1.0f);
    return static_cast<std::uint8_t>(255.0f * v);
}

inline Color shade(Color illumination, Color scene) {
    return {shade_channel(illumination.r, scene.r), shade_channel(illumination.g, scene.g),
            shade_channel(illumination.b, scene.b)};
}

}  // namespace raycaster
