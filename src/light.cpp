#include "raycaster/light.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <nlohmann/json.hpp>

#include "raycaster/image.hpp"

namespace raycaster {
namespace {

using json = nlohmann::json;

std::string where(const std::string& source, std::size_t index, const char* field) {
    return source + ": light " + std::to_string(index) + ": \"" + field + "\"";
}

std::string format_double(double v) {
    std::ostringstream out;
    out.precision(17);
    out << v;
    return out.str();
}

int parse_coordinate(const json& value, const std::string& source, std::size_t index, const char* field) {
    if (!value.is_number_integer()) {
        throw std::invalid_argument(where(source, index, field) + " must be an integer, got " + value.dump());
    }
    const auto v = value.get<std::int64_t>();
    if (v < 0 || v > std::int64_t{1} << 30) {
        throw std::invalid_argument(where(source, index, field) + " is out of range: " + value.dump());
    }
    return static_cast<int>(v);
}

Color parse_color(const json& value, const std::string& source, std::size_t index) {
    if (value.is_string()) {
        try {
            return parse_hex_color(value.get<std::string>());
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(where(source, index, "color") + ": " + e.what());
        }
    }
    if (!value.is_array() || value.size() != 3) {
        throw std::invalid_argument(where(source, index, "color") +
                                    " must be [r, g, b] or \"#rrggbb\", got " + value.dump());
    }
    std::uint8_t channel[3];
    for (std::size_t c = 0; c < 3; ++c) {
        const json& v = value[c];
        if (!v.is_number_integer() || v.get<std::int64_t>() < 0 || v.get<std::int64_t>() > 255) {
            throw std::invalid_argument(where(source, index, "color") + " channel " + std::to_string(c) +
                                        " must be an integer 0-255, got " + v.dump());
        }
        channel[c] = static_cast<std::uint8_t>(v.get<int>());
    }
    return {channel[0], channel[1], channel[2]};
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
    if (!ok) throw std::invalid_argument("colour '" + std::string(text) + "' is not of the form #rrggbb");
    return {static_cast<std::uint8_t>(v[0] * 16 + v[1]), static_cast<std::uint8_t>(v[2] * 16 + v[3]),
            static_cast<std::uint8_t>(v[4] * 16 + v[5])};
}

void validate_lights(const std::vector<Light>& lights, const Image& scene) {
    for (std::size_t i = 0; i < lights.size(); ++i) {
        const Light& l = lights[i];
        const std::string name = "light " + std::to_string(i);
        if (!(std::isfinite(l.strength) && l.strength > 0)) {
            throw std::invalid_argument(name + ": strength must be finite and > 0, got " + format_double(l.strength));
        }
        if (l.position.x < 0 || l.position.x >= scene.width()) {
            throw std::invalid_argument(name + ": x = " + std::to_string(l.position.x) + " is outside the image (0 <= x < " +
                                        std::to_string(scene.width()) + ")");
        }
        if (l.position.y < 0 || l.position.y >= scene.height()) {
            throw std::invalid_argument(name + ": y = " + std::to_string(l.position.y) + " is outside the image (0 <= y < " +
                                        std::to_string(scene.height()) + ")");
        }
    }
}

std::vector<Light> parse_lights_json(std::string_view text, const std::string& source) {
    json doc;
    try {
        doc = json::parse(text.begin(), text.end());
    } catch (const json::parse_error& e) {
        throw std::invalid_argument(source + ": not valid JSON: " + e.what());
    }
    if (!doc.is_object() || !doc.contains("lights")) {
        throw std::invalid_argument(source + ": expected an object with a \"lights\" array");
    }
    for (const auto& item : doc.items()) {
        if (item.key() != "lights") throw std::invalid_argument(source + ": unknown key \"" + item.key() + "\"");
    }
    const json& array = doc["lights"];
    if (!array.is_array()) throw std::invalid_argument(source + ": \"lights\" must be an array, got " + array.dump());

    std::vector<Light> lights;
    lights.reserve(array.size());
    for (std::size_t i = 0; i < array.size(); ++i) {
        const json& entry = array[i];
        if (!entry.is_object()) {
            throw std::invalid_argument(source + ": light " + std::to_string(i) + " must be an object, got " +
                                        entry.dump());
        }
        for (const auto& item : entry.items()) {
            const std::string& k = item.key();
            if (k != "x" && k != "y" && k != "color" && k != "strength") {
                throw std::invalid_argument(source + ": light " + std::to_string(i) + ": unknown key \"" + k +
                                            "\" (expected x, y, color, strength)");
            }
        }
        for (const char* field : {"x", "y", "color", "strength"}) {
            if (!entry.contains(field)) throw std::invalid_argument(where(source, i, field) + " is missing");
        }
        Light light;
        light.position.x = parse_coordinate(entry["x"], source, i, "x");
        light.position.y = parse_coordinate(entry["y"], source, i, "y");
        light.color = parse_color(entry["color"], source, i);
        const json& strength = entry["strength"];
        if (!strength.is_number()) {
            throw std::invalid_argument(where(source, i, "strength") + " must be a number, got " + strength.dump());
        }
        light.strength = strength.get<double>();
        if (!(std::isfinite(light.strength) && light.strength > 0)) {
            throw std::invalid_argument(where(source, i, "strength") + " must be finite and > 0, got " +
                                        strength.dump());
        }
        lights.push_back(light);
    }
    return lights;
}

std::vector<Light> load_lights_file(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": cannot open lights file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw std::runtime_error(path + ": cannot read lights file");
    return parse_lights_json(text.str(), path);
}

}  // namespace raycaster
