// Precise shading's rounding (modes.hpp's round_non_negative) against the C
// library's llround, the function it stands in for, and against values whose
// rounding is known by hand: integers, halves, and the doubles just either side
// of a half.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>

#include "modes.hpp"

namespace raycaster::detail {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

TEST(PreciseRound, IntegersHalvesAndTheirNeighbours) {
    // Every n up to 2^17, then n spread up to 2^40 (the largest precise shading
    // rounds is 255 * 2^32).
    for (std::uint64_t n = 0; n < (std::uint64_t{1} << 40); n = n < (1u << 17) ? n + 1 : n * 3 + 7) {
        const double half = static_cast<double>(n) + 0.5;
        EXPECT_EQ(round_non_negative(static_cast<double>(n)), n);
        EXPECT_EQ(round_non_negative(half), n + 1) << n;  // halves go up
        EXPECT_EQ(round_non_negative(std::nextafter(half, 0.0)), n) << n;
        EXPECT_EQ(round_non_negative(std::nextafter(half, kInfinity)), n + 1) << n;
    }
    // The largest double below 1/2: adding 1/2 to it would round up to 1.
    EXPECT_EQ(round_non_negative(0.49999999999999994), 0u);
}

TEST(PreciseRound, MatchesLlroundOnRandomValues) {
    std::mt19937_64 rng(4242);
    std::uniform_real_distribution<double> small(0.0, 1024.0), large(0.0, 255.0 * 4294967296.0);
    for (int k = 0; k < 200000; ++k) {
        const double x = (k & 1) ? small(rng) : large(rng);
        ASSERT_EQ(round_non_negative(x), static_cast<std::uint64_t>(std::llround(x))) << x;
    }
}

}  // namespace
}  // namespace raycaster::detail
