#include "apps/numbers.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>
#include <system_error>

namespace raycaster::apps {

std::optional<std::uint64_t> parse_decimal(std::string_view text, std::uint64_t max, Above above) {
    if (!text.empty() && text.front() == '+') text.remove_prefix(1);
    if (text.empty()) return std::nullopt;
    std::uint64_t value = 0;
    bool over = false;
    for (const char c : text) {
        if (c < '0' || c > '9') return std::nullopt;
        const auto digit = static_cast<std::uint64_t>(c - '0');
        if (value > (std::numeric_limits<std::uint64_t>::max() - digit) / 10) {
            over = true;  // keep reading: a later non-digit still makes it no number at all
        } else {
            value = value * 10 + digit;
        }
    }
    if (over || value > max) {
        if (above == Above::cap) return max;
        return std::nullopt;
    }
    return value;
}

std::optional<double> parse_real(std::string_view text) {
    if (!text.empty() && text.front() == '+') {
        text.remove_prefix(1);
        if (!text.empty() && text.front() == '-') return std::nullopt;  // "+-1"
    }
    double value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (ec != std::errc{} || ptr != end) return std::nullopt;
    return value;
}

CLI::Validator integer_in(std::uint64_t min, std::uint64_t max) {
    const std::string range = "[" + std::to_string(min) + ", " + std::to_string(max) + "]";
    return CLI::Validator(
        [min, max, range](std::string& item) -> std::string {
            const std::optional<std::uint64_t> v = parse_decimal(item, max);
            if (!v || *v < min) return "'" + item + "' is not an integer in " + range;
            item = std::to_string(*v);
            return "";
        },
        "in " + range, "integer_in");
}

CLI::Validator finite_real(std::string range, bool (*in_range)(double)) {
    return CLI::Validator(
        [range, in_range](std::string& item) -> std::string {
            const std::optional<double> v = parse_real(item);
            if (!v || !std::isfinite(*v) || !in_range(*v)) return "'" + item + "' is not a finite number " + range;
            char canonical[32];
            std::snprintf(canonical, sizeof canonical, "%.17g", *v);  // exact round trip, C locale
            item = canonical;
            return "";
        },
        range, "finite_real");
}

}  // namespace raycaster::apps
