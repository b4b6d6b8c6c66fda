// The CLI's accuracy flags (--quality, --visibility, --shading, --samples): each
// render equals the library's render with the same options, --quality is
// overridden by explicit flags, and contradictions are usage errors (exit 2, no
// output file).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hard_support.hpp"
#include "raycaster/png.hpp"
#include "raycaster/quality.hpp"
#include "raycaster/render.hpp"
#include "test_support.hpp"

namespace raycaster {
namespace {

namespace fs = std::filesystem;

class CliModes : public ::testing::Test {
protected:
    void SetUp() override {
        cli_ = fs::path(RAYCASTER_BINARY_DIR) / "raycaster";
        ASSERT_TRUE(fs::exists(cli_)) << cli_ << " is not built";
        dir_ = fs::temp_directory_path() / ("raycaster_cli_modes_" + std::to_string(::getpid()));
        fs::create_directories(dir_);
        hard::Rng rng(5);
        scene_ = hard::random_scene(rng, 23, 17, 20);
        scene_.at(4, 5) = Color{250, 240, 230};
        scene_.at(18, 11) = Color{250, 240, 230};
        write_png((dir_ / "scene.png").string(), scene_);
        lights_ = {hard::light_at(4, 5, {255, 120, 60}, 90), hard::light_at(18, 11, {60, 140, 255}, 60, 1.5)};
        std::ofstream(dir_ / "lights.json")
            << R"({"lights": [{"x": 4, "y": 5, "color": [255, 120, 60], "strength": 90},)"
            << R"( {"x": 18, "y": 11, "color": [60, 140, 255], "strength": 60, "radius": 1.5}]})";
    }
    void TearDown() override { fs::remove_all(dir_); }

    // Runs the CLI on the scene and lights with `flags`; returns the exit status.
    int run(const std::string& flags) {
        fs::remove(out());
        const std::string cmd = cli_.string() + " " + (dir_ / "scene.png").string() + " --lights " +
                                (dir_ / "lights.json").string() + " " + flags + " -o " + out().string() +
                                " > /dev/null 2>&1";
        const int status = std::system(cmd.c_str());
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    fs::path out() const { return dir_ / "out.png"; }

    fs::path cli_, dir_;
    Image scene_;
    std::vector<Light> lights_;
};

RenderOptions with(Visibility v, Shading s, int n) {
    RenderOptions o;
    o.visibility = v, o.shading = s, o.samples = n;
    return o;
}

TEST_F(CliModes, FlagsRenderWhatTheLibraryRenders) {
    struct Case {
        std::string flags;
        RenderOptions options;
    };
    const std::vector<Case> cases = {
        {"--visibility exact", with(Visibility::exact, Shading::course, 1)},
        {"--visibility course --shading precise", with(Visibility::course, Shading::precise, 1)},
        {"--visibility exact --shading precise --samples 3", with(Visibility::exact, Shading::precise, 3)},
        {"--quality fine", quality_options(Quality::fine)},
        {"--quality fine --samples 2", with(Visibility::exact, Shading::precise, 2)},
        {"--quality exact --shading course", with(Visibility::exact, Shading::course, 1)},
        {"--quality course", RenderOptions{}},
    };
    for (const Case& c : cases) {
        ASSERT_EQ(run(c.flags + " --engine columns --threads 3"), 0) << c.flags;
        EXPECT_TRUE(testing::same_image(render(scene_, lights_, c.options), read_png(out().string()))) << c.flags;
    }
}

TEST_F(CliModes, ContradictionsAndBadValuesAreUsageErrors) {
    for (const std::string flags :
         {"--samples 2", "--visibility fast", "--quality draft", "--visibility course --samples 4", "--visibility bogus",
          "--shading exact", "--quality best", "--samples 0", "--samples 65", "--samples x",
          "--visibility exact --samples 0x3", "--visibility exact --samples -2"}) {
        EXPECT_EQ(run(flags), 2) << flags;
        EXPECT_FALSE(fs::exists(out())) << flags;
    }
}

}  // namespace
}  // namespace raycaster
