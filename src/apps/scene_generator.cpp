#include "apps/scene_generator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "apps/rng.hpp"
#include "raycaster/color.hpp"

namespace raycaster::apps {

namespace {

constexpr Color kFloorLight{226, 220, 206};
constexpr Color kFloorDark{204, 198, 184};
constexpr Color kSolid{0, 0, 0};

void check_size(int width, int height) {
    if (width < 1 || height < 1) {
        throw std::invalid_argument("scene size " + std::to_string(width) + "x" + std::to_string(height) +
                                    ": width and height must be at least 1");
    }
}

}  // namespace

Image generate_scene(const SceneSpec& spec, const std::vector<PixelLocation>& protected_pixels) {
    check_size(spec.width, spec.height);
    if (!(spec.density >= 0.0 && spec.density < 1.0)) {
        throw std::invalid_argument("scene density " + std::to_string(spec.density) + " is outside [0, 1)");
    }
    const int w = spec.width;
    const int h = spec.height;
    Image scene(w, h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) scene.at(x, y) = ((x / 16) + (y / 16)) % 2 == 0 ? kFloorLight : kFloorDark;
    }

    // Pixels no blob may cover: each protected pixel's 3x3 block.
    std::vector<std::uint8_t> keep(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0);
    for (const PixelLocation p : protected_pixels) {
        for (int y = p.y - 1; y <= p.y + 1; ++y) {
            for (int x = p.x - 1; x <= p.x + 1; ++x) {
                if (scene.contains(x, y)) keep[static_cast<std::size_t>(y) * w + x] = 1;
            }
        }
    }

    const auto total = static_cast<std::int64_t>(w) * h;
    const auto target = static_cast<std::int64_t>(std::ceil(spec.density * static_cast<double>(total)));
    const int max_radius = std::max(1, std::min(w, h) / 24);
    const double mean_area = 3.14159 * (max_radius + 1) * (2 * max_radius + 1) / 6.0;  // pi * E[r^2]
    const auto patience = static_cast<std::int64_t>(64.0 * static_cast<double>(total) / mean_area) + 1000;

    Rng rng(spec.seed);
    std::int64_t solid = 0;
    std::int64_t fruitless = 0;  // tries in a row that added nothing
    while (solid < target) {
        const int cx = rng.between(0, w - 1);
        const int cy = rng.between(0, h - 1);
        const int r = rng.between(1, max_radius);
        const int x0 = std::max(0, cx - r), x1 = std::min(w - 1, cx + r);
        const int y0 = std::max(0, cy - r), y1 = std::min(h - 1, cy + r);
        const auto inside = [&](int x, int y) { return (x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r; };
        bool allowed = true;
        for (int y = y0; y <= y1 && allowed; ++y) {
            for (int x = x0; x <= x1; ++x) {
                if (inside(x, y) && keep[static_cast<std::size_t>(y) * w + x]) {
                    allowed = false;
                    break;
                }
            }
        }
        std::int64_t added = 0;
        if (allowed) {
            for (int y = y0; y <= y1; ++y) {
                for (int x = x0; x <= x1; ++x) {
                    if (inside(x, y) && !is_obstacle(scene.at(x, y))) {
                        scene.at(x, y) = kSolid;
                        ++added;
                    }
                }
            }
        }
        solid += added;
        fruitless = added > 0 ? 0 : fruitless + 1;
        if (fruitless > patience) {
            throw std::runtime_error("scene " + std::to_string(w) + "x" + std::to_string(h) + " seed " +
                                     std::to_string(spec.seed) + ": density " + std::to_string(spec.density) +
                                     " cannot be reached around the lights (stopped at " +
                                     std::to_string(static_cast<double>(solid) / static_cast<double>(total)) + ")");
        }
    }
    return scene;
}

double obstacle_fraction(const Image& scene) {
    if (scene.empty()) return 0.0;
    const auto solid = std::count_if(scene.pixels().begin(), scene.pixels().end(), is_obstacle);
    return static_cast<double>(solid) / static_cast<double>(scene.pixels().size());
}

std::vector<PixelLocation> assignment_positions(int width, int height, int count) {
    check_size(width, height);
    if (count < 0) throw std::invalid_argument("light count " + std::to_string(count) + " is negative");
    std::vector<PixelLocation> at;
    const int rows = count / 2;
    for (int i = 0; i < rows; ++i) {
        const int y = static_cast<int>((static_cast<std::int64_t>(i) + 1) * height / (rows + 1));
        at.push_back({width / 4, y});
        at.push_back({3 * width / 4, y});
    }
    if (count % 2 == 1) at.push_back({width / 2, height / 2});
    return at;
}

std::vector<PixelLocation> cluster_positions(int width, int height, int count) {
    check_size(width, height);
    if (count < 0) throw std::invalid_argument("light count " + std::to_string(count) + " is negative");
    std::vector<PixelLocation> at;
    for (int i = 0; i < count; ++i) {
        const int x = std::min(width - 1, width / 8 + 3 * (i % 4));
        const int y = std::min(height - 1, height / 2 + 3 * (i / 4));
        at.push_back({x, y});
    }
    return at;
}

namespace {

std::vector<Light> lights_at(const std::vector<PixelLocation>& at, double strength) {
    if (!(std::isfinite(strength) && strength > 0.0)) {
        throw std::invalid_argument("light strength " + std::to_string(strength) + " must be finite and > 0");
    }
    // Warm and cool colours alternating, so that the sum saturates only where
    // several lights overlap.
    static constexpr Color kPalette[8] = {{255, 255, 50},  {230, 50, 220}, {60, 200, 255}, {255, 140, 40},
                                          {120, 255, 120}, {200, 190, 255}, {255, 90, 90},  {90, 110, 255}};
    std::vector<Light> lights;
    for (std::size_t i = 0; i < at.size(); ++i) {
        Light light;
        light.color = kPalette[i % 8];
        light.strength = strength;
        light.position = at[i];
        lights.push_back(light);
    }
    return lights;
}

}  // namespace

std::vector<Light> assignment_lights(int width, int height, int count, double strength) {
    return lights_at(assignment_positions(width, height, count), strength);
}

std::vector<Light> cluster_lights(int width, int height, int count, double strength) {
    return lights_at(cluster_positions(width, height, count), strength);
}

}  // namespace raycaster::apps
