#include "raycaster/light.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "format.hpp"

#include "input_file.hpp"
#include "raycaster/image.hpp"

namespace raycaster {

using detail::format_double;

namespace {

using json = nlohmann::json;

// Messages quote the offending value; a hostile file can hold a huge or deeply
// nested one, so quotes are short: scalars as JSON (cut at kQuoteLimit
// characters), containers by their size (dump() would recurse into them).
constexpr std::size_t kQuoteLimit = 40;

std::string quote(const json& value) {
    if (value.is_array()) return "an array of " + std::to_string(value.size()) + " element(s)";
    if (value.is_object()) return "an object with " + std::to_string(value.size()) + " key(s)";
    std::string text = value.dump();
    if (text.size() > kQuoteLimit) text = text.substr(0, kQuoteLimit) + "...";
    return text;
}

std::string quote_key(const std::string& key) {
    return "\"" + (key.size() > kQuoteLimit ? key.substr(0, kQuoteLimit) + "..." : key) + "\"";
}

// Where a message is about: "<source>: light <index>".
struct LightContext {
    const std::string& source;
    std::size_t index;

    std::string light() const { return source + ": light " + std::to_string(index); }
    std::string field(const char* name) const { return light() + ": \"" + name + "\""; }
};

// Every key a light may have, in the order messages list them. To add a field:
// name it here, then read it in parse_light (required(...) or entry.find(...)).
constexpr std::array<const char*, 5> kLightKeys = {"x", "y", "color", "strength", "radius"};

std::string known_keys() {
    std::string list;
    for (const char* key : kLightKeys) list += (list.empty() ? "" : ", ") + std::string(key);
    return list;
}

const json& required(const json& entry, const LightContext& at, const char* name) {
    const auto it = entry.find(name);
    if (it == entry.end()) throw std::invalid_argument(at.field(name) + " is missing");
    return *it;
}

// Pixel coordinates: integers (3.0 is refused: a fraction cannot name a pixel),
// from 0 to 2^30 here; the scene's own bounds are checked by
// validate_lights once the scene is known.
int parse_coordinate(const json& value, const LightContext& at, const char* name) {
    if (!value.is_number_integer()) {
        throw std::invalid_argument(at.field(name) + " must be an integer pixel index, got " + quote(value));
    }
    // Compared in the JSON's own signedness: a huge unsigned value must not wrap.
    const bool in_range = value.is_number_unsigned() ? value.get<std::uint64_t>() <= (std::uint64_t{1} << 30)
                                                     : value.get<std::int64_t>() >= 0 &&
                                                           value.get<std::int64_t>() <= (std::int64_t{1} << 30);
    if (!in_range) {
        throw std::invalid_argument(at.field(name) + " must be a pixel index >= 0, got " + quote(value));
    }
    return static_cast<int>(value.get<std::int64_t>());
}

double parse_positive_number(const json& value, const LightContext& at, const char* name) {
    if (!value.is_number()) throw std::invalid_argument(at.field(name) + " must be a number, got " + quote(value));
    const double v = value.get<double>();
    if (!(std::isfinite(v) && v > 0)) {
        throw std::invalid_argument(at.field(name) + " must be finite and > 0, got " + quote(value));
    }
    return v;
}

Color parse_color(const json& value, const LightContext& at) {
    if (value.is_string()) {
        try {
            return parse_hex_color(value.get<std::string>());
        } catch (const std::invalid_argument&) {
            throw std::invalid_argument(at.field("color") + " must be \"#rrggbb\" or [r, g, b], got " + quote(value));
        }
    }
    if (!value.is_array() || value.size() != 3) {
        throw std::invalid_argument(at.field("color") + " must be [r, g, b] or \"#rrggbb\", got " + quote(value));
    }
    std::uint8_t channel[3];
    for (std::size_t c = 0; c < 3; ++c) {
        const json& v = value[c];
        const bool ok = v.is_number_unsigned() ? v.get<std::uint64_t>() <= 255
                                               : v.is_number_integer() && v.get<std::int64_t>() >= 0 &&
                                                     v.get<std::int64_t>() <= 255;
        if (!ok) {
            throw std::invalid_argument(at.field("color") + " channel " + std::to_string(c) +
                                        " must be an integer 0-255, got " + quote(v));
        }
        channel[c] = static_cast<std::uint8_t>(v.get<int>());
    }
    return {channel[0], channel[1], channel[2]};
}

Light parse_light(const json& entry, const LightContext& at) {
    if (!entry.is_object()) throw std::invalid_argument(at.light() + " must be an object, got " + quote(entry));
    for (const auto& item : entry.items()) {
        if (std::find_if(kLightKeys.begin(), kLightKeys.end(), [&](const char* k) { return item.key() == k; }) ==
            kLightKeys.end()) {
            throw std::invalid_argument(at.light() + ": unknown key " + quote_key(item.key()) + " (expected " +
                                        known_keys() + ")");
        }
    }
    Light light;
    light.position.x = parse_coordinate(required(entry, at, "x"), at, "x");
    light.position.y = parse_coordinate(required(entry, at, "y"), at, "y");
    light.color = parse_color(required(entry, at, "color"), at);
    light.strength = parse_positive_number(required(entry, at, "strength"), at, "strength");
    // Optional: an area light's radius in pixels (issue 4), 0 <= radius <= kMaxLightRadius, default 0.
    if (const auto it = entry.find("radius"); it != entry.end()) {
        if (!it->is_number() || !(std::isfinite(it->get<double>()) && it->get<double>() >= 0 &&
                                  it->get<double>() <= kMaxLightRadius)) {
            throw std::invalid_argument(at.field("radius") + " must be a number from 0 to 65536, got " + quote(*it));
        }
        light.radius = it->get<double>();
    }
    return light;
}

}  // namespace

Color parse_hex_color(std::string_view text) {
    auto nibble = [](char c) -> int {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return -1;
    };
    bool ok = text.size() == 7 && text[0] == '#';
    int v[6] = {};
    for (std::size_t i = 0; ok && i < 6; ++i) ok = (v[i] = nibble(text[i + 1])) >= 0;
    if (!ok) {
        const std::string shown = text.size() > kQuoteLimit ? std::string(text.substr(0, kQuoteLimit)) + "..."
                                                            : std::string(text);
        throw std::invalid_argument("colour '" + shown + "' is not of the form #rrggbb");
    }
    return {static_cast<std::uint8_t>(v[0] * 16 + v[1]), static_cast<std::uint8_t>(v[2] * 16 + v[3]),
            static_cast<std::uint8_t>(v[4] * 16 + v[5])};
}

void validate_lights(const std::vector<Light>& lights, const Image& scene, const std::string& source) {
    const std::string prefix = source.empty() ? "" : source + ": ";
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        const std::string name = prefix + "light " + std::to_string(i);
        if (!(std::isfinite(l.strength) && l.strength > 0)) {
            throw std::invalid_argument(name + ": strength must be finite and > 0, got " + format_double(l.strength));
        }
        if (l.position.x < 0 || l.position.x >= scene.width()) {
            throw std::invalid_argument(name + ": x = " + std::to_string(l.position.x) +
                                        " is outside the image (0 <= x < " + std::to_string(scene.width()) + ")");
        }
        if (l.position.y < 0 || l.position.y >= scene.height()) {
            throw std::invalid_argument(name + ": y = " + std::to_string(l.position.y) +
                                        " is outside the image (0 <= y < " + std::to_string(scene.height()) + ")");
        }
    }
}

std::vector<Light> parse_lights_json(std::string_view text, const std::string& source) {
    json doc;
    try {
        doc = json::parse(text.begin(), text.end());
    } catch (const json::exception& e) {
        // parse_error for bad syntax, out_of_range for a number beyond double
        // (1e400): both mean the text is not a usable JSON document.
        throw std::invalid_argument(source + ": not valid JSON: " + e.what());
    }
    if (!doc.is_object()) {
        throw std::invalid_argument(source + ": expected an object {\"lights\": [...]}, got " + quote(doc));
    }
    for (const auto& item : doc.items()) {
        if (item.key() != "lights") {
            throw std::invalid_argument(source + ": unknown key " + quote_key(item.key()) + " (expected \"lights\")");
        }
    }
    const auto array = doc.find("lights");
    if (array == doc.end()) throw std::invalid_argument(source + ": the \"lights\" array is missing");
    if (!array->is_array()) throw std::invalid_argument(source + ": \"lights\" must be an array, got " + quote(*array));

    std::vector<Light> lights;
    lights.reserve(array->size());
    for (std::size_t i = 0; i < array->size(); ++i) lights.push_back(parse_light((*array)[i], LightContext{source, i}));
    return lights;
}

std::vector<Light> load_lights_file(const std::string& path) {
    const std::vector<std::uint8_t> bytes =
        detail::read_input_file(path, "lights file", static_cast<std::uint64_t>(kMaxLightsFileBytes));
    return parse_lights_json(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path);
}

}  // namespace raycaster
