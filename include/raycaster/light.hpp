// Lights: where they are, what colour, how strong; validation against a scene and
// the lights JSON format.
#pragma once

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

// A point light. Its contribution at distance d is colour * exp(-d^2 / strength).
struct Light {
    Color color = kWhite;
    double strength = 1.0;  // the divisor in exp(-d^2 / strength); finite and > 0
    PixelLocation position;
    double radius = 0.0;  // > 0: an area light of this radius in pixels, sampled for soft
                          // shadows by the accuracy modes (the course model ignores it)

    friend bool operator==(const Light&, const Light&) = default;
};

// Throws std::invalid_argument naming the light's index, field and value when a
// light lies outside `scene` or its strength is not finite and positive.
void validate_lights(const std::vector<Light>& lights, const Image& scene);

// Parses a lights document:
//   {"lights": [{"x": 8, "y": 2, "color": [255, 255, 255], "strength": 50.0}, ...]}
// `color` is three integers 0-255 or a "#rrggbb" string. x and y are integers,
// strength is a finite number > 0. Unknown keys are refused, so that a typo
// ("strenght") is an error rather than a silently ignored field.
// Throws std::invalid_argument with a message that starts with `source` and names
// the light's index, the field and the offending value.
std::vector<Light> parse_lights_json(std::string_view text, const std::string& source);

// Reads and parses a lights file. Throws std::runtime_error when it cannot be
// read, std::invalid_argument when its content is wrong.
std::vector<Light> load_lights_file(const std::string& path);

// Parses "#rrggbb" (case-insensitive). Throws std::invalid_argument otherwise.
Color parse_hex_color(std::string_view text);

}  // namespace raycaster
