// The CLI's accuracy flags (--quality, --visibility, --shading, --samples,
// --coverage): each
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
    // `lights` names the lights file in the test's folder; stderr goes to err.txt.
    int run(const std::string& flags, const std::string& lights = "lights.json") {
        fs::remove(out());
        const std::string cmd = cli_.string() + " " + (dir_ / "scene.png").string() + " --lights " +
                                (dir_ / lights).string() + " " + flags + " -o " + out().string() + " > /dev/null 2> " +
                                (dir_ / "err.txt").string();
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

TEST_F(CliModes, AnalyticCoverageImpliesExactPreciseAndRefusesContradictions) {
    std::ofstream(dir_ / "points.json") << R"({"lights": [{"x": 4, "y": 5, "color": [255, 120, 60], "strength": 90},)"
                                        << R"( {"x": 18, "y": 11, "color": [60, 140, 255], "strength": 60}]})";
    std::vector<Light> points = lights_;
    points[1].radius = 0;
    const Image want = render(scene_, points, quality_options(Quality::analytic));
    for (const std::string flags : {"--coverage analytic", "--quality analytic", "--quality exact --coverage analytic",
                                    "--coverage analytic --visibility exact --shading precise --samples 1"}) {
        ASSERT_EQ(run(flags + " --engine lights --threads 2", "points.json"), 0) << flags;
        EXPECT_TRUE(testing::same_image(want, read_png(out().string()))) << flags;
    }
    const auto error = [this] {
        std::ifstream in(dir_ / "err.txt");
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    struct Refused {
        std::string flags, message;
    };
    const std::vector<Refused> refused = {
        {"--coverage analytic --visibility course",
         "raycaster: error: --coverage analytic contradicts --visibility course (it needs exact visibility, precise "
         "shading and one sample)\n"},
        {"--coverage analytic --shading course",
         "raycaster: error: --coverage analytic contradicts --shading course (it needs exact visibility, precise "
         "shading and one sample)\n"},
        {"--coverage analytic --samples 4",
         "raycaster: error: --coverage analytic contradicts --samples 4 (it needs exact visibility, precise shading "
         "and one sample)\n"},
        {"--quality fine --coverage analytic",
         "raycaster: error: --coverage analytic contradicts --quality fine (it needs exact visibility, precise "
         "shading and one sample)\n"},
        {"--quality analytic --visibility course",
         "raycaster: error: --quality analytic contradicts --visibility course (it needs exact visibility, precise "
         "shading and one sample)\n"},
    };
    for (const Refused& r : refused) {
        EXPECT_EQ(run(r.flags, "points.json"), 2) << r.flags;
        EXPECT_EQ(error(), r.message) << r.flags;
        EXPECT_FALSE(fs::exists(out())) << r.flags;
    }
    // Area lights are refused, not silently made points.
    EXPECT_EQ(run("--coverage analytic"), 2);
    EXPECT_EQ(error(),
              "raycaster: error: coverage 'analytic' covers point lights only: light 1 has radius 1.5 (sample area "
              "lights with --samples instead)\n");
    EXPECT_EQ(run("--coverage exact", "points.json"), 2);
}

}  // namespace
}  // namespace raycaster
