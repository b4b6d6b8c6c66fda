// Lights: where they are, what colour, how strong; validation against a scene and
// the lights JSON format.
#pragma once

#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "raycaster/color.hpp"

namespace raycaster {

class Image;

// A pixel index: x to the right, y down, (0, 0) top-left.
struct PixelLocation {
    int x = 0;
    int y = 0;

    // True when `other` lies in the 3x3 block centred on this pixel (this pixel
    // itself included): |dx| <= 1 and |dy| <= 1.
    constexpr bool adjacent_to(PixelLocation other) const {
        const int dx = other.x - x;
        const int dy = other.y - y;
        return dx >= -1 && dx <= 1 && dy >= -1 && dy <= 1;
    }

    friend constexpr bool operator==(PixelLocation, PixelLocation) = default;
};

// The largest area-light radius accepted, in pixels.
inline constexpr double kMaxLightRadius = 65536.0;

// A point light. Its contribution at distance d is colour * exp(-d^2 / strength).
struct Light {
    Color color = kWhite;
    double strength = 1.0;  // the divisor in exp(-d^2 / strength); finite and > 0
    PixelLocation position;
    double radius = 0.0;  // > 0: an area light of this radius in pixels, sampled for soft
                          // shadows by the accuracy modes (the course model ignores it)

    friend bool operator==(const Light&, const Light&) = default;
};

// Checks lights against the scene they light: 0 <= x < width, 0 <= y < height,
// strength finite and > 0. Throws std::invalid_argument naming the light's index
// (its position in `lights`), the field and the value; the message starts with
// "<source>: " when `source` is not empty (say, the lights file's name).
void validate_lights(const std::vector<Light>& lights, const Image& scene, const std::string& source = "");

// The largest lights file load_lights_file reads: 64 MiB, about a million lights.
inline constexpr std::int64_t kMaxLightsFileBytes = std::int64_t{1} << 26;

// Parses a lights document:
//   {"lights": [{"x": 8, "y": 2, "color": [255, 255, 255], "strength": 50.0}, ...]}
// Every light needs these four keys:
//   x, y      integers >= 0 (pixel indices; 3.0 is refused); the upper bound is the
//             scene's, checked by validate_lights
//   color     three integers 0-255, or a "#rrggbb" string (case-insensitive)
//   strength  a number, finite and > 0
// and may have
//   radius    a number, finite and >= 0 (default 0: a point light; see Light)
// Unknown keys are refused, at the top level and in a light, so that a typo
// ("strenght") is an error rather than a silently ignored field. A key written
// twice in one object counts once, with its last value (nlohmann::json's rule).
// An empty "lights" array is valid (it renders a black image).
// Throws std::invalid_argument with a message that starts with `source` and names
// the light's index (0-based), the field and the offending value (values longer
// than 40 characters are cut, arrays and objects are described by their size).
std::vector<Light> parse_lights_json(std::string_view text, const std::string& source);

// Reads and parses a lights file (see parse_lights_json; `path` is the source).
// Throws std::invalid_argument when the file is missing, a directory, not a regular
// file, above kMaxLightsFileBytes, or its content is wrong; std::runtime_error
// when it exists but cannot be opened or read.
std::vector<Light> load_lights_file(const std::string& path);

// Parses "#rrggbb" (case-insensitive). Throws std::invalid_argument otherwise.
Color parse_hex_color(std::string_view text);

}  // namespace raycaster
