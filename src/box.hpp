// Pixel rectangles and the integer square root that cuts them to a light's reach.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace raycaster::detail {

// floor(sqrt(v)) for 0 <= v < 2^62, exactly (the double estimate corrected by integers).
inline std::int64_t integer_sqrt(std::int64_t v) {
    auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(v)));
    while (r > 0 && r * r > v) --r;
    while ((r + 1) * (r + 1) <= v) ++r;
    return r;
}

// An inclusive-exclusive pixel rectangle [x0, x1) x [y0, y1).
struct Box {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

    constexpr bool empty() const { return x0 >= x1 || y0 >= y1; }
    constexpr std::int64_t area() const {
        return empty() ? 0 : std::int64_t{x1 - x0} * std::int64_t{y1 - y0};
    }
    constexpr Box intersect(Box o) const {
        return {std::max(x0, o.x0), std::max(y0, o.y0), std::min(x1, o.x1), std::min(y1, o.y1)};
    }
    // The smallest box holding both; an empty box is ignored.
    constexpr Box unite(Box o) const {
        if (empty()) return o;
        if (o.empty()) return *this;
        return {std::min(x0, o.x0), std::min(y0, o.y0), std::max(x1, o.x1), std::max(y1, o.y1)};
    }
};

}  // namespace raycaster::detail
