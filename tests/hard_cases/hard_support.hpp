// Helpers for the hard cases: random scenes from fixed seeds, a loop scale that
// shrinks under sanitizers (CI runs this label under ASan and TSan too), and light
// construction.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <vector>

#include "apps/rng.hpp"
#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer) || \
    __has_feature(undefined_behavior_sanitizer)
#define RAYCASTER_HARD_SANITIZED 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define RAYCASTER_HARD_SANITIZED 1
#endif

namespace raycaster::hard {

// Iteration counts are multiplied by this: 1 in plain builds, 1/8 under a sanitizer.
#ifdef RAYCASTER_HARD_SANITIZED
inline constexpr int kDivisor = 8;
#else
inline constexpr int kDivisor = 1;
#endif
inline constexpr int scaled(int n) { return n / kDivisor > 0 ? n / kDivisor : 1; }

// The seed of a randomized test: `fixed` unless $RAYCASTER_HARD_SEED is set, which
// lets anyone run the same checks on scenes nobody has seen (the failure message
// names the seed).
inline std::uint64_t seed_or(std::uint64_t fixed) {
    const char* env = std::getenv("RAYCASTER_HARD_SEED");
    return env && *env ? std::strtoull(env, nullptr, 10) : fixed;
}

// The project's one seeded random source (src/apps/rng.hpp): the same seed gives
// the same scenes with any standard library.
using Rng = apps::Rng;

// A w x h scene: each pixel solid with the given percent, otherwise a colour that
// depends on the position (so a flip or transpose shows).
inline Image random_scene(Rng& rng, int w, int h, int solid_percent) {
    Image img(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            img.at(x, y) = rng.chance(solid_percent) ? kBlack
                                                     : Color{static_cast<std::uint8_t>(120 + (x * 37) % 136),
                                                             static_cast<std::uint8_t>(120 + (y * 53) % 136), 200};
        }
    }
    return img;
}

inline Light light_at(int x, int y, Color c, double strength, double radius = 0) {
    Light l;
    l.position = {x, y};
    l.color = c;
    l.strength = strength;
    l.radius = radius;
    return l;
}

inline Color palette(int i) {
    static const Color colours[] = {{255, 40, 40}, {40, 255, 60}, {60, 80, 255}, {250, 250, 90}, {200, 90, 255}};
    return colours[i % 5];
}

inline std::vector<Light> random_lights(Rng& rng, const Image& scene, int count) {
    std::vector<Light> lights;
    for (int i = 0; i < count; ++i) {
        lights.push_back(light_at(rng.between(0, scene.width() - 1), rng.between(0, scene.height() - 1), palette(i),
                                  static_cast<double>(rng.between(5, 400))));
    }
    return lights;
}

// The scene and lights mirrored left-right, or transposed.
inline Image mirrored(const Image& s) {
    Image m(s.width(), s.height());
    for (int y = 0; y < s.height(); ++y) {
        for (int x = 0; x < s.width(); ++x) m.at(s.width() - 1 - x, y) = s.at(x, y);
    }
    return m;
}
inline Image transposed(const Image& s) {
    Image t(s.height(), s.width());
    for (int y = 0; y < s.height(); ++y) {
        for (int x = 0; x < s.width(); ++x) t.at(y, x) = s.at(x, y);
    }
    return t;
}
inline std::vector<Light> mirrored(std::vector<Light> lights, int width) {
    for (Light& l : lights) l.position.x = width - 1 - l.position.x;
    return lights;
}
inline std::vector<Light> transposed(std::vector<Light> lights) {
    for (Light& l : lights) std::swap(l.position.x, l.position.y);
    return lights;
}

}  // namespace raycaster::hard
