// validate(): the one check of a render's inputs, which render() and the CLI both
// call. Each case breaks one rule of render.hpp's list, by hand, and expects the
// message that names the field and the value; render() must refuse the same.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "raycaster/render.hpp"

namespace raycaster {
namespace {

std::string message_of(const Image& scene, const std::vector<Light>& lights, const RenderOptions& options) {
    try {
        validate(scene, lights, options);
    } catch (const std::invalid_argument& e) {
        EXPECT_THROW(render(scene, lights, options), std::invalid_argument) << e.what();
        return e.what();
    }
    return "";
}

TEST(Validate, NamesTheBrokenRule) {
    const Image scene(4, 3);
    const std::vector<Light> one = {Light{.strength = 5, .position = {.x = 3, .y = 2}}};
    EXPECT_EQ(message_of(scene, one, RenderOptions{}), "");
    EXPECT_EQ(message_of(Image(0, 3), {}, RenderOptions{}), "scene is empty (0x3)");
    EXPECT_EQ(message_of(scene, one, RenderOptions{.max_threads = 0}), "max_threads must be at least 1, got 0");
    EXPECT_EQ(message_of(scene, one, RenderOptions{.column_chunk = -1}), "column_chunk must be 0 or more, got -1");
    EXPECT_EQ(message_of(scene, one, RenderOptions{.samples = 0}), "samples must be at least 1, got 0");
    EXPECT_EQ(message_of(scene, {Light{.strength = 5, .position = {.x = 4, .y = 0}}}, RenderOptions{}),
              "light 0: x = 4 is outside the image (0 <= x < 4)");
    EXPECT_EQ(message_of(scene, {Light{.strength = 0, .position = {.x = 0, .y = 0}}}, RenderOptions{}),
              "light 0: strength must be finite and > 0, got 0");
}

TEST(Validate, TheAccuracyModesLimits) {
    const Image scene(4, 3);
    const std::vector<Light> one = {Light{.strength = 5, .position = {.x = 1, .y = 1}}};
    EXPECT_EQ(message_of(scene, one, RenderOptions{.visibility = Visibility::exact, .samples = 64}), "");
    EXPECT_EQ(message_of(scene, one, RenderOptions{.visibility = Visibility::exact, .samples = 65}),
              "samples must be between 1 and 64, got 65");
    EXPECT_EQ(message_of(scene, one, RenderOptions{.samples = 2}),
              "samples 2 needs visibility 'exact' (got 'course'): every sample is decided by the exact rule");
    const std::vector<Light> wide = {Light{.strength = 5, .position = {.x = 1, .y = 1}, .radius = 70000}};
    EXPECT_EQ(message_of(scene, wide, RenderOptions{.shading = Shading::precise}),
              "light 0: radius must be finite, >= 0 and <= 65536, got 70000");
    // The course model ignores the radius (raycaster.hpp), so it does not check it.
    EXPECT_EQ(message_of(scene, wide, RenderOptions{}), "");
}

}  // namespace
}  // namespace raycaster
