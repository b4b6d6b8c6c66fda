// Rules 1-4 of the model (color.hpp): the obstacle threshold, the falloff and a
// light's contribution, saturating addition and the final shading.
//
// Every expected value below is worked out by hand in the comment above it. The
// float values were derived with exact rational arithmetic (each float operation
// is "the exact result rounded to the nearest float"), independently of the code
// under test and of the C library's exp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

#include "raycaster/color.hpp"
#include "test_support.hpp"

namespace raycaster {
namespace {

// ---- Rule 1: obstacle when r + g + b < 10 -------------------------------------

TEST(Obstacle, ThresholdIsNineSolidTenOpen) {
    // 3 + 3 + 3 = 9 < 10: solid.  3 + 3 + 4 = 10: open.
    EXPECT_TRUE(is_obstacle({3, 3, 3}));
    EXPECT_FALSE(is_obstacle({3, 3, 4}));
    // The sum, not any one channel, decides: 10 in one channel is open, 9 is solid.
    EXPECT_FALSE(is_obstacle({10, 0, 0}));
    EXPECT_FALSE(is_obstacle({0, 10, 0}));
    EXPECT_FALSE(is_obstacle({0, 0, 10}));
    EXPECT_TRUE(is_obstacle({9, 0, 0}));
    EXPECT_TRUE(is_obstacle({0, 9, 0}));
    EXPECT_TRUE(is_obstacle({0, 0, 9}));
    EXPECT_TRUE(is_obstacle(kBlack));
    EXPECT_FALSE(is_obstacle(kWhite));
}

TEST(Obstacle, SumDoesNotWrapAtEightBits) {
    // 128 + 128 + 0 = 256 and 250 + 6 + 0 = 256: an 8-bit sum would wrap to 0 and
    // call these solid; the rule is about the true sum, which is far above 10.
    EXPECT_FALSE(is_obstacle({128, 128, 0}));
    EXPECT_FALSE(is_obstacle({250, 6, 0}));
    EXPECT_FALSE(is_obstacle({255, 255, 8}));  // 518, an 8-bit sum gives 6
}

TEST(Obstacle, AllColoursAgainstTheSum) {
    // Exhaustive over a grid of channel values (every third value): solid exactly
    // when the integer sum is below 10.
    for (int r = 0; r < 256; r += 3) {
        for (int g = 0; g < 256; g += 3) {
            for (int b = 0; b < 256; b += 3) {
                const Color c{static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                              static_cast<std::uint8_t>(b)};
                ASSERT_EQ(is_obstacle(c), r + g + b < 10) << testing::describe(c);
            }
        }
    }
}

// ---- Rule 2: falloff k = float(exp(-d^2 / strength)) ----------------------------

TEST(Falloff, AtDistanceZeroIsExactlyOne) {
    // exp(-0 / s) = exp(-0) = 1 exactly, for any strength.
    EXPECT_EQ(falloff(0, 0.25), 1.0f);
    EXPECT_EQ(falloff(0, 1.0), 1.0f);
    EXPECT_EQ(falloff(0, 1e5), 1.0f);
}

TEST(Falloff, AtDistanceOneRoundsToTheNearestFloat) {
    // d^2 = 1, strength 2: exp(-1/2) = 0.6065306597126334236...
    // The floats around it (spacing 2^-24 in [0.5, 1)) are
    //   0x1.368b2ep-1 = 0.60653060674667358... (5.3e-8 below)
    //   0x1.368b30p-1 = 0.60653066635131836... (6.6e-9 above)  <- nearer
    EXPECT_EQ(falloff(1, 2.0), 0x1.368b30p-1f);
    // d^2 = 1, strength 1: exp(-1) = 0.3678794411714423216...
    // Neighbours (spacing 2^-25 in [0.25, 0.5)):
    //   0x1.78b562p-2 = 0.36787942051887512 (2.1e-8 below)
    //   0x1.78b564p-2 = 0.36787945032119751 (9.1e-9 above)  <- nearer
    EXPECT_EQ(falloff(1, 1.0), 0x1.78b564p-2f);
    // d^2 = 4, strength 8 is the same quotient as 1 / 2: only d^2 / strength counts.
    EXPECT_EQ(falloff(4, 8.0), 0x1.368b30p-1f);
}

TEST(Falloff, FarAwayUnderflowsToZero) {
    // d^2 = 10000, strength 1: exp(-10000) is below the smallest double: 0.
    EXPECT_EQ(falloff(10000, 1.0), 0.0f);
    // d^2 = 220, strength 2: exp(-110) = 1.7e-48, below half the smallest float
    // subnormal (2^-150 = 7.0e-46): rounds to 0.
    EXPECT_EQ(falloff(220, 2.0), 0.0f);
    // d^2 = 200, strength 2: exp(-100) = 3.7e-44 is a float subnormal, not zero,
    // but 255 * 3.7e-44 truncates to 0: such a light gives nothing.
    EXPECT_GT(falloff(200, 2.0), 0.0f);
    EXPECT_EQ(scale_channel(255, falloff(200, 2.0)), 0);
}

TEST(Falloff, NonIncreasingAndWithinZeroOne) {
    // exp(-x) decreases in x and rounding to float is monotone, so k never grows
    // with d^2 (the radius cull in the kernel relies on this).
    for (double strength : {0.25, 1.0, 7.5, 50.0, 1e5}) {
        float previous = 1.0f;
        for (std::int64_t d2 = 0; d2 <= 5000; ++d2) {
            const float k = falloff(d2, strength);
            ASSERT_LE(k, previous) << "d2 " << d2 << " strength " << strength;
            ASSERT_GE(k, 0.0f);
            previous = k;
        }
    }
}

// ---- Rule 2: channel = truncation of min(float(c) * k, 255) ---------------------

TEST(Contribution, TruncatesTheFloatProduct) {
    // 255 * 0x1.368b30p-1 = 154.6653... -> 154 (truncation, not rounding to 155).
    EXPECT_EQ(scale_channel(255, 0x1.368b30p-1f), 154);
    // 255 * 0x1.78b564p-2 = 93.809... -> 93.
    EXPECT_EQ(scale_channel(255, 0x1.78b564p-2f), 93);
    // 200 * 1 = 200; 0 * k = 0; c * 0 = 0.
    EXPECT_EQ(scale_channel(200, 1.0f), 200);
    EXPECT_EQ(scale_channel(255, 1.0f), 255);
    EXPECT_EQ(scale_channel(0, 1.0f), 0);
    EXPECT_EQ(scale_channel(255, 0.0f), 0);
    // 1 * k < 1 for any k < 1: 0.
    EXPECT_EQ(scale_channel(1, 0x1.fffffep-1f), 0);
}

TEST(Contribution, ProductIsRoundedToFloatBeforeTruncation) {
    // k = 0x1.aaaaaap-1 = 13981013 / 2^24. Exactly, 6k = 83886078 / 2^24
    // = (5 * 2^24 - 2) / 2^24 = 5 - 2^-23, which truncates to 4. But the product
    // is a float: near 5 floats are 2^-21 apart, and 5 - 2^-23 lies a quarter of
    // that below 5, so it rounds to 5.0f, which truncates to 5.
    EXPECT_EQ(scale_channel(6, 0x1.aaaaaap-1f), 5);
    // k = 0x1.666666p-1 = 11744051 / 2^24: 10k = 117440510 / 2^24 = 7 - 2^-23,
    // a quarter of the spacing 2^-21 below 7: rounds to 7.0f -> 7.
    EXPECT_EQ(scale_channel(10, 0x1.666666p-1f), 7);
}

TEST(Contribution, AppliesToEachChannel) {
    // White-ish light (255, 200, 0) at k = float(exp(-1/2)):
    //   255 * 0.60653067 = 154.67 -> 154; 200 * 0.60653067 = 121.31 -> 121; 0 -> 0.
    // (Asymmetric channels so that a swap of r and b shows.)
    EXPECT_EQ(contribution({255, 200, 0}, falloff(1, 2.0)), (Color{154, 121, 0}));
}

TEST(Contribution, StrongLightOneStepAwayIsNotQuiteFull) {
    // strength 1e5, d^2 = 1: exp(-1e-5) = 0.99999000005; 255 * that = 254.99745,
    // far from any rounding boundary (float spacing near 255 is 1.5e-5): 254.
    EXPECT_EQ(scale_channel(255, falloff(1, 1e5)), 254);
    // d^2 = 0 gives the full 255.
    EXPECT_EQ(scale_channel(255, falloff(0, 1e5)), 255);
}

// ---- Rule 3: per-channel min(a + b, 255) ----------------------------------------

TEST(SaturatingAdd, ClampsAt255) {
    // 200 + 100 = 300 -> 255; 100 + 100 = 200; 255 + 255 -> 255; 0 + 0 = 0;
    // 255 + 0 = 255; 254 + 1 = 255; 128 + 127 = 255.
    EXPECT_EQ(saturating_add(std::uint8_t{200}, std::uint8_t{100}), 255);
    EXPECT_EQ(saturating_add(std::uint8_t{100}, std::uint8_t{100}), 200);
    EXPECT_EQ(saturating_add(std::uint8_t{255}, std::uint8_t{255}), 255);
    EXPECT_EQ(saturating_add(std::uint8_t{0}, std::uint8_t{0}), 0);
    EXPECT_EQ(saturating_add(std::uint8_t{255}, std::uint8_t{0}), 255);
    EXPECT_EQ(saturating_add(std::uint8_t{254}, std::uint8_t{1}), 255);
    EXPECT_EQ(saturating_add(std::uint8_t{128}, std::uint8_t{127}), 255);
}

TEST(SaturatingAdd, PerChannel) {
    // (200, 10, 0) + (100, 20, 255) = (min(300,255), 30, 255) = (255, 30, 255).
    EXPECT_EQ(saturating_add(Color{200, 10, 0}, Color{100, 20, 255}), (Color{255, 30, 255}));
}

TEST(SaturatingAdd, OrderFreeForNonNegativeValues) {
    // Why the parallel engines may merge in any order: min(min(a + b, 255) + c, 255)
    // equals min(a + b + c, 255) for a, b, c >= 0, whatever the grouping or order.
    // Checked over a grid of values against the plain integer sum.
    for (int a = 0; a < 256; a += 5) {
        for (int b = 0; b < 256; b += 5) {
            for (int c = 0; c < 256; c += 5) {
                const auto A = static_cast<std::uint8_t>(a), B = static_cast<std::uint8_t>(b),
                           C = static_cast<std::uint8_t>(c);
                const int expected = std::min(a + b + c, 255);
                ASSERT_EQ(saturating_add(saturating_add(A, B), C), expected) << a << " " << b << " " << c;
                ASSERT_EQ(saturating_add(A, saturating_add(C, B)), expected) << a << " " << b << " " << c;
                ASSERT_EQ(saturating_add(saturating_add(C, A), B), expected) << a << " " << b << " " << c;
            }
        }
    }
}

// ---- Rule 4: v = (i / 255f) * s / 255f, clamped, truncation of 255 v -----------

TEST(Shade, FullAndZero) {
    // i = 255, s = 255: 255/255f = 1 exactly; 1 * 255 = 255; 255/255f = 1;
    // 255 * 1 = 255 -> 255.
    EXPECT_EQ(shade_channel(255, 255), 255);
    // i = 0: 0/255 = 0, 0 * s = 0, ... -> 0.  s = 0 likewise.
    EXPECT_EQ(shade_channel(0, 255), 0);
    EXPECT_EQ(shade_channel(0, 0), 0);
    EXPECT_EQ(shade_channel(255, 0), 0);
    // i = 1, s = 1: 1/255f = 0.0039215689; * 1; / 255 = 1.54e-5; * 255 = 0.0039 -> 0.
    EXPECT_EQ(shade_channel(1, 1), 0);
}

TEST(Shade, MidValuesStepByStep) {
    // i = 128, s = 255:
    //   128/255 = 0.50196078..., nearest float k = 8421505 / 2^24 = 0.50196081 (0x1.01010200p-1
    //   is 8421505 * 2^-24).
    //   k * 255 = 2147483775 / 2^24 = 128 + 127 / 2^24; floats above 128 are 2^-16 =
    //   256 / 2^24 apart, and 127 < 128 (half of that): rounds down to 128.0f.
    //   128 / 255f = k again; 255 * k = 128 + 127 / 2^24 -> 128.0f -> 128.
    EXPECT_EQ(shade_channel(128, 255), 128);
    // i = 255, s = 128: 255/255f = 1; 1 * 128 = 128; then as above -> 128.
    EXPECT_EQ(shade_channel(255, 128), 128);
    // i = 100, s = 200: 100/255f = 0.39215687; * 200 = 78.431374; / 255 = 0.30757400;
    // * 255 = 78.431374 -> 78.
    EXPECT_EQ(shade_channel(100, 200), 78);
    // i = 93, s = 255 (the contribution of a white light at d^2 = 1, strength 1):
    // 93/255f = 0.36470589; * 255 = 93.000000 (the product rounds to exactly 93);
    // / 255 = 0.36470589; * 255 = 93.0 -> 93.
    EXPECT_EQ(shade_channel(93, 255), 93);
}

TEST(Shade, EqualsIntegerProductOver255ForEveryPair) {
    // Exhaustively, for all 65536 (i, s): the float steps of rule 4 give
    // floor(i * s / 255), never one less. (Established independently with an exact
    // rational emulation of the four float operations; here checked against the
    // integer formula, which shares no code with the float one.)
    for (int i = 0; i < 256; ++i) {
        for (int s = 0; s < 256; ++s) {
            ASSERT_EQ(shade_channel(static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(s)), i * s / 255)
                << "i " << i << " s " << s;
        }
    }
}

TEST(Shade, PerChannelWithoutSwaps) {
    // (255, 128, 0) lighting (100, 255, 255): (floor(255*100/255), floor(128*255/255), 0)
    // = (100, 128, 0).
    EXPECT_EQ(shade(Color{255, 128, 0}, Color{100, 255, 255}), (Color{100, 128, 0}));
}

}  // namespace
}  // namespace raycaster
