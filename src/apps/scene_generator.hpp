// Scenes and light layouts for the timing study, generated from a seed so that
// every run of the study measures the same pixels.
//
// The generator. A scene starts as an open floor (two light tones in 16-pixel
// tiles, so that shading is not a constant). Obstacles are then drawn as filled
// discs ("blobs"), one after another, until the fraction of solid pixels reaches
// the requested density:
//   - each blob's centre is uniform over the image, its radius uniform in
//     [1, max(1, min(w, h) / 24)];
//   - a blob that would cover a protected pixel (a light and its 3x3 block) is
//     not drawn, so lights always stand on open floor;
//   - the last blob may overshoot the target by at most its own area; the
//     fraction reached is reported by obstacle_fraction();
//   - after 64 * w * h / (mean blob area) + 1000 rejected or useless tries the
//     generator gives up below the target (only near density 1) and throws.
// Random numbers come from apps::Rng (rng.hpp): the same seed gives the same scene
// with any compiler.
#pragma once

#include <cstdint>
#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

namespace raycaster::apps {

// What to generate. width, height >= 1; 0 <= density < 1.
struct SceneSpec {
    int width = 256;
    int height = 256;
    double density = 0.1;    // target fraction of obstacle pixels
    std::uint64_t seed = 1;  // same seed, same scene
};

// Generates the scene described above, keeping every pixel of `protected_pixels`
// and its 3x3 block open. Throws std::invalid_argument when a dimension is < 1 or
// the density is outside [0, 1) (naming the field and value), and
// std::runtime_error when the density cannot be reached around the protected
// pixels.
Image generate_scene(const SceneSpec& spec, const std::vector<PixelLocation>& protected_pixels);

// Fraction of the scene's pixels that are obstacles (r + g + b < 10); 0 for an
// empty image.
double obstacle_fraction(const Image& scene);

// The assignment's layout of `count` lights in a width x height scene: pairs in
// two columns at x = width / 4 and x = 3 * width / 4, on count / 2 rows spread
// evenly (row i of n at y = (i + 1) * height / (n + 1)), and, when count is odd,
// one more light in the middle (width / 2, height / 2). Integer division
// throughout. Colours cycle through a fixed palette of eight so that no two
// neighbouring lights share one; every light has the given strength.
// Throws std::invalid_argument when count < 0, a dimension is < 1 or the strength
// is not finite and positive.
std::vector<Light> assignment_lights(int width, int height, int count, double strength);

// The positions alone (same layout), for protecting them in generate_scene.
std::vector<PixelLocation> assignment_positions(int width, int height, int count);

// A clustered layout, for measuring load balance: `count` lights on a grid of
// four columns with a 3-pixel pitch, rows 3 pixels apart, the grid's top-left
// light at (width / 8, height / 2) (so all lights sit in the left quarter of any
// scene at least 64 pixels wide), clamped into the image. Same palette and
// strength as assignment_lights; same exceptions.
std::vector<PixelLocation> cluster_positions(int width, int height, int count);
std::vector<Light> cluster_lights(int width, int height, int count, double strength);

}  // namespace raycaster::apps
