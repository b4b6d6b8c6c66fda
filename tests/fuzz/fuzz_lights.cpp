// libFuzzer target: JSON bytes -> parse_lights_json, then validate_lights on a
// small scene.
//
// Besides "no crash, no sanitizer report", it checks what the parser promises:
// it either throws std::invalid_argument or returns lights whose fields are in
// range (x, y >= 0, strength finite and > 0, radius finite and >= 0), and
// writing those lights back as JSON and parsing again gives the same lights.
// Any other exception escapes and libFuzzer reports it as a crash.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace raycaster;
    std::vector<Light> lights;
    try {
        lights = parse_lights_json(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json");
    } catch (const std::invalid_argument&) {
        return 0;
    }
    nlohmann::json doc = {{"lights", nlohmann::json::array()}};
    for (const Light& l : lights) {
        if (l.position.x < 0 || l.position.y < 0 || !(std::isfinite(l.strength) && l.strength > 0) ||
            !(std::isfinite(l.radius) && l.radius >= 0)) {
            std::abort();
        }
        doc["lights"].push_back({{"x", l.position.x},
                                 {"y", l.position.y},
                                 {"color", {l.color.r, l.color.g, l.color.b}},
                                 {"strength", l.strength},
                                 {"radius", l.radius}});
    }
    if (parse_lights_json(doc.dump(), "again.json") != lights) std::abort();
    try {
        validate_lights(lights, Image(16, 9), "fuzz.json");
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
