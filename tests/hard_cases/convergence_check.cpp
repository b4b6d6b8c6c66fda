// Supersampling converges: on the accuracy study's scenes, the error against the
// ground truth (analytic coverage for point lights; exact + precise + 16 x 16 with
// area lights sampled) does not increase as N grows through 1, 2, 4, 8, 16, and
// on the point-light scenes it falls towards analytic coverage about like 1 / N.
// And the study's error metrics, checked by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/accuracy.hpp"
#include "hard_cases/hard_support.hpp"
#include "raycaster/render.hpp"

namespace raycaster {
namespace {

TEST(Convergence, ErrorNonIncreasingAsSamplesGrowOnStudyScenes) {
    // Full size in plain builds; a quarter of the pixels under a sanitizer.
    const int w = hard::kDivisor > 1 ? 48 : 96, h = hard::kDivisor > 1 ? 32 : 64;
    for (const apps::StudyScene& scene : apps::study_scenes(1, w, h)) {
        SCOPED_TRACE(scene.name);
        const RenderOptions truth_options = apps::ground_truth_options(scene.lights);
        const bool analytic = truth_options.coverage == Coverage::analytic;
        EXPECT_EQ(analytic, scene.name != "soft") << "only the soft scene has area lights";
        const Image truth = render(scene.image, scene.lights, truth_options);
        double previous = 1e9, at2 = 0;
        for (int n : {1, 2, 4, 8, 16}) {
            RenderOptions o = apps::sampled_truth_options();
            o.samples = n;
            const apps::ErrorStats e = apps::compare_images(truth, render(scene.image, scene.lights, o));
            EXPECT_LE(e.mean_abs, previous) << "samples " << n;
            if (n == 2) at2 = e.mean_abs;
            previous = e.mean_abs;
        }
        EXPECT_LT(previous, 0.5) << "16 x 16 is within half a level of the truth on average";
        // From 2 x 2 to 16 x 16 (8 times the N), 1 / N would cut the error 8 times;
        // the 8-bit rounding and the falloff's variation across a pixel (analytic
        // takes it at the centre) leave a floor, so ask for 4 times.
        if (analytic) EXPECT_LT(previous, at2 / 4) << "2 x 2: " << at2 << ", 16 x 16: " << previous;
    }
}

// Two pixels; one channel of one pixel off by 3: mean |d| = 3 / 6 = 0.5, max 3,
// 1 of 2 pixels off by more than 2 (50 %), MSE = 9 / 6 = 1.5, PSNR = 10 log10(255^2 / 1.5).
TEST(Metrics, ByHand) {
    Image a(2, 1, Color{10, 20, 30}), b = a;
    b.at(1, 0).g = 23;
    const apps::ErrorStats e = apps::compare_images(a, b);
    EXPECT_DOUBLE_EQ(e.mean_abs, 0.5);
    EXPECT_EQ(e.max_abs, 3);
    EXPECT_DOUBLE_EQ(e.pct_off_by_2, 50.0);
    EXPECT_NEAR(e.psnr, 10 * std::log10(255.0 * 255.0 / 1.5), 1e-9);
    EXPECT_TRUE(std::isinf(apps::compare_images(a, a).psnr));
    EXPECT_EQ(apps::compare_images(a, a).max_abs, 0);
    EXPECT_THROW(apps::compare_images(a, Image(1, 2)), std::invalid_argument);
}

TEST(StudyScenes, SameSeedSameScenesAndLightsOnOpenFloor) {
    const auto one = apps::study_scenes(5), two = apps::study_scenes(5), other = apps::study_scenes(6);
    ASSERT_EQ(one.size(), 5u);  // rooms, pillars, diagonals, soft, slits
    bool differs = false;
    for (std::size_t i = 0; i < one.size(); ++i) {
        EXPECT_EQ(one[i].image, two[i].image) << one[i].name;
        EXPECT_EQ(one[i].lights, two[i].lights) << one[i].name;
        differs = differs || !(one[i].image == other[i].image);
        for (const Light& l : one[i].lights) {
            EXPECT_FALSE(is_obstacle(one[i].image.at(l.position.x, l.position.y))) << one[i].name;
        }
    }
    EXPECT_TRUE(differs) << "another seed gives other scenes";
    EXPECT_GT(one[3].lights[0].radius, 0) << "the soft scene has area lights";
    EXPECT_THROW(apps::study_scenes(1, 8, 64), std::invalid_argument);
}

}  // namespace
}  // namespace raycaster
