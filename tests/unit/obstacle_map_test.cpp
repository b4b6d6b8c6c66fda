// The obstacle map's bits (src/kernel.hpp) against rule 1 pixel by pixel, the
// kernel's in-place shading against rule 4 channel by channel, its table of
// contributions against rule 2's contribution, and the radius
// cull's stepped rows against row_within: each is a rule computed a faster way, so
// each is checked against the rule's own function on inputs that could tell them
// apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "bits.hpp"
#include "kernel.hpp"
#include "raycaster/color.hpp"
#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

namespace raycaster {
namespace {

using detail::Box;
using detail::ObstacleMap;

// A scene whose channels are mostly near rule 1's threshold (sums 0..14, so that
// every bit is a real decision), with some bright pixels among them.
Image near_threshold_scene(int width, int height, std::mt19937& rng) {
    Image scene(width, height);
    std::uniform_int_distribution<int> small(0, 5), kind(0, 3), any(0, 255);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const auto pick = [&] { return static_cast<std::uint8_t>(kind(rng) == 0 ? any(rng) : small(rng)); };
            scene.at(x, y) = Color{.r = pick(), .g = pick(), .b = pick()};
        }
    }
    return scene;
}

TEST(ObstacleMap, BitsAreRuleOneAtEveryPixel) {
    // Widths around the 16-pixel blocks and 64-bit words, so that the vector paths,
    // the pixel-by-pixel head and tail, and words split between them all run: a
    // word of 64 is found at once only if the two bytes after it lie in the image
    // (widths 128, 192 and 256 end their rows with one, which the last row finds
    // sixteen at a time).
    std::mt19937 rng(20261217);
    for (const int width : {1, 5, 15, 16, 17, 47, 63, 64, 65, 100, 128, 129, 192, 200, 256, 257}) {
        const int height = 1 + width % 7;
        const Image scene = near_threshold_scene(width, height, rng);
        const ObstacleMap map(scene);
        std::uint64_t solid = 0;
        for (int y = 0; y < height; ++y) {
            for (int x = 0; x < width; ++x) {
                ASSERT_EQ(map.solid(x, y), is_obstacle(scene.at(x, y)))
                    << "width " << width << " at " << x << ", " << y;
                solid += is_obstacle(scene.at(x, y)) ? 1 : 0;
            }
        }
        EXPECT_EQ(map.any(), solid > 0);
    }
}

TEST(ObstacleMap, TheVectorPathsRunWhereTheCpuHasThem) {
#if defined(__x86_64__) || defined(__i386__)
    EXPECT_EQ(ObstacleMap::vectorised(), __builtin_cpu_supports("ssse3") != 0);
    EXPECT_EQ(ObstacleMap::wide_vectorised(),
              __builtin_cpu_supports("avx512bw") != 0 && __builtin_cpu_supports("bmi2") != 0);
#else
    EXPECT_FALSE(ObstacleMap::vectorised());
    EXPECT_FALSE(ObstacleMap::wide_vectorised());
#endif
}

TEST(ObstacleMap, EverySumAroundTheThresholdInEveryChannelOrder) {
    // All (r, g, b) with channels 0..12 (sums 0..36), each once, in one row: rule 1
    // decides each by its sum alone, which the bits must follow.
    std::vector<Color> colours;
    for (int r = 0; r <= 12; ++r)
        for (int g = 0; g <= 12; ++g)
            for (int b = 0; b <= 12; ++b)
                colours.push_back(Color{.r = static_cast<std::uint8_t>(r), .g = static_cast<std::uint8_t>(g),
                                        .b = static_cast<std::uint8_t>(b)});
    const Image scene(static_cast<int>(colours.size()), 1, colours);
    const ObstacleMap map(scene);
    for (int x = 0; x < scene.width(); ++x) {
        const Color c = colours[static_cast<std::size_t>(x)];
        ASSERT_EQ(map.solid(x, 0), int{c.r} + int{c.g} + int{c.b} < 10)
            << int{c.r} << " " << int{c.g} << " " << int{c.b};
    }
}

TEST(ObstacleMap, ActiveBoxesHoldTheirCellsGrownByTwo) {
    std::mt19937 rng(7);
    const Image scene = near_threshold_scene(150, 90, rng);
    const std::vector<Box> active{Box{.x0 = 10, .y0 = 5, .x1 = 40, .y1 = 30},
                                  Box{.x0 = 97, .y0 = 60, .x1 = 131, .y1 = 88}};
    const ObstacleMap map(scene, active);
    for (const Box& b : active) {
        for (int y = b.y0 - 2; y < b.y1 + 2; ++y)
            for (int x = b.x0 - 2; x < b.x1 + 2; ++x)
                ASSERT_EQ(map.solid(x, y), is_obstacle(scene.at(x, y))) << x << ", " << y;
    }
}

// Boxes that start and end anywhere in a word, in rows whose last word is whole or
// not: parts of words are read whole (64 at once, where the CPU has AVX-512BW and
// BMI2) where the word and the two bytes after it lie in the image, else sixteen or
// one at a time. Cells beyond the grown box read as open (the map marks only its
// areas), and any() says whether some cell of them is solid.
TEST(ObstacleMap, RandomActiveBoxesHoldTheirCells) {
    if (!ObstacleMap::wide_vectorised()) std::cout << "note: no AVX-512BW and BMI2 here: parts of words are read 16 at a time\n";
    std::mt19937 rng(20261222);
    for (const int width : {64, 65, 128, 150, 200}) {
        const int height = 40;
        const Image scene = near_threshold_scene(width, height, rng);
        for (int n = 0; n < 30; ++n) {
            std::uniform_int_distribution<int> x0(0, width - 1), y0(0, height - 1);
            const int bx = x0(rng), by = y0(rng);
            const Box b{.x0 = bx, .y0 = by, .x1 = std::uniform_int_distribution<int>(bx + 1, width)(rng),
                        .y1 = std::uniform_int_distribution<int>(by + 1, height)(rng)};
            const ObstacleMap map(scene, {b});
            const Box grown = Box{.x0 = b.x0 - 2, .y0 = b.y0 - 2, .x1 = b.x1 + 2, .y1 = b.y1 + 2}.intersect(
                Box{.x0 = 0, .y0 = 0, .x1 = width, .y1 = height});
            bool any = false;
            for (int y = 0; y < height; ++y) {
                for (int x = 0; x < width; ++x) {
                    const bool inside = x >= grown.x0 && x < grown.x1 && y >= grown.y0 && y < grown.y1;
                    const bool want = inside && is_obstacle(scene.at(x, y));
                    any = any || want;
                    ASSERT_EQ(map.solid(x, y), want) << "width " << width << ", box " << n << ", at " << x << ", "
                                                     << y << (inside ? "" : " (outside the grown box)");
                }
            }
            EXPECT_EQ(map.any(), any) << "width " << width << ", box " << n;
        }
    }
}

TEST(ObstacleMap, SolidRunsAndClearBoxesMatchTheBits) {
    std::mt19937 rng(11);
    const Image scene = near_threshold_scene(130, 40, rng);
    const ObstacleMap with_table(scene);
    const ObstacleMap without_table(scene, {Box{.x0 = 0, .y0 = 0, .x1 = 130, .y1 = 40}});
    std::uniform_int_distribution<int> xs(0, 130), ys(0, 40);
    for (int trial = 0; trial < 2000; ++trial) {
        int x0 = xs(rng), x1 = xs(rng), y0 = ys(rng), y1 = ys(rng);
        if (x0 > x1) std::swap(x0, x1);
        if (y0 > y1) std::swap(y0, y1);
        bool any = false;
        for (int y = y0; y < y1; ++y) {
            std::vector<bool> in_run(130, false);
            with_table.for_each_solid_run(y, x0, x1, [&](int a, int b) {
                ASSERT_LT(a, b);
                ASSERT_LE(x0, a);
                ASSERT_LE(b, x1);
                for (int x = a; x < b; ++x) in_run[static_cast<std::size_t>(x)] = true;
                // Maximal: the cells beside a run (within the range) are open.
                if (a > x0) ASSERT_FALSE(is_obstacle(scene.at(a - 1, y)));
                if (b < x1) ASSERT_FALSE(is_obstacle(scene.at(b, y)));
            });
            for (int x = x0; x < x1; ++x) {
                ASSERT_EQ(in_run[static_cast<std::size_t>(x)], is_obstacle(scene.at(x, y))) << x << ", " << y;
                any = any || is_obstacle(scene.at(x, y));
            }
        }
        const Box box{.x0 = x0, .y0 = y0, .x1 = x1, .y1 = y1};
        ASSERT_EQ(with_table.clear(box), !any);
        ASSERT_EQ(without_table.clear(box), !any);
    }
}

TEST(RowsWithin, SteppedRowsAreRowWithinOnEveryRow) {
    // The stepped half-width against row_within's square root, row by row, for
    // lights inside and outside boxes of every shape and reaches from 0 up.
    std::mt19937 rng(3);
    std::uniform_int_distribution<int> coordinate(-40, 80), size(0, 60);
    std::uniform_int_distribution<std::int64_t> reach(-1, 5000);
    for (int trial = 0; trial < 20000; ++trial) {
        const int x0 = coordinate(rng), y0 = coordinate(rng);
        const Box box{.x0 = x0, .y0 = y0, .x1 = x0 + size(rng), .y1 = y0 + size(rng)};
        const PixelLocation from{.x = coordinate(rng), .y = coordinate(rng)};
        const std::int64_t max_d2 = trial % 100 == 0 ? std::numeric_limits<std::int64_t>::max() : reach(rng);
        detail::RowsWithin rows(box, from, max_d2);
        for (int y = box.y0; y < box.y1; ++y) {
            ASSERT_EQ(rows.at(y), detail::row_within(box, from, max_d2, y)) << "trial " << trial << " row " << y;
        }
    }
}

TEST(ShadeChannels, EveryPairOfLightAndSceneValue) {
    // All 65536 (i, s) pairs laid out as channels, shaded in place in one call and
    // in calls of every length from 1 to 40 (the 16-channel vector steps and the
    // tails), against rule 4's shade_channel.
    std::vector<std::uint8_t> light(65536), scene(65536);
    for (int k = 0; k < 65536; ++k) {
        light[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(k >> 8);
        scene[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(k & 255);
    }
    for (const std::size_t chunk : {std::size_t{65536}, std::size_t{1}, std::size_t{15}, std::size_t{16},
                                    std::size_t{17}, std::size_t{40}}) {
        std::vector<std::uint8_t> shaded = light;
        for (std::size_t k = 0; k < shaded.size(); k += chunk) {
            detail::shade_channels(shaded.data() + k, scene.data() + k, std::min(chunk, shaded.size() - k));
        }
        for (std::size_t k = 0; k < shaded.size(); ++k) {
            ASSERT_EQ(shaded[k], shade_channel(light[k], scene[k])) << "i " << int{light[k]} << " s " << int{scene[k]}
                                                                    << " in calls of " << chunk;
        }
    }
}

TEST(Contributions, EveryChannelValueAtFactorsWhereTheProductCrossesAnInteger) {
    // For every channel value c, factors k on both sides of each v / c (where
    // c * k crosses an integer and truncation changes), plus 0, 1 and random ones,
    // in calls of every length around the vector step, against contribution().
    std::mt19937 rng(20261217);
    std::uniform_real_distribution<float> any(0.0f, 1.0f);
    std::vector<float> k{0.0f, 1.0f};
    for (int c = 1; c <= 255; ++c) {
        for (int v = 1; v <= c; ++v) {
            const float at = static_cast<float>(v) / static_cast<float>(c);
            k.push_back(at);
            k.push_back(std::nextafter(at, 0.0f));
            if (at < 1.0f) k.push_back(std::nextafter(at, 1.0f));
        }
    }
    for (int n = 0; n < 10000; ++n) k.push_back(any(rng));
    std::uint64_t checked = 0;
    for (int c = 0; c <= 255; c += 1) {
        // Three channels of different values, so that an interleaving slip shows.
        const Color color{.r = static_cast<std::uint8_t>(c), .g = static_cast<std::uint8_t>(255 - c),
                          .b = static_cast<std::uint8_t>((c * 7) & 255)};
        const std::size_t chunk = std::size_t{1} + static_cast<std::size_t>(c) % 40;  // 1 .. 40
        std::vector<Color> out(k.size());
        for (std::size_t i = 0; i < k.size(); i += chunk) {
            detail::contributions(color, k.data() + i, std::min(chunk, k.size() - i), out.data() + i);
        }
        for (std::size_t i = 0; i < k.size(); ++i) {
            ASSERT_EQ(out[i], contribution(color, k[i])) << "colour " << int{color.r} << "," << int{color.g} << ","
                                                         << int{color.b} << " k " << k[i] << " in calls of " << chunk;
            ++checked;
        }
    }
    EXPECT_GT(checked, 10'000'000u);
#if defined(__x86_64__) || defined(__i386__)
    EXPECT_EQ(detail::contributions_vectorised(), __builtin_cpu_supports("ssse3") != 0)
        << "the vector steps are what this CPU checked";
#endif
}

TEST(Transpose64, BitCOfWordRBecomesBitROfWordC) {
    // The definition, bit by bit, on random matrices and on each single bit, for
    // each way this CPU can run: the dispatcher, SSE2 (or scalar) and AVX-512F.
    using Transpose = void (*)(std::uint64_t*);
    std::vector<std::pair<const char*, Transpose>> ways = {{"transpose64", detail::transpose64},
                                                           {"narrow", detail::transpose64_narrow}};
    if (detail::wide_transpose_available()) ways.emplace_back("wide", detail::transpose64_wide);
    for (const auto& [name, transpose] : ways) {
        std::mt19937_64 rng(20261217);
        for (int trial = 0; trial < 4096 + 2000; ++trial) {
            std::uint64_t a[64], t[64];
            for (auto& word : a) word = trial < 4096 ? 0 : rng();
            if (trial < 4096) a[trial / 64] = std::uint64_t{1} << (trial % 64);
            std::copy(std::begin(a), std::end(a), std::begin(t));
            transpose(t);
            for (int r = 0; r < 64; ++r) {
                for (int c = 0; c < 64; ++c) {
                    ASSERT_EQ((t[c] >> r) & 1u, (a[r] >> c) & 1u)
                        << name << ", trial " << trial << " row " << r << " column " << c;
                }
            }
        }
    }
}

TEST(Transpose64, TheWidePathRunsWhereTheCpuHasIt) {
#if defined(__x86_64__)
    EXPECT_EQ(detail::wide_transpose_available(), __builtin_cpu_supports("avx512f") != 0);
#else
    EXPECT_FALSE(detail::wide_transpose_available());
#endif
}

TEST(AnySet, FindsASetBitInEveryRangeOfThreeWords) {
    // Against the definition, bit by bit: every range [lo, hi) of 192 bits, on rows
    // with a single bit set (at every place) and on sparse random rows.
    std::mt19937_64 rng(20261218);
    for (int trial = 0; trial < 192 + 200; ++trial) {
        std::uint64_t w[3] = {0, 0, 0};
        if (trial < 192) {
            w[trial / 64] = std::uint64_t{1} << (trial % 64);
        } else {
            for (auto& word : w) word = rng() & rng() & rng() & rng();
        }
        for (int lo = 0; lo < 192; ++lo) {
            bool any = false;
            for (int hi = lo + 1; hi <= 192; ++hi) {
                any = any || ((w[(hi - 1) / 64] >> ((hi - 1) % 64)) & 1u) != 0;
                ASSERT_EQ(detail::any_set(w, lo, hi), any) << "trial " << trial << " [" << lo << ", " << hi << ")";
            }
        }
    }
}

}  // namespace
}  // namespace raycaster
