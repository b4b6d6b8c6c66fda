// Splitting n items into contiguous, balanced parts: pure arithmetic, tested
// without threads.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace raycaster::detail {

// A half-open range [begin, end) of item indices.
struct Range {
    std::size_t begin = 0;
    std::size_t end = 0;  // one past the last item

    constexpr std::size_t size() const { return end - begin; }
    constexpr bool empty() const { return begin == end; }
    friend constexpr bool operator==(Range, Range) = default;
};

// Part `index` of `count` items cut into `parts` contiguous ranges, in order. The
// sizes differ by at most one: the first count % parts ranges hold one extra item.
// With more parts than items the trailing parts are empty. Throws
// std::invalid_argument when parts is 0 or index >= parts.
constexpr Range split(std::size_t count, std::size_t parts, std::size_t index) {
    if (parts == 0) throw std::invalid_argument("split: parts must be at least 1");
    if (index >= parts) throw std::invalid_argument("split: part index out of range");
    const std::size_t base = count / parts;
    const std::size_t extra = count % parts;
    const std::size_t begin = index * base + (index < extra ? index : extra);
    const std::size_t size = base + (index < extra ? 1 : 0);
    return {begin, begin + size};
}

// Items [begin, end) for a message, inclusive and 0-based: "lights 4-7", "light 4"
// for one, "no lights" for none.
inline std::string index_range(const char* one, const char* many, std::size_t begin, std::size_t end) {
    if (begin >= end) return std::string("no ") + many;
    if (end - begin == 1) return std::string(one) + " " + std::to_string(begin);
    return std::string(many) + " " + std::to_string(begin) + "-" + std::to_string(end - 1);
}

}  // namespace raycaster::detail
