// Numerical hard cases: extreme strengths, refused inputs (library and CLI),
// 1,000 faint lights, 200 bright lights, 1 x N and N x 1 scenes, distances whose
// square exceeds 2^31. Every mode is run; expected values are derived in comments.
#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>

#include "hard_support.hpp"
#include "raycaster/color.hpp"
#include "raycaster/light.hpp"
#include "raycaster/quality.hpp"
#include "raycaster/render.hpp"
#include "test_support.hpp"

namespace raycaster {
namespace {

struct NamedMode {
    const char* name;
    RenderOptions options;
};

std::vector<NamedMode> all_modes() {
    std::vector<NamedMode> m;
    const auto make = [](Visibility v, Shading s, int n) {
        RenderOptions o;
        o.visibility = v, o.shading = s, o.samples = n;
        return o;
    };
    m.push_back({"course", make(Visibility::course, Shading::course, 1)});
    m.push_back({"course+precise", make(Visibility::course, Shading::precise, 1)});
    m.push_back({"exact", make(Visibility::exact, Shading::course, 1)});
    m.push_back({"exact+precise", make(Visibility::exact, Shading::precise, 1)});
    m.push_back({"exact+course samples 3", make(Visibility::exact, Shading::course, 3)});
    m.push_back({"exact+precise samples 3", make(Visibility::exact, Shading::precise, 3)});
    return m;
}

bool precise(const RenderOptions& o) { return o.shading == Shading::precise; }

// Strengths across the whole double range. With s = 1e-300 a light reaches only the
// points at distance 0: the nearest other point (a pixel centre at d^2 = 1, or a
// 3 x 3 sample at d^2 = 1/9) gives d^2 / s >= 1.1e299 and exp(-1.1e299) = 0. With
// s = 1e300 or DBL_MAX, d^2 / s is below 1e-296 and exp of it is exactly 1.0: every
// visible pixel gets the full colour. No NaN can arise: 0 / s = 0 and d^2 / s >= 0
// for finite s > 0 (an overflow gives +inf, and exp(-inf) = 0).
TEST(Strength, ExtremesGiveTheAnalyticImageInEveryMode) {
    const int w = 9, h = 7;
    const Image scene(w, h, kWhite);  // no obstacles: visibility plays no part
    const Color c{200, 100, 50};
    for (const NamedMode& mode : all_modes()) {
        SCOPED_TRACE(mode.name);
        for (double s : {1e300, DBL_MAX}) {
            const Image out = render(scene, {hard::light_at(4, 3, c, s)}, mode.options);
            // Precise: round(c * 255 / 255) = c. Course: shade(c, 255) by rule 4.
            const Color want = precise(mode.options) ? c : shade(c, kWhite);
            for (const Color p : out.pixels()) ASSERT_EQ(p, want) << "strength " << s;
        }
        const Image out = render(scene, {hard::light_at(4, 3, c, 1e-300)}, mode.options);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                Color want = kBlack;
                if (x == 4 && y == 3) {
                    // 1 sample of 9 (the middle one of 3 x 3) lies on the light's centre.
                    const double k = mode.options.samples == 3 ? 1.0 / 9.0 : 1.0;
                    const auto ch = [&](std::uint8_t v) {
                        return precise(mode.options) ? static_cast<std::uint8_t>(std::lround(v * k))
                                                     : shade_channel(scale_channel(v, static_cast<float>(k)), 255);
                    };
                    want = {ch(c.r), ch(c.g), ch(c.b)};
                }
                ASSERT_EQ(out.at(x, y), want) << "strength 1e-300 at (" << x << "," << y << ")";
            }
        }
    }
}

TEST(Strength, MidRangeStrengthsStayFiniteAndOrdered) {
    // Brightness at a fixed pixel never decreases as strength grows (exp(-d^2/s) is
    // increasing in s), from 1e-300 to DBL_MAX, in every mode.
    hard::Rng rng(3);
    const Image scene = hard::random_scene(rng, 12, 10, 15);
    for (const NamedMode& mode : all_modes()) {
        Image previous(12, 10);
        for (double s : {1e-300, 1e-100, 1e-10, 0.5, 3.0, 40.0, 1e4, 1e10, 1e100, 1e300, DBL_MAX}) {
            const Image out = render(scene, {hard::light_at(2, 2, kWhite, s)}, mode.options);
            for (std::size_t i = 0; i < out.pixels().size(); ++i) {
                const Color a = previous.pixels()[i], b = out.pixels()[i];
                ASSERT_TRUE(a.r <= b.r && a.g <= b.g && a.b <= b.b)
                    << mode.name << ", strength " << s << ", pixel " << i;
            }
            previous = out;
        }
    }
}

// Refused inputs: the library throws std::invalid_argument naming the field.
TEST(Refusals, LibraryRefusesBadLights) {
    const Image scene(5, 4, kWhite);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    struct Bad {
        Light light;
        const char* field;
    };
    const std::vector<Bad> bad = {
        {hard::light_at(1, 1, kWhite, 0), "strength"},    {hard::light_at(1, 1, kWhite, -2), "strength"},
        {hard::light_at(1, 1, kWhite, nan), "strength"},  {hard::light_at(1, 1, kWhite, inf), "strength"},
        {hard::light_at(1, 1, kWhite, -inf), "strength"}, {hard::light_at(-1, 1, kWhite, 5), "x"},
        {hard::light_at(5, 1, kWhite, 5), "x"},           {hard::light_at(1, 4, kWhite, 5), "y"},
        {hard::light_at(1, -3, kWhite, 5), "y"},
    };
    for (const NamedMode& mode : all_modes()) {
        for (const Bad& b : bad) {
            try {
                render(scene, {hard::light_at(0, 0, kWhite, 3), b.light}, mode.options);
                ADD_FAILURE() << mode.name << ": not refused (" << b.field << ")";
            } catch (const std::invalid_argument& e) {
                EXPECT_NE(std::string(e.what()).find("light 1"), std::string::npos) << e.what();
                EXPECT_NE(std::string(e.what()).find(b.field), std::string::npos) << e.what();
            }
        }
    }
    RenderOptions exact;
    exact.visibility = Visibility::exact;
    for (double r : {-1.0, nan, inf, 1e9}) {
        EXPECT_THROW(render(scene, {hard::light_at(1, 1, kWhite, 5, r)}, exact), std::invalid_argument) << r;
    }
    RenderOptions sampled_course;  // samples need exact visibility
    sampled_course.samples = 2;
    EXPECT_THROW(render(scene, {hard::light_at(1, 1, kWhite, 5)}, sampled_course), std::invalid_argument);
    exact.samples = 0;
    EXPECT_THROW(render(scene, {hard::light_at(1, 1, kWhite, 5)}, exact), std::invalid_argument);
    exact.samples = 65;
    EXPECT_THROW(render(scene, {hard::light_at(1, 1, kWhite, 5)}, exact), std::invalid_argument);
}

TEST(Refusals, LightsJsonRefusesBadValues) {
    const char* bad[] = {
        R"({"lights": [{"x": 1, "y": 1, "color": [256, 0, 0], "strength": 5}]})",
        R"({"lights": [{"x": 1, "y": 1, "color": [-1, 0, 0], "strength": 5}]})",
        R"({"lights": [{"x": 1, "y": 1, "color": [1.5, 0, 0], "strength": 5}]})",
        R"({"lights": [{"x": 1, "y": 1, "color": [0, 0, 0], "strength": 0}]})",
        R"({"lights": [{"x": 1, "y": 1, "color": [0, 0, 0], "strength": -3}]})",
        R"({"lights": [{"x": 1, "y": 1, "color": [0, 0, 0], "strength": 1e999}]})",
        R"({"lights": [{"x": -1, "y": 1, "color": [0, 0, 0], "strength": 5}]})",
        R"({"lights": [{"x": 1, "y": 1, "color": [0, 0, 0], "strength": 5, "radius": -1}]})",
        R"({"lights": [{"x": 1, "y": 1, "color": [0, 0, 0], "strength": 5, "radius": "big"}]})",
    };
    for (const char* text : bad) EXPECT_THROW(parse_lights_json(text, "t.json"), std::invalid_argument) << text;
    const auto ok = parse_lights_json(
        R"({"lights": [{"x": 1, "y": 2, "color": [1, 2, 3], "strength": 5, "radius": 2.5}]})", "t.json");
    ASSERT_EQ(ok.size(), 1u);
    EXPECT_EQ(ok[0].radius, 2.5);
    EXPECT_EQ(
        parse_lights_json(R"({"lights": [{"x": 1, "y": 2, "color": [1, 2, 3], "strength": 5}]})", "t.json")[0].radius,
        0.0);
}

// The CLI exits 2 and writes no output file.
TEST(Refusals, CliExitsTwoWithoutOutput) {
    const std::filesystem::path cli = std::filesystem::path(RAYCASTER_BINARY_DIR) / "raycaster";
    ASSERT_TRUE(std::filesystem::exists(cli)) << cli << " is not built";
    const auto dir = std::filesystem::temp_directory_path() / ("raycaster_hard_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const auto out = dir / "out.png";
    const auto lights_file = [&](const std::string& body) {
        const auto p = dir / "lights.json";
        std::ofstream(p) << body;
        return p.string();
    };
    const std::vector<std::string> args = {
        "--light 1,1,0",
        "--light 1,1,-4",
        "--light 1,1,nan",
        "--light 1,1,inf",
        "--light 5000,1,5",
        "--lights " + lights_file(R"({"lights": [{"x": 1, "y": 1, "color": [256, 0, 0], "strength": 5}]})"),
        "--lights " + lights_file(R"({"lights": [{"x": 1, "y": 1, "color": [0, 0, 0], "strength": 5, "radius": -1}]})"),
    };
    for (const std::string& a : args) {
        std::filesystem::remove(out);
        const std::string cmd = cli.string() + " " + a + " -o " + out.string() + " > /dev/null 2>&1";
        const int status = std::system(cmd.c_str());
        ASSERT_TRUE(WIFEXITED(status)) << cmd;
        EXPECT_EQ(WEXITSTATUS(status), 2) << cmd;
        EXPECT_FALSE(std::filesystem::exists(out)) << cmd;
    }
    std::filesystem::remove_all(dir);
}

// 1,000 faint lights, each placed with 600 <= d^2 <= 900 from P = (30, 30), colour
// (60, 40, 20), strength 100: each gives P at most 60 * exp(-6) = 0.149, which course
// shading truncates to 0, so P stays black (documented loss). Precise shading must
// equal the analytic sum sum_i c * exp(-d_i^2 / 100), rounded once, within 1, at P
// and at every other pixel.
TEST(FaintLights, PreciseKeepsWhatCourseLoses) {
    hard::Rng rng(1000);
    const Image scene(61, 61, kWhite);
    const PixelLocation p{30, 30};
    std::vector<Light> lights;
    while (lights.size() < 1000) {
        const int x = rng.between(0, 60), y = rng.between(0, 60);
        const int d2 = (x - p.x) * (x - p.x) + (y - p.y) * (y - p.y);
        if (d2 >= 600 && d2 <= 900) lights.push_back(hard::light_at(x, y, {60, 40, 20}, 100));
    }
    RenderOptions course;
    const Image lost = render(scene, lights, course);
    EXPECT_EQ(lost.at(p.x, p.y), kBlack) << "course shading truncates each faint light to 0";
    RenderOptions o;
    o.visibility = Visibility::exact, o.shading = Shading::precise;
    for (Engine engine : {Engine::sequential, Engine::lights, Engine::columns}) {
        o.engine = engine, o.max_threads = 3;
        const Image kept = render(scene, lights, o);
        const int step = hard::kDivisor > 1 ? 10 : 1;
        for (int y = 0; y < 61; y += step) {
            for (int x = 0; x < 61; x += step) {
                long double sum[3] = {0, 0, 0};
                for (const Light& l : lights) {
                    const long double dx = x - l.position.x, dy = y - l.position.y;
                    const long double k = std::exp(-(dx * dx + dy * dy) / 100.0L);
                    sum[0] += 60 * k, sum[1] += 40 * k, sum[2] += 20 * k;
                }
                const Color got = kept.at(x, y);
                const std::uint8_t ch[3] = {got.r, got.g, got.b};
                for (int c = 0; c < 3; ++c) {
                    ASSERT_LE(std::fabs(static_cast<double>(std::min<long double>(sum[c], 255) - ch[c])), 1.0)
                        << "pixel (" << x << "," << y << ") channel " << c << ": analytic "
                        << static_cast<double>(sum[c]);
                }
            }
        }
        const Color at_p = kept.at(p.x, p.y);
        // Each light gives at least 60 * exp(-900 / 100) = 0.0074: together >= 7.4.
        EXPECT_GE(at_p.r, 7) << "the faint lights add up to a visible level";
    }
}

// 200 lights of full white and strength 1e6 near each other: every open pixel of a
// 24 x 18 scene receives far more than 255 per channel; it must be exactly 255 (the
// scene is white, so 255 * 255 / 255 = 255), never a wrapped small value.
TEST(BrightLights, TwoHundredSaturateToExactly255) {
    hard::Rng rng(200);
    Image scene(24, 18, kWhite);
    std::vector<Light> lights;
    for (int i = 0; i < 200; ++i) lights.push_back(hard::light_at(rng.between(0, 23), rng.between(0, 17), kWhite, 1e6));
    for (const NamedMode& mode : all_modes()) {
        for (Engine engine : {Engine::sequential, Engine::lights, Engine::columns}) {
            for (bool prune : {true, false}) {
                RenderOptions o = mode.options;
                o.engine = engine, o.max_threads = 4, o.prune = prune;
                const Image out = render(scene, lights, o);
                for (const Color c : out.pixels()) ASSERT_EQ(c, kWhite) << mode.name << " prune " << prune;
            }
        }
    }
}

// 1 x N and N x 1: a wall cell at y = 20 in a 1 x 50 column, light at y = 5. Exact:
// pixels 0..19 lit, 20 black (solid), 21..49 dark (the segment from 5.5 to
// y + 0.5 crosses cell 20's interior). Course: the walk stops on entering the 3 x 3
// block around P, so the wall never blocks pixel 21 (the course's 1-px leak), and
// blocks 22..49.
TEST(Thin, OneByNAndNByOne) {
    Image column(1, 50, kWhite);
    column.at(0, 20) = kBlack;
    const std::vector<Light> light = {hard::light_at(0, 5, kWhite, 1e6)};
    for (const NamedMode& mode : all_modes()) {
        SCOPED_TRACE(mode.name);
        const Image out = render(column, light, mode.options);
        const bool course = mode.options.visibility == Visibility::course;
        for (int y = 0; y < 50; ++y) {
            const bool lit = y < 20 || (course && y == 21);
            EXPECT_EQ(out.at(0, y) != kBlack, lit) << "y = " << y;
        }
        const Image row = render(hard::transposed(column), hard::transposed(light), mode.options);
        EXPECT_TRUE(testing::same_image(hard::transposed(out), row)) << "N x 1 is the transpose of 1 x N";
    }
    // 1 x 1: the light's own pixel. With one sample, d^2 = 0, k = 1: a white light
    // on white is exactly white. With 3 x 3 samples at (i + 0.5) / 3 of the pixel
    // and the light at its centre (moved 1/384 px, modes.cpp), the offsets
    // are 0 (once), 1/3 on one axis (4 times) and on both (4 times): the mean of
    // exp(-d^2) is (1 + 4 exp(-1/9) + 4 exp(-2/9)) / 9 = 0.864701, 255 times that
    // is 220.497 (220.4987 less 0.0015 for the 1/384 px): 220, truncated or rounded.
    for (const NamedMode& mode : all_modes()) {
        const Image out = render(Image(1, 1, kWhite), {hard::light_at(0, 0, kWhite, 1)}, mode.options);
        EXPECT_EQ(out.at(0, 0), mode.options.samples == 1 ? kWhite : (Color{220, 220, 220})) << mode.name;
        EXPECT_TRUE(mode.options.samples == 1 || mode.options.samples == 3) << "derived for 1 and 3 samples only";
    }
}

// 50,001 x 1: from the light at x = 0 to x = 50,000, d^2 = 2.5e9 > 2^31. With strength
// 1e12 the falloff is exp(-2.5e-3) = 0.997503, so precise shading gives
// round(255 * 0.997503) = round(254.36) = 254; course shading applies rules 2 and 4
// to the same (64-bit) d^2: k = float(0.997503) = 0.9975031, 255 k = 254.363 in
// float, truncated to 254, shaded by white: 254 (a d^2 wrapped to 32 bits would
// give another value). An obstacle at x = 40,000 shadows everything beyond it in
// exact mode; x = 39,999 before it gets round(255 exp(-39999^2 / 1e12)) =
// round(254.592) = 255.
TEST(Distance, SquaresBeyondTwoToThe31) {
    const int w = 50001;
    Image scene(w, 1, kWhite);
    const std::vector<Light> light = {hard::light_at(0, 0, kWhite, 1e12)};
    const std::int64_t d2 = std::int64_t{50000} * 50000;
    ASSERT_GT(d2, std::int64_t{1} << 31);
    RenderOptions o;
    o.visibility = Visibility::exact;
    o.shading = Shading::precise;
    EXPECT_EQ(render(scene, light, o).at(w - 1, 0), (Color{254, 254, 254}));
    o.shading = Shading::course;
    EXPECT_EQ(render(scene, light, o).at(w - 1, 0), (Color{254, 254, 254})) << "exact, course shading";
    EXPECT_EQ(render(scene, light).at(w - 1, 0), (Color{254, 254, 254})) << "course";
    o.samples = 2;
    o.shading = Shading::precise;
    EXPECT_EQ(render(scene, light, o).at(w - 1, 0), (Color{254, 254, 254})) << "samples 2";
    scene.at(40000, 0) = kBlack;
    o.samples = 1;
    const Image shadowed = render(scene, light, o);
    EXPECT_EQ(shadowed.at(39999, 0), kWhite);
    EXPECT_EQ(shadowed.at(40001, 0), kBlack);
    EXPECT_EQ(shadowed.at(w - 1, 0), kBlack);
}

// Each mode runs its own path, seen in RenderStats: a 21 x 21 white scene with a
// wall at x = 14 (rows 5-15) and a light at (4, 10), which the wall shadows. The
// modes with one sample per pixel decide it by the sweep (the wall's cells cut its
// windows); the sampled modes decide every sample's segment by the exact traversal
// instead. Unpruned, the course model walks every open pair outside the light's 3x3
// block (testing::walked_every_pair). Every mode finds the shadow.
TEST(ModePaths, EachModeRunsItsKernel) {
    Image scene(21, 21, kWhite);
    for (int y = 5; y <= 15; ++y) scene.at(14, y) = kBlack;
    const std::vector<Light> lights = {hard::light_at(4, 10, kWhite, 1e4)};
    for (const NamedMode& mode : all_modes()) {
        SCOPED_TRACE(mode.name);
        RenderStats st;
        const Image out = render(scene, lights, mode.options, &st);
        EXPECT_EQ(out.at(18, 10), kBlack) << "behind the wall";
        EXPECT_GT(st.shadowed, 0u);
        if (mode.options.samples == 1) {
            EXPECT_GT(st.sweep_cells, 0u) << "one sample per pixel: the sweep decides, the wall cuts its windows";
            EXPECT_EQ(st.walks, 0u) << "no ray here passes a solid corner where the course walk's drift decides";
        } else {
            EXPECT_EQ(st.sweep_steps, 0u) << "sampled modes decide every sample's segment";
            EXPECT_GT(st.walks, 0u);
        }
        if (mode.options.course_model()) {
            RenderOptions unpruned = mode.options;
            unpruned.prune = false;
            RenderStats all;
            EXPECT_TRUE(testing::same_image(out, render(scene, lights, unpruned, &all)));
            EXPECT_TRUE(testing::walked_every_pair(all, scene, lights));
        }
    }
}

// The presets, as documented in quality.hpp.
TEST(Quality, PresetsMatchTheTable) {
    struct Row {
        const char* name;
        Visibility v;
        Shading s;
        int n;
    };
    const Row table[] = {{"course", Visibility::course, Shading::course, 1},
                         {"exact", Visibility::exact, Shading::precise, 1},
                         {"fine", Visibility::exact, Shading::precise, 4},
                         {"ultra", Visibility::exact, Shading::precise, 16}};
    for (const Row& r : table) {
        RenderOptions o;
        o.engine = Engine::columns, o.max_threads = 3, o.prune = false;
        apply_quality(parse_quality(r.name), o);
        EXPECT_EQ(o.visibility, r.v) << r.name;
        EXPECT_EQ(o.shading, r.s) << r.name;
        EXPECT_EQ(o.samples, r.n) << r.name;
        EXPECT_EQ(o.engine, Engine::columns) << "presets leave the engine alone";
        EXPECT_EQ(o.max_threads, 3);
        EXPECT_FALSE(o.prune);
        EXPECT_EQ(quality_name(parse_quality(r.name)), r.name);
    }
    EXPECT_TRUE(quality_options(Quality::course).course_model());
    EXPECT_THROW(parse_quality("best"), std::invalid_argument);
    EXPECT_THROW(parse_quality(""), std::invalid_argument);
}

}  // namespace
}  // namespace raycaster
