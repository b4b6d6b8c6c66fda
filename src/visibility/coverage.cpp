#include "visibility/coverage.hpp"

#include <algorithm>

namespace raycaster::detail {

double area_below(std::int64_t i, std::int64_t j, std::int64_t n, std::int64_t d) {
    // The line's height above the square's bottom edge, h(u) = s u - (j - 1/2), in
    // units of 1 / (2d): N0 at the near edge u = i - 1/2, N1 = N0 + 2n at the far
    // edge. The column of the square at u is covered below the line by clamp(h, 0, 1),
    // and the area is (1 / s) times the integral of clamp(t, 0, 1) over [h(u0), h(u1)].
    if (n == 0) return j == 0 ? 0.5 : 0.0;  // the line v = 0: the square's lower half, or none of it
    const std::int64_t two_d = 2 * d;
    const std::int64_t n0 = n * (2 * i - 1) - d * (2 * j - 1);
    const std::int64_t n1 = n0 + 2 * n;
    const std::int64_t p = std::min(n1, two_d);  // where t leaves [0, 1] (or the far edge)
    const std::int64_t q = std::max(n0, std::int64_t{0});
    const std::int64_t ramp = p > q ? p * p - q * q : 0;                            // t in [0, 1]: t^2 / 2
    const std::int64_t flat = std::max<std::int64_t>(0, n1 - std::max(n0, two_d));  // t > 1: 1 each
    return static_cast<double>(ramp + 4 * d * flat) / static_cast<double>(8 * d * n);
}

}  // namespace raycaster::detail
