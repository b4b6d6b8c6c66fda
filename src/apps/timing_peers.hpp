// Renderers the harness measures beside the library's engines, so that a ratio
// comes from one run on one machine.
#pragma once

#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

namespace raycaster::apps {

// True when the harness was built with libtcod (pkg-config found libtcod).
bool libtcod_peer_built();

// Renders `scene` lit by `lights` with libtcod's recursive shadowcasting
// (FOV_SHADOW) deciding visibility, one FOV per light on a map cut to the light's
// reach (the pixels where some channel of its contribution is still >= 1), and
// the course's colour arithmetic (contribution, saturating_add, shade from
// color.hpp) for everything else. Obstacles render black. The result differs
// from the course's exact image wherever libtcod's shadow edges do.
// Preconditions: the scene is not empty and every light lies in it with a
// finite, positive strength (throws std::invalid_argument otherwise, like
// render()). Throws std::logic_error when libtcod was not built in
// (libtcod_peer_built() is false), std::runtime_error when libtcod fails.
Image render_libtcod(const Image& scene, const std::vector<Light>& lights);

// The fraction of pixels at which a and b differ. Throws std::invalid_argument
// when their sizes differ.
double differing_fraction(const Image& a, const Image& b);

}  // namespace raycaster::apps
