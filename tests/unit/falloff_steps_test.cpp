// FalloffSteps against rule 2 itself (contribution(color, falloff(d2, strength))),
// at every d^2 for the course's strengths and at the d^2 where levels change for
// thousands of random lights.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "falloff_steps.hpp"
#include "kernel.hpp"
#include "raycaster/color.hpp"

namespace raycaster::detail {
namespace {

Color rule(Color color, double strength, std::int64_t d2) { return contribution(color, falloff(d2, strength)); }

// The last d^2 at which the brightest channel still gives 1, by bisection on the
// rule (the contribution is 0 in every channel beyond it).
std::int64_t last_lit(Color color, double strength, std::int64_t cap) {
    const std::uint8_t brightest = std::max({color.r, color.g, color.b});
    if (brightest == 0) return -1;
    const auto lit = [&](std::int64_t d2) { return scale_channel(brightest, falloff(d2, strength)) >= 1; };
    if (lit(cap)) return cap;
    std::int64_t lo = 0, hi = cap;
    while (hi - lo > 1) {
        const std::int64_t mid = lo + (hi - lo) / 2;
        (lit(mid) ? lo : hi) = mid;
    }
    return lo;
}

TEST(FalloffSteps, MatchTheRuleAtEveryDistanceForTheCourseStrengths) {
    for (const double strength : {1e5, 42.0, 1.0, 0.3, 2500.0}) {
        for (const Color color : {kWhite, Color{255, 0, 0}, Color{190, 227, 130}, Color{1, 1, 1}, Color{0, 7, 200}}) {
            const std::int64_t max_d2 = last_lit(color, strength, std::int64_t{1} << 40);
            ASSERT_GE(max_d2, 0);
            const FalloffSteps steps(color, strength, max_d2);
            for (std::int64_t d2 = 0; d2 <= max_d2 + 50; ++d2) {
                const Color want = rule(color, strength, d2);
                const Color got = steps.at(d2);
                ASSERT_EQ(got, want) << "strength " << strength << " d2 " << d2;
            }
            EXPECT_EQ(rule(color, strength, max_d2 + 1), kBlack);
        }
    }
}

TEST(FalloffSteps, StepCountIsTheDistinctLevels) {
    // A white light drops through 255 levels to black: 255 steps and the black one.
    EXPECT_EQ(FalloffSteps(kWhite, 1e5, last_lit(kWhite, 1e5, std::int64_t{1} << 40)).size(), 256u);
    EXPECT_EQ(FalloffSteps::levels(kWhite), 255);
    EXPECT_EQ(FalloffSteps::levels(Color{10, 20, 10}), 30);
    EXPECT_EQ(FalloffSteps::levels(kBlack), 0);
    // Nothing lit: only the black step.
    const FalloffSteps none(kBlack, 1e5, -1);
    EXPECT_EQ(none.size(), 1u);
    EXPECT_EQ(none.at(0), kBlack);
}

// Steps built only out to a bound (the farthest pixel a light reaches) search only
// the levels a channel drops below by then. By hand, at strength 1e5 and d^2 = 1000:
// exp(-0.01) = 0.99005, and 255 * 0.99005 = 252.46, 128 * 0.99005 = 126.73, so white
// keeps 252 of its 255 levels (3 searched) and (255, 128, 0) drops 3 + 2.
TEST(FalloffSteps, ABoundSearchesOnlyTheLevelsDroppedByThen) {
    EXPECT_EQ(FalloffSteps::levels(kWhite, 1e5, 1000), 3);
    EXPECT_EQ(FalloffSteps::levels(Color{.r = 255, .g = 128, .b = 0}, 1e5, 1000), 5);
    EXPECT_EQ(FalloffSteps::levels(kWhite, 1e5, 0), 0);
    EXPECT_EQ(FalloffSteps::levels(kWhite, 1e5, -1), 0);
    // At the last lit d^2 white still gives 1; one further every level has dropped.
    const std::int64_t last = last_lit(kWhite, 1e5, std::int64_t{1} << 40);
    EXPECT_EQ(FalloffSteps::levels(kWhite, 1e5, last), 254);
    EXPECT_EQ(FalloffSteps::levels(kWhite, 1e5, last + 1), 255);
    // White's steps to 1000: 255 (d^2 0 to 251), 254, 253, 252 (to 1000), black beyond.
    EXPECT_EQ(FalloffSteps(kWhite, 1e5, 1000).size(), 5u);
    // Within the bound they are the rule, for random colours, strengths and bounds.
    std::mt19937_64 rng(20261218);
    std::uniform_int_distribution<int> channel(0, 255);
    std::uniform_real_distribution<double> log10_strength(0.0, 7.0);
    for (int trial = 0; trial < 300; ++trial) {
        const Color color{.r = static_cast<std::uint8_t>(channel(rng)), .g = static_cast<std::uint8_t>(channel(rng)),
                          .b = static_cast<std::uint8_t>(channel(rng))};
        const double strength = std::pow(10.0, log10_strength(rng));
        const std::int64_t reach = last_lit(color, strength, std::int64_t{1} << 24);
        if (reach < 0) continue;
        const std::int64_t bound = std::uniform_int_distribution<std::int64_t>(0, reach)(rng);
        const FalloffSteps steps(color, strength, bound);
        for (std::int64_t d2 = 0; d2 <= bound; d2 += 1 + d2 / 64) {
            ASSERT_EQ(steps.at(d2), rule(color, strength, d2)) << "strength " << strength << " d2 " << d2;
        }
        ASSERT_EQ(steps.at(bound), rule(color, strength, bound));
    }
}

TEST(FalloffSteps, MatchTheRuleWhereLevelsChangeForRandomLights) {
    std::mt19937_64 rng(20261212);
    std::uniform_int_distribution<int> channel(0, 255);
    std::uniform_real_distribution<double> log10_strength(-2.0, 12.0);
    std::uniform_int_distribution<std::int64_t> side(1, 8192);
    int checked = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const Color color{static_cast<std::uint8_t>(channel(rng)), static_cast<std::uint8_t>(channel(rng)),
                          static_cast<std::uint8_t>(channel(rng))};
        const double strength = std::pow(10.0, log10_strength(rng));
        if (strength > FalloffSteps::kMaxStrength) continue;
        // As prepare_light does, the search stops at the image's farthest pixel.
        const std::int64_t w = side(rng), h = side(rng);
        const std::int64_t max_d2 = last_lit(color, strength, w * w + h * h);
        if (max_d2 < 0) continue;
        const FalloffSteps steps(color, strength, max_d2);
        // Where a channel of value c reaches level v: c * exp(-d2 / strength) = v.
        std::vector<std::int64_t> probes;
        for (const std::uint8_t c : {color.r, color.g, color.b}) {
            for (int v = 1; v <= c; ++v) {
                const double at = strength * std::log(static_cast<double>(c) / v);
                for (std::int64_t k = -2; k <= 2; ++k) probes.push_back(static_cast<std::int64_t>(at) + k);
            }
        }
        std::uniform_int_distribution<std::int64_t> anywhere(0, max_d2);
        for (int i = 0; i < 100; ++i) probes.push_back(anywhere(rng));
        std::shuffle(probes.begin(), probes.end(), rng);  // any order
        for (const std::int64_t d2 : probes) {
            if (d2 < 0 || d2 > max_d2) continue;
            ASSERT_EQ(steps.at(d2), rule(color, strength, d2))
                << "colour " << int{color.r} << "," << int{color.g} << "," << int{color.b} << " strength "
                << strength << " d2 " << d2;
            ++checked;
        }
    }
    EXPECT_GT(checked, 1'000'000);
}

// prepare_light starts its search from strength * ln(brightest): its reach must
// still end where a plain bisection over the whole range says, for strengths from
// 1e-2 to 1e12, every brightness and lights anywhere in images of any shape.
TEST(PrepareLight, ReachEndsAtTheLastLitDistanceForRandomLights) {
    std::mt19937_64 rng(20261217);
    std::uniform_int_distribution<int> channel(0, 255);
    std::uniform_real_distribution<double> log10_strength(-2.0, 12.0);
    std::uniform_int_distribution<int> side(1, 8192);
    int reaching = 0, whole = 0;
    for (int trial = 0; trial < 20000; ++trial) {
        const Color color{.r = static_cast<std::uint8_t>(channel(rng)), .g = static_cast<std::uint8_t>(channel(rng)),
                          .b = static_cast<std::uint8_t>(channel(rng))};
        // Some strengths just where the guess lands on a rounding boundary.
        double strength = std::pow(10.0, log10_strength(rng));
        if (trial % 4 == 0) strength = std::round(strength);
        const int w = side(rng), h = side(rng);
        Light light;
        light.color = color;
        light.strength = strength;
        light.position = {.x = std::uniform_int_distribution<int>(0, w - 1)(rng),
                          .y = std::uniform_int_distribution<int>(0, h - 1)(rng)};
        const PreparedLight p = prepare_light(light, Box{.x0 = 0, .y0 = 0, .x1 = w, .y1 = h});
        const std::int64_t fx = std::max(light.position.x, w - 1 - light.position.x);
        const std::int64_t fy = std::max(light.position.y, h - 1 - light.position.y);
        const std::int64_t far_d2 = fx * fx + fy * fy;
        const std::uint8_t brightest = std::max({color.r, color.g, color.b});
        const bool dark = brightest == 0 || scale_channel(brightest, falloff(0, strength)) < 1;
        const std::int64_t expected = dark ? -1 : last_lit(color, strength, far_d2);
        ASSERT_EQ(p.max_d2, expected) << "colour " << int{color.r} << "," << int{color.g} << "," << int{color.b}
                                      << " strength " << strength << " image " << w << "x" << h;
        reaching += expected > 0 && expected < far_d2 ? 1 : 0;
        whole += expected == far_d2 ? 1 : 0;
    }
    EXPECT_GT(reaching, 8000) << "many reaches end inside the image";
    EXPECT_GT(whole, 1000) << "and some cover it whole";
}

}  // namespace
}  // namespace raycaster::detail
