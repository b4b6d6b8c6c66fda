// The scene the CLI renders when it is given none: drawn in code, so the binary
// works from any folder.
#pragma once

#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

namespace raycaster::apps {

// A 320 x 200 floor plan: two rooms joined by a doorway, pillars, and a
// diagonal wall, on a softly chequered floor.
Image default_scene();
// Four coloured lights placed in it.
std::vector<Light> default_lights();

}  // namespace raycaster::apps
