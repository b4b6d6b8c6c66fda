// The numbers both command lines take (counts, thread counts, strengths), parsed
// by one pair of functions; and the CLI11 validators the timing harness declares
// its options with, built on them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

namespace raycaster::apps {

// What parse_decimal does with a value above its maximum.
enum class Above {
    refuse,  // nothing: the text is out of range
    cap,     // the maximum: "at most this many" reads "as many as can be used"
};

// A whole-string decimal integer: an optional '+' and one or more digits 0-9,
// nothing else (no '-', no spaces, no base prefix: "010" is ten). Returns nothing
// for any other text, and for values above `max` unless `above` is Above::cap
// (digits beyond what 64 bits hold included).
std::optional<std::uint64_t> parse_decimal(std::string_view text, std::uint64_t max, Above above = Above::refuse);

// A whole-string real number in the C locale (an optional '+', then what
// std::from_chars reads: "0.5", "1e5", "inf", "nan"), or nothing; a number beyond
// a double's range gives nothing. Callers decide whether inf and nan are allowed.
std::optional<double> parse_real(std::string_view text);

// CLI11 validators. Each checks one item (of a delimited list: after CLI11 has
// split it) with the parsers above and rewrites it in a canonical form, so that
// CLI11's own conversion into the option's type cannot read it differently
// ("010" stays ten, never octal eight). Failures read "'<item>' is not ...",
// which CLI11 prefixes with the option's name.

// An integer in [min, max].
CLI::Validator integer_in(std::uint64_t min, std::uint64_t max);

// A finite real number for which `in_range` holds; `range` names it ("in [0, 1)").
CLI::Validator finite_real(std::string range, bool (*in_range)(double));

// One of the given names, rewritten into its enumerator's value; nothing else (no
// numbers, unlike CLI::CheckedTransformer).
template <class Enum>
CLI::Validator one_of(const std::vector<std::pair<std::string, Enum>>& names) {
    std::string list;
    for (std::size_t i = 0; i < names.size(); ++i) list += (i ? "," : "") + names[i].first;
    return CLI::Validator(
        [names, list](std::string& item) -> std::string {
            for (const auto& [name, value] : names) {
                if (item == name) {
                    item = std::to_string(static_cast<long long>(value));
                    return "";
                }
            }
            return "'" + item + "' is not one of " + list;
        },
        "{" + list + "}", "one_of");
}

}  // namespace raycaster::apps
