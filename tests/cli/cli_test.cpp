// The CLI's promises (src/apps/raycaster_main.cpp), checked on the built binary
// run as a child process: for every error path the message, the exit code
// (0 success, 1 runtime or I/O failure, 2 usage or bad input) and that no output
// file (and no temporary file) was left; a render killed with SIGKILL leaves the
// earlier output byte for byte; memory and thread exhaustion (under a lowered
// `ulimit -v`) are reported, not crashed on.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "fuzz/png_bytes.hpp"
#include "raycaster/png.hpp"
#include "raycaster/version.hpp"
#include "test_support.hpp"

extern char** environ;

namespace raycaster {
namespace {

using testing::TempDir;
namespace fs = std::filesystem;
using testing::make_png;
using testing::PngColor;

// Sanitizer runtimes reserve terabytes of address space, so a `ulimit -v` test
// cannot run under them.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

const std::string kBinary = std::string(RAYCASTER_BINARY_DIR) + "/raycaster";

std::string read_file(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void write_file(const fs::path& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary);
    out << bytes;
}

struct Result {
    int exit_code = -1;  // -1 when killed by a signal
    int signal = 0;
    std::string out;
    std::string err;
};

// Starts `argv` with stdout and stderr going to files in `dir`; returns the pid.
pid_t spawn(const std::vector<std::string>& args, const TempDir& dir) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string out = dir / ".stdout", err = dir / ".stderr";
    posix_spawn_file_actions_addopen(&actions, 1, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&actions, 2, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    EXPECT_EQ(rc, 0) << "cannot start " << args[0];
    return rc == 0 ? pid : -1;
}

Result wait_for(pid_t pid, const TempDir& dir) {
    Result r;
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
    r.out = read_file(dir / ".stdout");
    r.err = read_file(dir / ".stderr");
    fs::remove(dir / ".stdout");
    fs::remove(dir / ".stderr");
    return r;
}

// Runs the CLI in `dir` (outputs are given as absolute paths) and waits for it.
Result run_cli(const std::vector<std::string>& args, const TempDir& dir) {
    std::vector<std::string> all{kBinary};
    all.insert(all.end(), args.begin(), args.end());
    return wait_for(spawn(all, dir), dir);
}

// Runs the CLI under `ulimit -v kib` (address space, KiB) through /bin/sh.
Result run_cli_limited(long kib, const std::vector<std::string>& args, const TempDir& dir) {
    std::vector<std::string> all{"/bin/sh", "-c", "ulimit -v " + std::to_string(kib) + " && exec \"$0\" \"$@\"",
                                 kBinary};
    all.insert(all.end(), args.begin(), args.end());
    return wait_for(spawn(all, dir), dir);
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A 12x8 scene, white with a dark wall at x = 6 (rows 2-5).
std::string small_scene_png() {
    std::vector<std::uint16_t> s;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 12; ++x) {
            const bool wall = x == 6 && y >= 2 && y <= 5;
            for (int c = 0; c < 3; ++c) s.push_back(wall ? 0 : 255);
        }
    return make_png(12, 8, 8, PngColor::rgb, s);
}

const char* kOneLight = R"({"lights": [{"x": 2, "y": 3, "color": [255, 200, 100], "strength": 40}]})";

// A folder holding scene.png and lights.json, with `out.png` as the output path.
struct Fixture {
    TempDir dir;
    std::string scene = dir / "scene.png";
    std::string lights = dir / "lights.json";
    std::string out = dir / "out.png";
    Fixture() {
        write_file(scene, small_scene_png());
        write_file(lights, kOneLight);
    }
    // The folder holds only the inputs: no output, no temporary file.
    void expect_nothing_written() const {
        EXPECT_EQ(dir.entries(), (std::vector<std::string>{"lights.json", "scene.png"}));
    }
};

// ---- Success ----------------------------------------------------------------------

TEST(Cli, RendersAndWritesOnlyTheOutput) {
    Fixture f;
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(contains(r.out, "wrote " + f.out + " (12x8 scene, 1 light, sequential engine, ")) << r.out;
    EXPECT_EQ(r.err, "");
    EXPECT_EQ(f.dir.entries(), (std::vector<std::string>{"lights.json", "out.png", "scene.png"}));
    const Image img = read_png(f.out);
    EXPECT_EQ(img.width(), 12);
    EXPECT_EQ(img.height(), 8);
    // The light (255, 200, 100), strength 40, at (2, 3); the scene is white, so
    // shading keeps the light (rule 4 is floor(i * 255 / 255) = i).
    EXPECT_EQ(img.at(6, 3), (Color{0, 0, 0}));  // the wall is solid: black
    // Its own pixel: d^2 = 0, k = 1: (255, 200, 100).
    EXPECT_EQ(img.at(2, 3), (Color{255, 200, 100}));
    // (3, 3): d^2 = 1, k = float(exp(-1/40)) = 0.97530991; 255 k = 248.70, 200 k =
    // 195.06, 100 k = 97.53, truncated: (248, 195, 97).
    EXPECT_EQ(img.at(3, 3), (Color{248, 195, 97}));
    // (8, 3): the walk along row 3 tests cells x = 3..6 (up to P's 3x3 block) and
    // meets the wall at (6, 3): shadow, black.
    EXPECT_EQ(img.at(8, 3), (Color{0, 0, 0}));
}

TEST(Cli, HelpExitsZero) {
    TempDir dir;
    const Result r = run_cli({"--help"}, dir);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_TRUE(contains(r.out, "--max-pixels")) << r.out;
    EXPECT_TRUE(contains(r.out, "Exit codes: 0 success, 1 runtime or I/O failure")) << r.out;
    EXPECT_TRUE(dir.entries().empty());
}

TEST(Cli, VersionIsTheProjectVersion) {
    TempDir dir;
    const Result r = run_cli({"--version"}, dir);
    EXPECT_EQ(r.exit_code, 0);
    EXPECT_EQ(r.out, "raycaster " RAYCASTER_VERSION "\n");
    EXPECT_TRUE(dir.entries().empty());
}

// The magic bytes that open each format (their specifications): PNG's 8-byte
// signature, BMP's "BM", JPEG's SOI marker FF D8 FF; a TGA file has no magic at
// its start, but byte 2 is the image type (10: run-length encoded true colour).
TEST(CliFormats, TheExtensionPicksTheFormatWhateverItsCase) {
    Fixture f;
    struct Case {
        const char* name;
        std::string magic;
        std::size_t at;
    };
    const Case cases[] = {
        {"a.png", std::string("\x89PNG\r\n\x1a\n", 8), 0}, {"b.PNG", std::string("\x89PNG", 4), 0},
        {"c.bmp", "BM", 0},  {"d.Bmp", "BM", 0},  {"e.tga", std::string("\x0a", 1), 2},
        {"f.TGA", std::string("\x0a", 1), 2}, {"g.jpg", "\xff\xd8\xff", 0}, {"h.JPEG", "\xff\xd8\xff", 0},
    };
    std::vector<std::string> expected_entries{"lights.json", "scene.png"};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const std::string out = f.dir / c.name;
        const Result r = run_cli({f.scene, "--lights", f.lights, "-o", out}, f.dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string bytes = read_file(out);
        ASSERT_GE(bytes.size(), c.at + c.magic.size());
        EXPECT_EQ(bytes.substr(c.at, c.magic.size()), c.magic);
        expected_entries.push_back(c.name);
    }
    std::sort(expected_entries.begin(), expected_entries.end());
    EXPECT_EQ(f.dir.entries(), expected_entries);  // no temporary file left
    // The PNG is the render itself, bit for bit: the wall black, the light's own
    // pixel (2, 3) lit at full strength by (255, 200, 100) on white.
    const Image png = read_png(f.dir / "a.png");
    EXPECT_EQ(png.at(6, 3), (Color{0, 0, 0}));
    EXPECT_EQ(png.at(2, 3), (Color{255, 200, 100}));
    // 24-bit BMP: 54-byte header, rows padded to 4 bytes (12 * 3 = 36), 8 rows.
    EXPECT_EQ(read_file(f.dir / "c.bmp").size(), 54u + 36u * 8u);
}

TEST(CliFormats, AnUnknownExtensionIsAUsageErrorNamingIt) {
    Fixture f;
    const std::pair<const char*, std::string> cases[] = {
        {"out.gif", "unknown output extension '.gif' (expected .png, .bmp, .tga, .jpg or .jpeg)"},
        {"out.PNGX", "unknown output extension '.PNGX' (expected .png, .bmp, .tga, .jpg or .jpeg)"},
        {"out", "the output has no extension (expected .png, .bmp, .tga, .jpg or .jpeg)"},
        {".png", "the output has no extension (expected .png, .bmp, .tga, .jpg or .jpeg)"},
    };
    for (const auto& [name, message] : cases) {
        SCOPED_TRACE(name);
        const std::string out = f.dir / name;
        const Result r = run_cli({f.scene, "--lights", f.lights, "-o", out}, f.dir);
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_EQ(r.err, "raycaster: error: --output " + out + ": " + message + "\nRun with --help for more information.\n");
        f.expect_nothing_written();
    }
}

TEST(CliStats, ShowWhereTheWholeRunsTimeWent) {
    Fixture f;
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--stats"}, f.dir);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const char* line : {"decode seconds     ", "render seconds     ", "  prepare seconds  ", "  light seconds    ",
                             "  shade seconds    ", "write seconds      "}) {
        EXPECT_TRUE(contains(r.err, std::string("\n") + line) || r.err.rfind(line, 0) == 0) << line << "\n" << r.err;
    }
}

// A render of about two seconds (400x400 open scene, one strong light, every pair
// walked): stderr is a file here, so no bar unless --progress forces one. The
// bar is erased at the end (a carriage return, blanks, a carriage return).
TEST(CliProgress, ABarOnlyWhenForcedOutsideATerminal) {
    TempDir dir;
    const std::string scene = dir / "open.png", out = dir / "out.png";
    write_file(scene, make_png(400, 400, 8, PngColor::grey, std::vector<std::uint16_t>(400 * 400, 255)));
    const std::vector<std::string> args{scene, "--light", "3,390,1e6", "-o", out, "--no-prune"};
    std::vector<std::string> forced = args;
    forced.push_back("--progress");
    const auto t0 = std::chrono::steady_clock::now();
    const Result bar = run_cli(forced, dir);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_EQ(bar.exit_code, 0) << bar.err;
    if (seconds < 1.5) GTEST_SKIP() << "the render took " << seconds << " s: too fast to show a bar";
    EXPECT_TRUE(contains(bar.err, "\rrendering [")) << bar.err;
    EXPECT_TRUE(contains(bar.err, "%")) << bar.err;
    EXPECT_EQ(bar.err.back(), '\r') << bar.err;
    const std::string with_bar = read_file(out);
    std::vector<std::string> quiet = args;
    quiet.push_back("--no-progress");
    const Result none = run_cli(quiet, dir);
    ASSERT_EQ(none.exit_code, 0) << none.err;
    EXPECT_EQ(none.err, "");
    EXPECT_EQ(read_file(out), with_bar);
}

// ---- Usage errors: exit 2 -------------------------------------------------------------

TEST(CliUsage, UnknownFlag) {
    Fixture f;
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--bogus"}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, "The following argument was not expected: --bogus")) << r.err;
    f.expect_nothing_written();
}

TEST(CliUsage, MisspelledEngine) {
    Fixture f;
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--engine", "colums"}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, "--engine: colums not in {sequential,lights,columns}")) << r.err;
    f.expect_nothing_written();
}

TEST(CliUsage, ThreadsMustBeAPositiveInteger) {
    Fixture f;
    const std::pair<const char*, const char*> cases[] = {
        {"0", "--threads must be at least 1, got '0'"},
        {"000", "--threads must be at least 1, got '000'"},
        {"-3", "--threads must be a positive integer, got '-3'"},
        {"two", "--threads must be a positive integer, got 'two'"},
        {"2.5", "--threads must be a positive integer, got '2.5'"},
        {"", "--threads must be a positive integer, got ''"},
    };
    for (auto [value, message] : cases) {
        SCOPED_TRACE(std::string("--threads '") + value + "'");
        const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--threads", value}, f.dir);
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_TRUE(contains(r.err, std::string("raycaster: error: ") + message)) << r.err;
        f.expect_nothing_written();
    }
}

TEST(CliUsage, ColumnChunkIsZeroOrAPositiveInteger) {
    Fixture f;
    for (const char* value : {"-1", "x", "", "1.5"}) {
        SCOPED_TRACE(std::string("--column-chunk '") + value + "'");
        const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--column-chunk", value}, f.dir);
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_TRUE(contains(r.err, std::string("raycaster: error: --column-chunk must be 0 or a positive integer, "
                                                "got '") + value + "'"))
            << r.err;
        f.expect_nothing_written();
    }
    // 0 (one block per thread), 1 and a chunk wider than the scene all give the same image.
    std::string first;
    for (const char* value : {"0", "+0", "1", "64", "99999999999999999999"}) {
        SCOPED_TRACE(std::string("--column-chunk '") + value + "'");
        const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--engine", "columns", "--threads", "3",
                                  "--column-chunk", value},
                                 f.dir);
        ASSERT_EQ(r.exit_code, 0) << r.err;
        const std::string bytes = read_file(f.out);
        if (first.empty()) first = bytes;
        EXPECT_EQ(bytes, first);
    }
    // The value reaches the engine: on the 12-pixel-wide fixture, chunks of 5 columns
    // make 3 pieces, so at most 3 of 16 threads start; blocks use one per column.
    const auto threads_with = [&](const char* chunk) {
        const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--engine", "columns", "--threads", "16",
                                  "--column-chunk", chunk, "--stats"},
                                 f.dir);
        EXPECT_EQ(r.exit_code, 0) << r.err;
        return r.err;
    };
    EXPECT_TRUE(contains(threads_with("5"), "threads            3\n"));
    EXPECT_TRUE(contains(threads_with("0"), "threads            12\n"));
}

TEST(CliUsage, MaxPixelsMustBeAPositiveInteger) {
    Fixture f;
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--max-pixels", "0"}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, "raycaster: error: --max-pixels must be at least 1, got '0'")) << r.err;
    f.expect_nothing_written();
}

TEST(CliUsage, EmptyOutputPathAndExtraPositional) {
    Fixture f;
    Result r = run_cli({f.scene, "--lights", f.lights, "-o", ""}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, "raycaster: error: --output must not be empty")) << r.err;
    r = run_cli({f.scene, f.scene, "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, "The following argument was not expected: " + f.scene)) << r.err;
    f.expect_nothing_written();
}

TEST(CliThreads, AHugeCountIsAMaximumCappedAt1024) {
    // 1100 columns, so the columns engine could use 1100 threads; the CLI caps the
    // request (a number far beyond any integer type) at 1024.
    TempDir dir;
    const std::string scene = dir / "wide.png", out = dir / "out.png";
    write_file(scene, make_png(1100, 1, 8, PngColor::grey, std::vector<std::uint16_t>(1100, 200)));
    const Result r = run_cli({scene, "--light", "5,0,10", "-o", out, "--engine", "columns", "--threads",
                              "123456789012345678901234567890", "--stats"},
                             dir);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(contains(r.err, "threads            1024\n")) << r.err;
    // The lights engine uses at most one thread per light: 1 here.
    const Result one = run_cli({scene, "--light", "5,0,10", "-o", out, "--engine", "lights", "--threads", "500",
                                "--stats"},
                               dir);
    EXPECT_EQ(one.exit_code, 0) << one.err;
    EXPECT_TRUE(contains(one.err, "threads            1\n")) << one.err;
}

// ---- Bad input: exit 2 ----------------------------------------------------------------

TEST(CliInput, MissingSceneFile) {
    Fixture f;
    const std::string missing = f.dir / "missing.png";
    const Result r = run_cli({missing, "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "raycaster: error: " + missing + ": no such file\n");
    f.expect_nothing_written();
}

TEST(CliInput, SceneIsADirectory) {
    Fixture f;
    fs::create_directory(f.dir / "adir");
    const Result r = run_cli({f.dir / "adir", "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "raycaster: error: " + (f.dir / "adir") + ": is a directory, not a PNG file\n");
    fs::remove(f.dir / "adir");
    f.expect_nothing_written();
}

TEST(CliInput, CorruptAndTruncatedScenes) {
    Fixture f;
    const std::string bad = f.dir / "bad.png";
    write_file(bad, "this is not a PNG");
    Result r = run_cli({bad, "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "raycaster: error: " + bad + ": not a PNG file (the PNG signature is missing)\n");

    const std::string png = small_scene_png();
    write_file(bad, png.substr(0, png.size() / 2));
    r = run_cli({bad, "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    // 12x8 RGB: signature (8) + IHDR (25) + IDAT (12 + zlib: 2 + 5 + 8 * 37 + 4 = 307)
    // + IEND (12) = 364 bytes; cut after 182, IDAT (at byte 33) has 149 of its 319.
    ASSERT_EQ(png.size(), 364u);
    EXPECT_EQ(r.err, "raycaster: error: " + bad +
                         ": truncated PNG file (chunk IDAT at byte 33 needs 319 bytes, 149 remain)\n");

    // Complete chunks, but the image data is not a zlib stream: the decoder's own
    // reason follows "cannot decode PNG: ".
    write_file(bad, testing::kPngSignature +
                        testing::png_chunk("IHDR", testing::ihdr_data(12, 8, 8, PngColor::rgb)) +
                        testing::png_chunk("IDAT", "not zlib data") + testing::png_chunk("IEND", ""));
    r = run_cli({bad, "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    // stb_image reads the zlib header from the first two bytes, 'n' 'o': CMF * 256 +
    // FLG = 110 * 256 + 111 = 28271, and 28271 % 31 = 30, not 0: a bad zlib header, which libspng
    // reports as an IDAT stream error.
    EXPECT_EQ(r.err, "raycaster: error: " + bad + ": cannot decode PNG: IDAT stream error\n");
    fs::remove(bad);
    f.expect_nothing_written();
}

TEST(CliInput, SceneAboveThePixelLimit) {
    Fixture f;
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--max-pixels", "95"}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "raycaster: error: " + f.scene + ": image is 12x8 = 96 pixels, above the limit of 95\n");
    f.expect_nothing_written();
    // 96 is allowed.
    const Result ok = run_cli({f.scene, "--lights", f.lights, "-o", f.out, "--max-pixels", "96"}, f.dir);
    EXPECT_EQ(ok.exit_code, 0) << ok.err;
}

TEST(CliInput, LightsFileProblems) {
    Fixture f;
    const std::string lights = f.dir / "l.json";
    struct Case {
        const char* json;
        std::string message;  // after "raycaster: error: <lights file>: "
    };
    const Case cases[] = {
        {"{\"lights\": [", "not valid JSON: "},
        {"[1, 2]", "expected an object {\"lights\": [...]}, got an array of 2 element(s)"},
        {R"({"lights": [{"x": 12, "y": 0, "color": [1, 2, 3], "strength": 5}]})",
         "light 0: x = 12 is outside the image (0 <= x < 12)"},
        {R"({"lights": [{"x": 1, "y": 1, "color": [1, 2, 3], "strength": 5},
                        {"x": 1, "y": 8, "color": [1, 2, 3], "strength": 5}]})",
         "light 1: y = 8 is outside the image (0 <= y < 8)"},
        {R"({"lights": [{"x": 1, "y": 1, "color": [1, 2, 3], "strenght": 5}]})",
         "light 0: unknown key \"strenght\" (expected x, y, color, strength, radius)"},
        {R"({"lights": [{"x": 1.5, "y": 1, "color": [1, 2, 3], "strength": 5}]})",
         "light 0: \"x\" must be an integer pixel index, got 1.5"},
        {R"({"lights": [{"x": 1, "y": 1, "color": [1, 2, 3], "strength": -5}]})",
         "light 0: \"strength\" must be finite and > 0, got -5"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.json);
        write_file(lights, c.json);
        const Result r = run_cli({f.scene, "--lights", lights, "-o", f.out}, f.dir);
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_TRUE(contains(r.err, "raycaster: error: " + lights + ": " + c.message)) << r.err;
    }
    fs::remove(lights);
    f.expect_nothing_written();
}

TEST(CliInput, LightsFileMissingOrADirectory) {
    Fixture f;
    const std::string missing = f.dir / "missing.json";
    Result r = run_cli({f.scene, "--lights", missing, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "raycaster: error: " + missing + ": no such file\n");
    fs::create_directory(f.dir / "ldir");
    r = run_cli({f.scene, "--lights", f.dir / "ldir", "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "raycaster: error: " + (f.dir / "ldir") + ": is a directory, not a lights file\n");
    fs::remove(f.dir / "ldir");
    f.expect_nothing_written();
}

TEST(CliInput, BadLightOptions) {
    Fixture f;
    const std::pair<const char*, const char*> cases[] = {
        {"1,2", "--light '1,2': expected X,Y,STRENGTH[,#RRGGBB]"},
        {"12,0,5", "--light '12,0,5': light 0: x = 12 is outside the image (0 <= x < 12)"},
        {"0,-1,5", "--light '0,-1,5': light 0: y = -1 is outside the image (0 <= y < 8)"},
        {"0,99999999999,5", "--light '0,99999999999,5': light 0: y = 2147483647 is outside the image (0 <= y < 8)"},
        {"0,x,5", "--light '0,x,5': Y must be an integer, got 'x'"},
        {"0,0,0", "--light '0,0,0': light 0: strength must be finite and > 0, got 0"},
        {"0,0,x", "--light '0,0,x': STRENGTH must be a number, got 'x'"},
        {"0,0, 5", "--light '0,0, 5': STRENGTH must be a number, got ' 5'"},
        {"0,0,inf", "--light '0,0,inf': light 0: strength must be finite and > 0, got inf"},
        {"0,0,5,#12345", "--light '0,0,5,#12345': colour '#12345' is not of the form #rrggbb"},
    };
    for (auto [value, message] : cases) {
        SCOPED_TRACE(value);
        const Result r = run_cli({f.scene, "--light", value, "-o", f.out}, f.dir);
        EXPECT_EQ(r.exit_code, 2);
        EXPECT_EQ(r.err, std::string("raycaster: error: ") + message + "\n");
    }
    f.expect_nothing_written();
}

TEST(CliInput, SceneWithoutLights) {
    Fixture f;
    const Result r = run_cli({f.scene, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(contains(r.err, "raycaster: error: no lights given for " + f.scene)) << r.err;
    f.expect_nothing_written();
}

TEST(CliInput, BadInputLeavesAnEarlierOutputUntouched) {
    Fixture f;
    write_file(f.out, "earlier output");
    write_file(f.lights, "{}");
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.out}, f.dir);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_EQ(r.err, "raycaster: error: " + f.lights + ": the \"lights\" array is missing\n");
    EXPECT_EQ(read_file(f.out), "earlier output");
    EXPECT_EQ(f.dir.entries(), (std::vector<std::string>{"lights.json", "out.png", "scene.png"}));
}

// ---- Output failures: exit 1 ----------------------------------------------------------

TEST(CliOutput, MissingDirectory) {
    Fixture f;
    const std::string out = f.dir / "nodir/out.png";
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", out}, f.dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "raycaster: error: " + out + ": cannot write the output: directory '" + (f.dir / "nodir") +
                         "' does not exist\n");
    f.expect_nothing_written();
}

TEST(CliOutput, OutputIsADirectory) {
    Fixture f;
    // A directory with an image's name (the extension is checked first).
    fs::create_directories(f.dir.path() / "odir.png" / "keep");
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", f.dir / "odir.png"}, f.dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "raycaster: error: " + (f.dir / "odir.png") + ": cannot write the output: it is a directory\n");
    EXPECT_TRUE(fs::is_directory(f.dir.path() / "odir.png" / "keep"));
    fs::remove_all(f.dir / "odir.png");
    f.expect_nothing_written();
}

TEST(CliOutput, UnwritableDirectory) {
    if (::geteuid() == 0) GTEST_SKIP() << "running as root: directory permissions do not stop writes";
    Fixture f;
    const fs::path locked = f.dir.path() / "locked";
    fs::create_directory(locked);
    fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec);
    const std::string out = (locked / "out.png").string();
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", out}, f.dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_EQ(r.err, "raycaster: error: " + out + ": cannot write the output into '" + locked.string() +
                         "': Permission denied\n");
    fs::permissions(locked, fs::perms::owner_all);
    EXPECT_TRUE(fs::is_empty(locked));
}

TEST(CliOutput, UnwritableFileSystem) {
    // /proc accepts no new files, not even from root.
    if (!fs::is_directory("/proc/self")) GTEST_SKIP() << "no /proc";
    Fixture f;
    const Result r = run_cli({f.scene, "--lights", f.lights, "-o", "/proc/raycaster_test.png"}, f.dir);
    EXPECT_EQ(r.exit_code, 1);
    EXPECT_TRUE(contains(r.err, "raycaster: error: /proc/raycaster_test.png: ")) << r.err;
    EXPECT_FALSE(fs::exists("/proc/raycaster_test.png"));
    f.expect_nothing_written();
}

// ---- Killed renders ---------------------------------------------------------------------

TEST(CliKill, SigkillMidRenderLeavesTheEarlierOutputIntact) {
    // A 400x400 open scene, 6 strong lights, --no-prune: every (pixel, light) pair
    // walks: 14 s in a Release build (24 such lights: 51 s); the
    // kill comes 0.5 s after the start, mid-render.
    TempDir dir;
    const std::string scene = dir / "big.png", lights = dir / "lights.json", out = dir / "out.png";
    write_file(scene, make_png(400, 400, 8, PngColor::grey, std::vector<std::uint16_t>(400 * 400, 255)));
    std::string json = R"({"lights": [)";
    for (int i = 0; i < 6; ++i) {
        json += (i ? "," : "") + std::string(R"({"x": )") + std::to_string(i * 64) + R"(, "y": )" +
                std::to_string(399 - i * 64) + R"(, "color": "#102030", "strength": 1e6})";
    }
    write_file(lights, json + "]}");
    const std::string earlier = make_png(3, 1, 8, PngColor::rgb, {1, 2, 3, 4, 5, 6, 7, 8, 9});
    write_file(out, earlier);

    const pid_t pid = spawn({kBinary, scene, "--lights", lights, "-o", out, "--no-prune"}, dir);
    ASSERT_GT(pid, 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    const Result r = wait_for(pid, dir);
    ASSERT_EQ(r.signal, SIGKILL) << "the render ended (exit " << r.exit_code
                                 << ") before it was killed: make the scene slower. stderr: " << r.err;
    EXPECT_EQ(read_file(out), earlier);
    EXPECT_EQ(dir.entries(), (std::vector<std::string>{"big.png", "lights.json", "out.png"}));
}

// ---- Exhaustion under a lowered address-space limit ------------------------------------

TEST(CliExhaustion, OutOfMemoryIsReportedWithExit1) {
    if (kSanitized) GTEST_SKIP() << "sanitizer runtimes need more address space than ulimit -v allows";
    // A 3000 x 3000 scene (9 million pixels, far below the default limit) run
    // under address-space limits from 16 MiB up in steps of 8 MiB until one
    // suffices (a Release build: 1.7 s and 119 MB peak resident, unlimited).
    // Every run below that fails cleanly: exit 1, an out-of-memory message, no
    // output. The low limits fail while the scene is read and decoded, the
    // higher ones while it renders or its PNG is encoded: both paths are seen.
    TempDir dir;
    const std::string scene = dir / "huge.png", out = dir / "out.png";
    write_file(scene, make_png(3000, 3000, 8, PngColor::grey, std::vector<std::uint16_t>(3000 * 3000, 255)));
    bool reading = false, rendering = false, succeeded = false;
    for (long mib = 16; mib <= 1024 && !succeeded; mib += 8) {
        SCOPED_TRACE("ulimit -v " + std::to_string(mib) + " MiB");
        const Result r = run_cli_limited(mib * 1024, {scene, "--light", "1,1,100", "-o", out}, dir);
        if (r.exit_code == 0) {
            succeeded = true;
            break;
        }
        EXPECT_EQ(r.exit_code, 1) << r.err;
        const bool read_msg = r.err == "raycaster: error: out of memory while reading " + scene +
                                           " (try a smaller scene, or lower --max-pixels to refuse such scenes "
                                           "up front)\n";
        const bool render_msg = r.err == "raycaster: error: out of memory rendering or writing the 3000x3000 "
                                         "scene, 1 light; nothing was written to " + out + "\n";
        EXPECT_TRUE(read_msg || render_msg) << r.err;
        reading = reading || read_msg;
        rendering = rendering || render_msg;
        EXPECT_EQ(dir.entries(), std::vector<std::string>{"huge.png"});
    }
    EXPECT_TRUE(succeeded) << "no limit up to 1 GiB was enough";
    EXPECT_TRUE(reading) << "no limit ran out of memory while reading";
    EXPECT_TRUE(rendering) << "no limit ran out of memory while rendering";
}

TEST(CliExhaustion, ThreadStartFailureIsReportedWithExit1) {
    if (kSanitized) GTEST_SKIP() << "sanitizer runtimes need more address space than ulimit -v allows";
    // 1024 threads on a 1100-column scene want 8 GiB of stacks (8 MiB each by
    // default); with 512 MiB of address space some cannot start. The started ones
    // must be joined and the failure reported.
    TempDir dir;
    const std::string scene = dir / "wide.png", out = dir / "out.png";
    write_file(scene, make_png(1100, 1, 8, PngColor::grey, std::vector<std::uint16_t>(1100, 200)));
    const Result r = run_cli_limited(512 * 1024, {scene, "--light", "5,0,10", "-o", out, "--engine", "columns",
                                                  "--threads", "1024"},
                                     dir);
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "raycaster: error: could not start thread ")) << r.err;
    EXPECT_TRUE(contains(r.err, "; nothing was written to " + out)) << r.err;
    EXPECT_EQ(dir.entries(), std::vector<std::string>{"wide.png"});
}

}  // namespace
}  // namespace raycaster
