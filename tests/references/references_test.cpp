// The project's own reference scenes (images/scenes, drawn by tools/draw_scenes)
// and their renders (images/references, listed in images/references/MANIFEST.csv).
//
// Three kinds of check:
//  1. The manifest matches the files: every scene has a reference, sizes agree, and
//     the sha256 of each reference's decoded pixels is the one recorded, so a changed
//     reference shows up in `git diff` of the manifest.
//  2. Every engine at 1, 2, 3, 7 threads and more threads than lights or columns
//     reproduces every reference bit for bit.
//  3. The references themselves are right: the small scenes are compared with pixel
//     values derived by hand or with the independent Python model in
//     tools/draw_scenes (written from the rules of issue 2, and equal to all five
//     course references and all 60 shared conformance cases), and the larger ones
//     with properties worked out by hand (all black, saturation, symmetry, the
//     1-pixel-wall leak).
#include <gtest/gtest.h>
#include <nettle/sha2.h>

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "raycaster/png.hpp"
#include "raycaster/render.hpp"
#include "test_support.hpp"

namespace raycaster {
namespace {

namespace fs = std::filesystem;

const fs::path kImages = fs::path(RAYCASTER_SOURCE_DIR) / "images";

// ----------------------------------------------------------------------- sha256
// SHA-256 from nettle (Debian nettle-dev), as lowercase hex.

std::string sha256_hex(const std::vector<std::uint8_t>& message) {
    sha256_ctx context;
    sha256_init(&context);
    sha256_update(&context, message.size(), message.data());
    std::array<std::uint8_t, SHA256_DIGEST_SIZE> digest{};
    sha256_digest(&context, digest.size(), digest.data());
    static constexpr char kHex[] = "0123456789abcdef";
    std::string out;
    for (const std::uint8_t byte : digest) {
        out.push_back(kHex[byte >> 4]);
        out.push_back(kHex[byte & 0xF]);
    }
    return out;
}

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

// The hex wrapper around nettle, on FIPS 180-4's own examples (NIST's "SHA256.pdf"
// example values): the digest's bytes in order, each as two lowercase digits.
TEST(Sha256, KnownAnswers) {
    EXPECT_EQ(sha256_hex({}), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(sha256_hex(bytes_of("abc")), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(sha256_hex(bytes_of("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

// The bytes the manifest hashes: r, g, b of each pixel, row-major, nothing else.
std::vector<std::uint8_t> rgb_bytes(const Image& image) {
    std::vector<std::uint8_t> out;
    out.reserve(image.pixels().size() * 3);
    for (Color c : image.pixels()) out.insert(out.end(), {c.r, c.g, c.b});
    return out;
}

// --------------------------------------------------------------------- manifest

struct ManifestEntry {
    std::string name;
    int width = 0;
    int height = 0;
    std::string sha256;
};

// Reads MANIFEST.csv: '#' comment lines, the header "name,width,height,sha256",
// then one line per reference. Fails the test (naming the line) on anything else.
std::vector<ManifestEntry> read_manifest(bool* hashes_pixels = nullptr) {
    const fs::path path = kImages / "references" / "MANIFEST.csv";
    std::ifstream in(path);
    EXPECT_TRUE(in) << "cannot open " << path;
    std::vector<ManifestEntry> entries;
    bool header_seen = false;
    int line_number = 0;
    for (std::string line; std::getline(in, line);) {
        ++line_number;
        if (line.empty()) continue;
        if (line[0] == '#') {
            if (hashes_pixels && line.find("decoded pixels") != std::string::npos) *hashes_pixels = true;
            continue;
        }
        if (!header_seen) {
            EXPECT_EQ(line, "name,width,height,sha256") << path << " line " << line_number;
            header_seen = true;
            continue;
        }
        std::stringstream fields(line);
        ManifestEntry e;
        std::string width, height;
        std::getline(fields, e.name, ',');
        std::getline(fields, width, ',');
        std::getline(fields, height, ',');
        std::getline(fields, e.sha256, ',');
        try {
            e.width = std::stoi(width);
            e.height = std::stoi(height);
        } catch (const std::exception&) {
            ADD_FAILURE() << path << " line " << line_number << ": bad width/height in '" << line << "'";
            continue;
        }
        EXPECT_EQ(e.sha256.size(), 64u) << path << " line " << line_number << ": sha256 '" << e.sha256 << "'";
        entries.push_back(e);
    }
    return entries;
}

fs::path scene_png(const std::string& name) { return kImages / "scenes" / (name + ".png"); }
fs::path scene_lights(const std::string& name) { return kImages / "scenes" / (name + ".json"); }
fs::path reference_png(const std::string& name) { return kImages / "references" / (name + ".png"); }

std::set<std::string> stems_in(const fs::path& dir, const std::string& extension) {
    std::set<std::string> out;
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (entry.path().extension() == extension) out.insert(entry.path().stem().string());
    }
    return out;
}

TEST(Manifest, ListsEverySceneOnce) {
    bool hashes_pixels = false;
    const auto entries = read_manifest(&hashes_pixels);
    EXPECT_TRUE(hashes_pixels) << "the manifest's comment line must say its hashes are of decoded pixels";
    std::set<std::string> names;
    for (const auto& e : entries) EXPECT_TRUE(names.insert(e.name).second) << "listed twice: " << e.name;
    // The issue asks for at least 12 scenes; tools/draw_scenes draws 16.
    EXPECT_GE(names.size(), 16u);
    EXPECT_EQ(names, stems_in(kImages / "scenes", ".png")) << "scenes without a manifest entry, or the reverse";
    EXPECT_EQ(names, stems_in(kImages / "scenes", ".json")) << "every scene needs its lights file";
    EXPECT_EQ(names, stems_in(kImages / "references", ".png")) << "every scene needs its reference render";
}

TEST(Manifest, SizesAndHashesMatchTheReferences) {
    for (const auto& e : read_manifest()) {
        SCOPED_TRACE(e.name);
        const Image reference = read_png(reference_png(e.name).string());
        const Image scene = read_png(scene_png(e.name).string());
        EXPECT_EQ(reference.width(), e.width);
        EXPECT_EQ(reference.height(), e.height);
        EXPECT_EQ(scene.width(), e.width) << "scene and reference differ in size";
        EXPECT_EQ(scene.height(), e.height) << "scene and reference differ in size";
        EXPECT_EQ(sha256_hex(rgb_bytes(reference)), e.sha256) << reference_png(e.name);
    }
}

// ---------------------------------------------------------------------- engines

struct Case {
    Image scene;
    std::vector<Light> lights;
};

Case load_case(const std::string& name) {
    return {read_png(scene_png(name).string()), load_lights_file(scene_lights(name).string())};
}

// Checks every engine and thread count (and the unpruned reference path) against
// `expected`.
void expect_every_engine_gives(const Image& expected, const Case& c) {
    RenderStats unpruned;
    EXPECT_TRUE(testing::same_image(expected, render(c.scene, c.lights, {.prune = false}, &unpruned)))
        << "sequential, unpruned";
    EXPECT_TRUE(testing::walked_every_pair(unpruned, c.scene, c.lights));
    EXPECT_TRUE(testing::same_image(expected, raycast_sequential(c.scene, c.lights))) << "sequential";
    const int many = static_cast<int>(std::max<std::size_t>(c.lights.size(), c.scene.width())) + 3;
    for (const int threads : {1, 2, 3, 7, many}) {
        for (const Engine engine : {Engine::sequential, Engine::lights, Engine::columns}) {
            const RenderOptions options{.engine = engine, .max_threads = threads};
            EXPECT_TRUE(testing::same_image(expected, render(c.scene, c.lights, options)))
                << engine_name(engine) << " engine, " << threads << " threads";
        }
        EXPECT_TRUE(testing::same_image(expected, raycast_parallel_lights(c.scene, c.lights, threads)))
            << "raycast_parallel_lights, " << threads << " threads";
        EXPECT_TRUE(testing::same_image(expected, raycast_parallel_columns(c.scene, c.lights, threads)))
            << "raycast_parallel_columns, " << threads << " threads";
    }
}

TEST(References, EveryEngineAndThreadCountReproducesEveryReference) {
    const auto entries = read_manifest();
    ASSERT_FALSE(entries.empty());
    for (const auto& e : entries) {
        SCOPED_TRACE(e.name);
        expect_every_engine_gives(read_png(reference_png(e.name).string()), load_case(e.name));
    }
}

// ------------------------------------------------------------ hand-derived pixels
// Each expectation is checked against the committed reference and against every
// engine. Notation: k(d2, s) = float(exp(-d2 / s)); a light channel c contributes
// trunc(min(float(c) * k, 255)); the final channel is trunc(255f * (i / 255f * s /
// 255f)) for illumination i and floor s (rule 4), e.g. i = 255 gives back s exactly.

Image image_of(int width, int height, std::vector<Color> pixels) { return Image(width, height, std::move(pixels)); }

void expect_scene_renders_as(const std::string& name, const Image& expected) {
    SCOPED_TRACE(name);
    EXPECT_TRUE(testing::same_image(expected, read_png(reference_png(name).string()))) << "committed reference";
    expect_every_engine_gives(expected, load_case(name));
}

Light light_at(int x, int y, Color color, double strength) { return Light{color, strength, {x, y}}; }

// 1x1, floor (200, 30, 120), light (255, 200, 100) of strength 3 on the pixel.
// d2 = 0 so k = 1 and the illumination is the light's colour (rule 5: a light's own
// open pixel is lit). Shading, in float:
//   r: 255/255 = 1,          * 200 = 200,       / 255 = 0.78431374, * 255 = 200  -> 200
//   g: 200/255 = 0.78431374, * 30 = 23.529411,  / 255 = 0.0922722,  * 255 = 23.53 -> 23
//   b: 100/255 = 0.39215687, * 120 = 47.058823, / 255 = 0.1845444,  * 255 = 47.06 -> 47
TEST(HandDerived, OneByOne) {
    const Case c = load_case("one_by_one");
    ASSERT_EQ(c.scene, image_of(1, 1, {{200, 30, 120}}));
    ASSERT_EQ(c.lights, (std::vector<Light>{light_at(0, 0, {255, 200, 100}, 3)}));
    expect_scene_renders_as("one_by_one", image_of(1, 1, {{200, 23, 47}}));
}

// 1 wide, 9 tall; white light of strength 8 at y = 0. Floors alternate (240, 60, 40)
// at even y and (50, 70, 230) at odd y, except y = 2: (4, 3, 3), sum 10, open; and
// y = 4: (3, 3, 3), sum 9, solid (rule 1's threshold from both sides).
// All walks run straight down the column (rule 6: same x gives (0, 1)).
//   y=0: d2 0, k 1 -> illumination 255; rule 4 with i = 255 gives the floor: (240, 60, 40)
//   y=1: adjacent; k(1, 8) = 0.8824969, 255k = 225.04 -> 225; 225*50/255 = 44.1 -> 44,
//        225*70/255 = 61.8 -> 61, 225*230/255 = 202.9 -> 202
//   y=2: adjacent; k(4, 8) = 0.6065307, 255k = 154.67 -> 154; 154*4/255 = 2.42 -> 2,
//        154*3/255 = 1.81 -> 1 (twice)
//   y=3: walk visits cell 1 (not near 3), cell 2 (near 3): lit. k(9, 8) = 0.3246525,
//        255k = 82.79 -> 82; 82*50/255 = 16.08 -> 16, 82*70/255 = 22.5 -> 22, 82*230/255 = 73.96 -> 73
//   y=4: solid -> black
//   y=5: cells 1, 2, 3 (all open), 4: solid but within one pixel of y = 5, so the walk has
//        arrived (the course's 3x3 quirk): lit. k(25, 8) = 0.0439369, 255k = 11.2 -> 11;
//        11*50/255 = 2.16 -> 2, 11*70/255 = 3.02 -> 3, 11*230/255 = 9.92 -> 9
//   y=6: cells 1..4; cell 4 is solid and two away from y = 6: shadow -> black (unlit,
//        although k(36, 8) = 0.011 would have given 255k = 2.83 -> 2)
//   y=7, 8: behind the wall as well -> black
TEST(HandDerived, OneWideColumn) {
    const Case c = load_case("column_1x9");
    ASSERT_EQ(c.scene, image_of(1, 9,
                                {{240, 60, 40}, {50, 70, 230}, {4, 3, 3}, {50, 70, 230}, {3, 3, 3},
                                 {50, 70, 230}, {240, 60, 40}, {50, 70, 230}, {240, 60, 40}}));
    ASSERT_EQ(c.lights, (std::vector<Light>{light_at(0, 0, {255, 255, 255}, 8)}));
    expect_scene_renders_as("column_1x9", image_of(1, 9,
                                                   {{240, 60, 40}, {44, 61, 202}, {2, 1, 1}, {16, 22, 73},
                                                    {0, 0, 0}, {2, 3, 9}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}));
}

// 13 wide, 1 tall. Floor (250, 180, 20) for x < 6, (30, 160, 250) from x = 6; a wall
// at x = 4. Light R (255, 60, 60), strength 6, at x = 1; light G (60, 255, 120),
// strength 30, at x = 11. Walks run along the row (rule 6: same y).
//   R: k(1,6) = 0.8464817 -> (215, 50, 50); k(4,6) = 0.5134171 -> (130, 30, 30);
//      k(16,6) = 0.0694835 -> (17, 4, 4); k(25,6) = 0.0155 -> (3, 0, 0); k(36,6) -> (0, 0, 0)
//   G: k(d2,30) for d = 0..11 -> 255k: 255, 246, 223, 188, 149, 110, 76, 49, 30, 17, 9, ...
//      (60 and 120 scale to 60/58/52/44/35/26/18/11/7/4/2 and 120/116/105/88/70/52/36/23/14/8/4)
//   x=0: R adjacent (215, 50, 50); G walks cells 10..5, then 4: solid, 4 away from x = 0:
//        shadow. 215*250/255 = 210.8 -> 210, 50*180/255 = 35.3 -> 35, 50*20/255 = 3.9 -> 3
//   x=1: R's own pixel (255, 60, 60); G blocked -> 250, 60*180/255 = 42.4 -> 42, 4.7 -> 4
//   x=2: R adjacent (215, 50, 50); G blocked at 4 (two away) -> (210, 35, 3)
//   x=3: R d=2 (130, 30, 30); G's walk reaches cell 4, next to x = 3: lit, d=8,
//        k(64,30) = 0.1184418 -> (7, 30, 14); sum (137, 60, 44)
//        -> 137*250/255 = 134.3 -> 134, 60*180/255 = 42.4 -> 42, 44*20/255 = 3.45 -> 3
//   x=4: wall -> black
//   x=5: R's walk visits 2, 3, then 4: solid but next to x = 5, so it has arrived (the
//        quirk: the pixel right behind a 1-pixel wall is lit): (17, 4, 4), d=4;
//        G d=6: (18, 76, 36); sum (35, 80, 40) -> 34.3 -> 34, 56.5 -> 56, 3.1 -> 3
//   x=6: R's walk meets cell 4 two away from x = 6: shadow. G d=5: (26, 110, 52)
//        -> 26*30/255 = 3.06 -> 3, 110*160/255 = 69.02 -> 69, 52*250/255 = 50.98 -> 50
//   x=7..12: G only (R stays behind the wall), d = 4, 3, 2, 1, 0, 1
TEST(HandDerived, OneTallRow) {
    const Case c = load_case("row_13x1");
    std::vector<Color> floor(13, Color{250, 180, 20});
    for (int x = 6; x < 13; ++x) floor[x] = {30, 160, 250};
    floor[4] = kBlack;
    ASSERT_EQ(c.scene, image_of(13, 1, floor));
    ASSERT_EQ(c.lights,
              (std::vector<Light>{light_at(1, 0, {255, 60, 60}, 6), light_at(11, 0, {60, 255, 120}, 30)}));
    expect_scene_renders_as("row_13x1",
                            image_of(13, 1,
                                     {{210, 35, 3}, {250, 42, 4}, {210, 35, 3}, {134, 42, 3}, {0, 0, 0},
                                      {34, 56, 3}, {3, 69, 50}, {4, 93, 68}, {5, 117, 86}, {6, 139, 102},
                                      {6, 154, 113}, {7, 160, 117}, {6, 154, 113}}));
}

// 7x5 'F' (tools/draw_scenes tiny_f): red floor (230, 120, 60) for x < 3, blue
// (70, 130, 240) from x = 3; lights red (255, 40, 40) s=20 at (0, 0), green
// (40, 255, 60) s=12 at (6, 4), blue (90, 140, 255) s=6 at (4, 2).
//     x: 0123456
//   y0    .......
//   y1    ..####.
//   y2    ..#.B..
//   y3    ..###..
//   y4    ..#...G
// Values from the independent Python model (tools/draw_scenes dump tiny_f), which
// equals all 65 shared ground-truth cases. Checked by hand:
//   (0,0): red light's own pixel: (255, 40, 40) + green and blue fully shadowed by the
//          F -> 230, 40*120/255 = 18.8 -> 18, 40*60/255 = 9.4 -> 9
//   (1,1): red k(2,20) = 0.9048374 -> (230, 36, 36); blue k(10,6) = 0.1888756 ->
//          (16, 26, 48) (90 * 0.1888756 = 16.9988 -> 16); green shadowed by the F; sum
//          (246, 62, 84) -> 246*230/255 = 221.9 -> 221, 62*120/255 = 29.2 -> 29,
//          84*60/255 = 19.8 -> 19
//   (4,2): blue's own pixel (90, 140, 255) plus green, d2 = 8, k(8,12) = 0.5134171 ->
//          (20, 130, 30); red is shadowed by the F's top bar. Sum (110, 255, 255) ->
//          110*70/255 = 30.2 -> 30; 255 gives back the floor: 130, 240
TEST(HandDerived, TinyF) {
    expect_scene_renders_as(
        "tiny_f",
        image_of(7, 5,
                 {
                     {230, 18, 9}, {218, 17, 8}, {210, 40, 24}, {56, 59, 133}, {45, 69, 148}, {33, 67, 127}, {20, 55, 82},
                     {218, 17, 8}, {221, 29, 19}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {26, 94, 135},
                     {187, 15, 7}, {196, 29, 20}, {0, 0, 0}, {60, 114, 240}, {30, 130, 240}, {28, 130, 239}, {20, 128, 161},
                     {146, 11, 5}, {156, 37, 18}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {26, 130, 218}, {20, 130, 155},
                     {102, 8, 4}, {101, 22, 5}, {0, 0, 0}, {15, 91, 129}, {20, 128, 161}, {20, 130, 155}, {17, 130, 119},
                 }));
}

// 6x4: light A (white, s=10) stands on the wall pixel (1, 1); light B (255, 140, 0),
// s=4, at (5, 3); walls at (1, 1), (3, 2) and (4, 2) (the last (3, 3, 3), solid by
// rule 1). Floor (240, 200, 90) for y < 2, (90, 200, 240) below.
//   (1,1): a wall: black, although a light stands on it (rule 5).
//   (0,1): A adjacent, k(1,10) = 0.9048374 -> 230 (white); B: k(29,4) -> 0. 230*240/255
//          = 216.5 -> 216, 230*200/255 = 180.4 -> 180, 230*90/255 = 81.2 -> 81
//   (4,3): A: k(13,10) = 0.2725318 -> (69, 69, 69), visible because A's own cell is
//          never tested and the wall at (3, 2) is next to (4, 3); B adjacent:
//          k(1,4) = 0.7788008 -> (198, 109, 0); sum (267 -> 255, 178, 69) -> 90, 139, 64
//   (5,1): A: k(16,10) = 0.2018965 -> 51; B: straight up through (5, 2), next to (5, 1):
//          k(4,4) = 0.3678794 -> (93, 51, 0); sum (144, 102, 51) -> 135, 80, 18
// The rest from the independent Python model (tools/draw_scenes dump light_on_obstacle).
TEST(HandDerived, LightOnAnObstacle) {
    expect_scene_renders_as(
        "light_on_obstacle",
        image_of(6, 4,
                 {
                     {195, 163, 73}, {216, 180, 81}, {195, 163, 73}, {144, 120, 54}, {106, 81, 32}, {67, 47, 16},
                     {216, 180, 81}, {0, 0, 0}, {216, 180, 81}, {192, 147, 60}, {165, 112, 36}, {135, 80, 18},
                     {73, 163, 195}, {82, 181, 216}, {80, 171, 195}, {0, 0, 0}, {0, 0, 0}, {86, 121, 43},
                     {54, 120, 144}, {61, 134, 160}, {63, 131, 144}, {73, 129, 107}, {90, 139, 64}, {90, 109, 0},
                 }));
}

// --------------------------------------------------------- properties by hand

// No lights: no pixel receives anything, so every pixel is black (rule 9 with an
// empty sum, rule 5 for walls).
TEST(HandDerived, ZeroLightsIsAllBlack) {
    const Case c = load_case("zero_lights");
    ASSERT_TRUE(c.lights.empty());
    expect_scene_renders_as("zero_lights", Image(c.scene.width(), c.scene.height(), kBlack));
}

// 24 white lights of strength 5000 in a 40x30 scene: every open pixel sees enough of
// them to sum to 255 in every channel, and rule 4 with i = 255 returns the floor
// value exactly (255/255 = 1, s * 1 = s, s/255 * 255 rounds back to s for every s,
// checked over 0..255 in float), so the render is the scene with walls black.
TEST(HandDerived, SaturatedLightsShowTheFloor) {
    const Case c = load_case("saturated");
    ASSERT_EQ(c.lights.size(), 24u);
    Image expected = c.scene;
    for (Color& p : expected.pixels()) {
        if (is_obstacle(p)) p = kBlack;
    }
    expect_scene_renders_as("saturated", expected);
}

// Four pillars placed mirror-symmetrically around one light on the centre pixel of a
// uniform floor: the render is symmetric left-right and top-bottom (the squared
// distances are, and the Python model of the walk gives mirror-symmetric shadows).
TEST(HandDerived, PillarShadowsAreMirrorSymmetric) {
    const Case c = load_case("pillar");
    ASSERT_EQ(c.lights.size(), 1u);
    ASSERT_EQ(c.lights[0].position, (PixelLocation{c.scene.width() / 2, c.scene.height() / 2}));
    ASSERT_EQ(c.scene.width() % 2, 1);
    ASSERT_EQ(c.scene.height() % 2, 1);
    const Image reference = read_png(reference_png("pillar").string());
    const int w = reference.width(), h = reference.height();
    int black = 0;
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            EXPECT_EQ(reference.at(x, y), reference.at(w - 1 - x, y)) << "left-right at (" << x << ", " << y << ")";
            EXPECT_EQ(reference.at(x, y), reference.at(x, h - 1 - y)) << "top-bottom at (" << x << ", " << y << ")";
            black += reference.at(x, y) == kBlack ? 1 : 0;
        }
    }
    // The 4 pillars (36 pixels) plus their shadows, which reach the corners.
    EXPECT_GT(black, 36);
    EXPECT_EQ(reference.at(0, 0), kBlack);
}

// A light at (8, 14), white, s=400, and a wall from y = 6 to 24: one pixel thick at
// x = 20 in wall_1px, two (x = 20, 21) in wall_2px. Along row 14 the walk visits
// x = 9, 10, ...:
//   wall_1px (21,14): the walk reaches x = 20, solid but next to x = 21: arrived, lit
//     (the course quirk). k(169,400) = 0.6554 -> 255k = 167.1 -> 167; floor (154, 168,
//     171) -> 167*154/255 = 100.9 -> 100, 110.02 -> 110, 111.99 -> 111
//   wall_1px (22,14): x = 20 is two away from 22 and solid: shadow, black
//   wall_2px (22,14): x = 20 is solid and two away: shadow, black (no leak)
//   both (19,14): in front of the wall, lit: k(121,400) = 0.739 -> 188; floor
//     (161, 168, 162) -> 188*161/255 = 118.7 -> 118, 123.9 -> 123, 119.4 -> 119
TEST(HandDerived, OnePixelWallLeaksTwoPixelWallDoesNot) {
    const Image one = read_png(reference_png("wall_1px").string());
    const Image two = read_png(reference_png("wall_2px").string());
    EXPECT_EQ(one.at(21, 14), (Color{100, 110, 111}));
    EXPECT_EQ(one.at(22, 14), kBlack);
    EXPECT_EQ(two.at(22, 14), kBlack);
    EXPECT_EQ(one.at(19, 14), (Color{118, 123, 119}));
    EXPECT_EQ(two.at(19, 14), (Color{118, 123, 119}));
}

}  // namespace
}  // namespace raycaster
