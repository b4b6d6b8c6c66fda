#include "apps/timing_peers.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "raycaster/color.hpp"

#ifdef RAYCASTER_HAVE_LIBTCOD
#include <libtcod/fov.h>
#endif

namespace raycaster::apps {

double differing_fraction(const Image& a, const Image& b) {
    if (a.width() != b.width() || a.height() != b.height()) {
        throw std::invalid_argument("cannot compare a " + std::to_string(a.width()) + "x" +
                                    std::to_string(a.height()) + " image with a " + std::to_string(b.width()) +
                                    "x" + std::to_string(b.height()) + " one");
    }
    if (a.empty()) return 0.0;
    std::size_t differ = 0;
    for (std::size_t i = 0; i < a.pixels().size(); ++i) differ += a.pixels()[i] == b.pixels()[i] ? 0 : 1;
    return static_cast<double>(differ) / static_cast<double>(a.pixels().size());
}

#ifdef RAYCASTER_HAVE_LIBTCOD

bool libtcod_peer_built() { return true; }

namespace {

// The largest d^2 at which some channel of the light's contribution is >= 1, or
// -1 when there is none. The contribution does not grow with d^2, so a
// bisection between a visible and an invisible d^2 finds the edge.
std::int64_t reach_d2(const Light& light, std::int64_t far_d2) {
    const std::uint8_t brightest = std::max({light.color.r, light.color.g, light.color.b});
    const auto visible = [&](std::int64_t d2) { return scale_channel(brightest, falloff(d2, light.strength)) >= 1; };
    if (!visible(0)) return -1;
    if (visible(far_d2)) return far_d2;
    std::int64_t lo = 0, hi = far_d2;
    while (hi - lo > 1) {
        const std::int64_t mid = lo + (hi - lo) / 2;
        (visible(mid) ? lo : hi) = mid;
    }
    return lo;
}

struct MapDeleter {
    void operator()(TCOD_Map* map) const { TCOD_map_delete(map); }
};

}  // namespace

Image render_libtcod(const Image& scene, const std::vector<Light>& lights) {
    if (scene.empty()) throw std::invalid_argument("libtcod peer: the scene is empty");
    validate_lights(lights, scene);
    const int w = scene.width();
    const int h = scene.height();
    std::vector<std::uint8_t> solid(scene.pixels().size());
    for (std::size_t i = 0; i < solid.size(); ++i) solid[i] = is_obstacle(scene.pixels()[i]) ? 1 : 0;
    std::vector<Color> light_sum(scene.pixels().size(), kBlack);

    for (const Light& light : lights) {
        const PixelLocation at = light.position;
        const std::int64_t fx = std::max(at.x, w - 1 - at.x);
        const std::int64_t fy = std::max(at.y, h - 1 - at.y);
        const std::int64_t max_d2 = reach_d2(light, fx * fx + fy * fy);
        if (max_d2 < 0) continue;
        auto r = static_cast<int>(std::sqrt(static_cast<double>(max_d2)));
        while (std::int64_t{r} * r > max_d2) --r;
        while (std::int64_t{r + 1} * (r + 1) <= max_d2) ++r;
        const int x0 = std::max(0, at.x - r), x1 = std::min(w, at.x + r + 1);
        const int y0 = std::max(0, at.y - r), y1 = std::min(h, at.y + r + 1);
        const int bw = x1 - x0, bh = y1 - y0;
        const std::unique_ptr<TCOD_Map, MapDeleter> map(TCOD_map_new(bw, bh));
        if (!map) throw std::runtime_error("libtcod peer: TCOD_map_new(" + std::to_string(bw) + ", " +
                                           std::to_string(bh) + ") failed");
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                const bool open = solid[static_cast<std::size_t>(y) * w + x] == 0;
                TCOD_map_set_properties(map.get(), x - x0, y - y0, open, open);
            }
        }
        // Radius r + 1 leaves the exact cut to the d^2 test below; walls are lit so
        // that libtcod's own rule does not differ at the map edge (they render black).
        if (TCOD_map_compute_fov(map.get(), at.x - x0, at.y - y0, r + 1, true, FOV_SHADOW) != TCOD_E_OK) {
            throw std::runtime_error("libtcod peer: TCOD_map_compute_fov from (" + std::to_string(at.x) + ", " +
                                     std::to_string(at.y) + ") failed");
        }
        for (int y = y0; y < y1; ++y) {
            const std::int64_t dy = y - at.y;
            for (int x = x0; x < x1; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                const std::int64_t dx = x - at.x;
                const std::int64_t d2 = dx * dx + dy * dy;
                if (solid[i] || d2 > max_d2 || !TCOD_map_is_in_fov(map.get(), x - x0, y - y0)) continue;
                light_sum[i] = saturating_add(light_sum[i], contribution(light.color, falloff(d2, light.strength)));
            }
        }
    }

    Image out(w, h);
    for (std::size_t i = 0; i < light_sum.size(); ++i) {
        out.pixels()[i] = solid[i] ? kBlack : shade(light_sum[i], scene.pixels()[i]);
    }
    return out;
}

#else

bool libtcod_peer_built() { return false; }

Image render_libtcod(const Image&, const std::vector<Light>&) {
    throw std::logic_error("the libtcod peer is not built: install libtcod-dev and re-run cmake");
}

#endif

}  // namespace raycaster::apps
