// raycaster: the command-line face of the library.
//
// Exit codes:
//   0  success: the render was written to the output file.
//   1  runtime or I/O failure: the output cannot be written (missing or
//      unwritable directory, a directory in the way, a full disk), memory ran out,
//      a thread could not be started.
//   2  bad usage or bad input: unknown option, misspelled engine, --threads or
//      --max-pixels not a positive integer, a scene or lights file that is missing,
//      unreadable, a directory, corrupt, too large or out of range.
// On any failure the output file is left as it was (new output goes to a
// temporary file beside it and is renamed into place only once complete), and
// nothing else is left behind; SIGINT, SIGTERM, SIGHUP and SIGQUIT are held
// back during the write, so an interrupted run leaves no temporary file either.
// A run killed with SIGKILL leaves the earlier output intact.
//
// Output: the format follows the extension of -o, case-insensitively: .png
// (libdeflate level kPngLevel), .bmp, .tga, .jpg or .jpeg (JPEG quality
// kJpegQuality, lossy); any other extension, or none, is a usage error (exit 2)
// found before the scene is read.
//
// Progress: a render still running after a second draws a progress bar on
// stderr when stderr is a terminal (never into a pipe or a log file);
// --progress and --no-progress force it on or off.
//
// Limits: a scene may have at most --max-pixels pixels (default 64 Mi = 8192 x
// 8192), checked from the PNG header before decoding. --threads is a maximum:
// the engines use at most one thread per light (lights) or per column (columns),
// and the CLI never asks for more than kMaxThreads (1024), whatever the number
// given, so a huge value is capped rather than refused.
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <new>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/default_scene.hpp"
#include "apps/numbers.hpp"
#include "raycaster/png.hpp"
#include "raycaster/quality.hpp"
#include "raycaster/render.hpp"
#include "raycaster/version.hpp"

namespace {

using namespace raycaster;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// The most threads the CLI lets an engine start. Far above any useful count on
// today's machines (the engines gain nothing beyond the core count), and low
// enough that the thread stacks (8 MiB of address space each by default) fit.
constexpr long kMaxThreads = 1024;

// A usage error found after CLI11 has parsed the options (exit 2).
struct UsageError : std::invalid_argument {
    using std::invalid_argument::invalid_argument;
};

// A decimal integer (apps::parse_decimal: an optional '+', digits), at least 1 (or
// 0 too, with zero_allowed); values above `cap` become `cap` (digits beyond what
// 64 bits hold included), so "a maximum of 10^30 threads" means "as many as can
// be used". Throws UsageError naming the option and the text otherwise.
long parse_count(const std::string& text, const char* option, bool zero_allowed, long cap) {
    const std::optional<std::uint64_t> v = apps::parse_decimal(text, static_cast<std::uint64_t>(cap), apps::Above::cap);
    if (!v) {
        throw UsageError(std::string(option) + (zero_allowed ? " must be 0 or a positive integer, got '"
                                                             : " must be a positive integer, got '") +
                         text + "'");
    }
    if (*v == 0 && !zero_allowed) throw UsageError(std::string(option) + " must be at least 1, got '" + text + "'");
    return static_cast<long>(*v);
}

// "X,Y,STRENGTH[,#RRGGBB]", checked against the scene it lights by the library's
// validate_lights.
Light parse_light_option(const std::string& text, const Image& scene) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
    const std::string source = "--light '" + text + "'";
    const std::string prefix = source + ": ";
    if (parts.size() != 3 && parts.size() != 4) {
        throw std::invalid_argument(prefix + "expected X,Y,STRENGTH[,#RRGGBB]");
    }
    // An integer, negative ones included (they lie outside any image); beyond an
    // int, the largest int (outside too).
    auto coordinate = [&](const std::string& s, const char* field) {
        const bool negative = !s.empty() && s[0] == '-';
        const std::string_view digits = std::string_view(s).substr(negative ? 1 : 0);
        const std::optional<std::uint64_t> v =
            digits.empty() || digits[0] == '+'
                ? std::nullopt
                : apps::parse_decimal(digits, std::numeric_limits<int>::max(), apps::Above::cap);
        if (!v) throw std::invalid_argument(prefix + field + " must be an integer, got '" + s + "'");
        return negative ? -static_cast<int>(*v) : static_cast<int>(*v);
    };
    Light light;
    light.position.x = coordinate(parts[0], "X");
    light.position.y = coordinate(parts[1], "Y");
    const std::optional<double> strength = apps::parse_real(parts[2]);
    if (!strength) throw std::invalid_argument(prefix + "STRENGTH must be a number, got '" + parts[2] + "'");
    light.strength = *strength;
    if (parts.size() == 4) {
        try {
            light.color = parse_hex_color(parts[3]);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(prefix + e.what());
        }
    }
    validate_lights({light}, scene, source);
    return light;
}

// Holds back SIGINT, SIGTERM, SIGHUP and SIGQUIT while it lives. Around the
// write: a Ctrl-C that arrives while the temporary file exists takes effect
// once it has been renamed into place or removed, so an interrupted run never
// leaves a temporary file behind. (SIGKILL cannot be held back; a kill -9 in
// that window of milliseconds leaves "<output>.tmp.XXXXXX".)
class DeferTerminationSignals {
public:
    DeferTerminationSignals() {
        sigset_t set;
        sigemptyset(&set);
        for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaddset(&set, sig);
        pthread_sigmask(SIG_BLOCK, &set, &old_);
    }
    ~DeferTerminationSignals() { pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
    DeferTerminationSignals(const DeferTerminationSignals&) = delete;
    DeferTerminationSignals& operator=(const DeferTerminationSignals&) = delete;

private:
    sigset_t old_;
};

// Checks, before a possibly long render, that the output can be created:
// its directory exists and is writable, and no directory has its name. The
// write itself still reports every failure; this only fails early.
// Throws std::runtime_error naming the path (exit 1).
void check_output_path(const std::string& output) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(output, ec)) throw std::runtime_error(output + ": cannot write the output: it is a directory");
    fs::path dir = fs::path(output).parent_path();
    if (dir.empty()) dir = ".";
    if (!fs::is_directory(dir, ec)) {
        throw std::runtime_error(output + ": cannot write the output: directory '" + dir.string() +
                                 "' does not exist");
    }
    if (::access(dir.c_str(), W_OK | X_OK) != 0) {
        throw std::runtime_error(output + ": cannot write the output into '" + dir.string() +
                                 "': " + std::strerror(errno));
    }
}

// The progress bar: drawn on stderr once a render has run for kProgressDelay,
// redrawn at most every kProgressRedraw, erased when the render ends. The
// engines call update() one call at a time (RenderOptions::progress).
class ProgressBar {
public:
    static constexpr std::chrono::milliseconds kProgressDelay{1000}, kProgressRedraw{100};
    static constexpr int kWidth = 40;

    void update(double fraction) {
        const auto now = clock::now();
        if (now - start_ < kProgressDelay || (drawn_ && now - last_ < kProgressRedraw)) return;
        last_ = now;
        drawn_ = true;
        const int filled = static_cast<int>(fraction * kWidth);
        std::string line = "\rrendering [";
        line.append(static_cast<std::size_t>(filled), '#').append(static_cast<std::size_t>(kWidth - filled), ' ');
        line += "] " + std::to_string(static_cast<int>(fraction * 100)) + "%";
        std::fputs(line.c_str(), stderr);
        std::fflush(stderr);
    }
    // Erases the bar, if it was drawn, so that what follows starts a clean line.
    void finish() {
        if (!drawn_) return;
        std::fputs(("\r" + std::string(kWidth + 17, ' ') + "\r").c_str(), stderr);
        std::fflush(stderr);
        drawn_ = false;
    }

private:
    using clock = std::chrono::steady_clock;
    clock::time_point start_ = clock::now(), last_{};
    bool drawn_ = false;
};

// Where the whole run's time went, measured by the CLI around the library calls.
struct EndToEnd {
    double decode_seconds = 0;  // reading and decoding the scene (0 for the embedded one)
    double render_seconds = 0;  // render(), all its phases
    double write_seconds = 0;   // encoding and writing the output, renamed into place
};

void print_stats(const RenderStats& s, const EndToEnd& e, std::ostream& out) {
    out << "decode seconds     " << e.decode_seconds << "\n"
        << "render seconds     " << e.render_seconds << "\n"
        << "  prepare seconds  " << s.prepare_seconds << "\n"
        << "  light seconds    " << s.light_seconds << "\n"
        << "  shade seconds    " << s.shade_seconds << "\n"
        << "write seconds      " << e.write_seconds << "\n"
        << "threads            " << s.threads << "\n"
        << "pairs considered   " << s.pairs_considered << "\n"
        << "  obstacle pixels  " << s.obstacle_pixels << "\n"
        << "  culled by radius " << s.culled_by_radius << "\n"
        << "  already white    " << s.saturated << "\n"
        << "  adjacent         " << s.adjacent << "\n"
        << "  clear boxes      " << s.clear_boxes << "\n"
        << "  lit              " << s.lit << "\n"
        << "  shadowed         " << s.shadowed << "\n"
        << "walks              " << s.walks << "\n"
        << "  steps            " << s.steps << "\n"
        << "sweep steps        " << s.sweep_steps << "\n"
        << "  windows          " << s.sweep_windows << "\n"
        << "  runs             " << s.sweep_runs << "\n"
        << "  cells            " << s.sweep_cells << "\n"
        << "  clear quadrants  " << s.sweep_clear_quadrants << "\n"
        << "coverage full      " << s.coverage_full << "\n"
        << "  empty            " << s.coverage_empty << "\n"
        << "  partial          " << s.coverage_partial << "\n";
}

int run(int argc, char** argv) {
    CLI::App app{"raycaster: light a 2D scene with point lights (the course model, bit for bit)"};
    app.set_version_flag("--version", "raycaster " + std::string(kVersion));
    app.footer("Exit codes: 0 success, 1 runtime or I/O failure (output, memory, threads), "
               "2 bad usage or bad input.");
    std::string scene_path;
    std::string lights_path;
    std::vector<std::string> light_texts;
    std::string output = "raycast.png";
    std::string engine_text = "sequential";
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    std::string threads_text = std::to_string(cores < 1 ? 1 : cores > kMaxThreads ? kMaxThreads : cores);
    std::string max_pixels_text = std::to_string(kDefaultMaxPixels);
    bool stats = false;
    bool no_prune = false;

    app.add_option("scene", scene_path, "Scene PNG (dark pixels, r+g+b < 10, are obstacles); "
                                        "without it an embedded default scene is rendered");
    app.add_option("--lights", lights_path, "Lights JSON file: {\"lights\": [{\"x\":..,\"y\":..,"
                                            "\"color\":[r,g,b] or \"#rrggbb\",\"strength\":..}]}");
    app.add_option("--light", light_texts, "A light X,Y,STRENGTH[,#RRGGBB] (white by default); repeatable");
    app.add_option("-o,--output", output,
                   "Output image, its format by extension: .png, .bmp, .tga, .jpg or .jpeg (JPEG quality " +
                       std::to_string(kJpegQuality) + "); written to a temporary file, then renamed")
        ->capture_default_str();
    app.add_option("--engine", engine_text, "sequential, lights or columns")
        ->check(CLI::IsMember({"sequential", "lights", "columns"}))
        ->capture_default_str();
    app.add_option("--threads", threads_text,
                   "Maximum threads for the parallel engines (default: the core count; at most " +
                       std::to_string(kMaxThreads) + " are used)")
        ->capture_default_str();
    std::string chunk_text = std::to_string(kDefaultColumnChunk);
    app.add_option("--column-chunk", chunk_text,
                   "Columns engine: chunks of N columns for whichever thread is free; 0 = one block per thread")
        ->capture_default_str();
    app.add_option("--max-pixels", max_pixels_text, "Largest scene accepted, in pixels (checked before decoding)")
        ->capture_default_str();
    app.add_flag("--stats", stats, "Print what the render did and where the time went to stderr");
    bool progress_on = false, progress_off = false;
    auto* progress_flag =
        app.add_flag("--progress", progress_on, "Draw a progress bar on stderr even when it is not a terminal");
    app.add_flag("--no-progress", progress_off, "Never draw a progress bar (default: on a terminal, after 1 s)")
        ->excludes(progress_flag);
    app.add_flag("--no-prune", no_prune, "Walk every (pixel, light) pair: the slow reference path");
    // Accuracy modes (issue 4): --quality sets all three, explicit flags override it.
    std::string quality_text, visibility_text, shading_text, coverage_text;
    int samples = 1;
    app.add_option("--quality", quality_text, "Preset: course, exact, analytic, fine or ultra")
        ->check(CLI::IsMember({"course", "exact", "analytic", "fine", "ultra"}));
    app.add_option("--visibility", visibility_text, "course (default) or exact")
        ->check(CLI::IsMember({"course", "exact"}));
    app.add_option("--shading", shading_text, "course (default) or precise")
        ->check(CLI::IsMember({"course", "precise"}));
    // Read by the shared parser (decimal only: CLI11's own would take 0x3 and 010 as hex and octal); the
    // range is validate()'s.
    app.add_option("--samples", samples, "N: N x N samples per pixel (needs --visibility exact)")
        ->transform(apps::integer_in(0, std::numeric_limits<int>::max()).description(""));
    app.add_option("--coverage", coverage_text,
                   "samples (default) or analytic: the exact area of each pixel lit (implies --visibility exact "
                   "--shading precise; point lights only)")
        ->check(CLI::IsMember({"samples", "analytic"}));

    long threads = 1;
    std::int64_t max_pixels = kDefaultMaxPixels;
    long column_chunk = kDefaultColumnChunk;
    try {
        app.parse(argc, argv);
        threads = parse_count(threads_text, "--threads", false, kMaxThreads);
        max_pixels = parse_count(max_pixels_text, "--max-pixels", false, std::numeric_limits<long>::max());
        // 0, or a positive count (chunks wider than the image act as one block).
        column_chunk = parse_count(chunk_text, "--column-chunk", true, std::numeric_limits<int>::max());
        if (output.empty()) throw UsageError("--output must not be empty");
        try {
            format_for_path(output);
        } catch (const std::invalid_argument& e) {
            throw UsageError(std::string("--output ") + e.what());
        }
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : kExitUsage;
    } catch (const UsageError& e) {
        std::cerr << "raycaster: error: " << e.what() << "\n" << "Run with --help for more information.\n";
        return kExitUsage;
    }

    Image scene;
    std::vector<Light> lights;
    EndToEnd timing;
    using clock = std::chrono::steady_clock;
    try {
        if (scene_path.empty()) {
            scene = apps::default_scene();
            if (lights_path.empty() && light_texts.empty()) lights = apps::default_lights();
        } else {
            const auto t0 = clock::now();
            scene = read_png(scene_path, max_pixels);
            timing.decode_seconds = std::chrono::duration<double>(clock::now() - t0).count();
        }
        if (!lights_path.empty()) {
            lights = load_lights_file(lights_path);
            validate_lights(lights, scene, lights_path);
        }
        for (const std::string& text : light_texts) lights.push_back(parse_light_option(text, scene));
        if (!scene_path.empty() && lights_path.empty() && light_texts.empty()) {
            throw std::invalid_argument("no lights given for " + scene_path +
                                        ": use --lights FILE.json or --light X,Y,STRENGTH[,#RRGGBB]");
        }
    } catch (const std::bad_alloc&) {
        std::cerr << "raycaster: error: out of memory while reading "
                  << (scene_path.empty() ? std::string("the input") : scene_path)
                  << " (try a smaller scene, or lower --max-pixels to refuse such scenes up front)\n";
        return kExitFailure;
    } catch (const std::exception& e) {
        std::cerr << "raycaster: error: " << e.what() << "\n";
        return kExitUsage;
    }

    RenderOptions options;
    options.engine = parse_engine(engine_text);
    options.max_threads = static_cast<int>(threads);
    options.column_chunk = static_cast<int>(column_chunk);
    options.prune = !no_prune;
    if (!quality_text.empty()) apply_quality(parse_quality(quality_text), options);
    if (!visibility_text.empty()) options.visibility = parse_visibility(visibility_text);
    if (!shading_text.empty()) options.shading = parse_shading(shading_text);
    if (app.count("--samples") > 0) options.samples = samples;
    if (!coverage_text.empty()) options.coverage = parse_coverage(coverage_text);
    try {
        if (options.coverage == Coverage::analytic) {
            // Analytic coverage implies exact visibility and precise shading; a flag
            // that says otherwise is refused rather than silently overridden.
            const std::string by = coverage_text.empty() ? "--quality analytic" : "--coverage analytic";
            const auto refuse = [&by](const std::string& flag) {
                throw std::invalid_argument(by + " contradicts " + flag +
                                            " (it needs exact visibility, precise shading and one sample)");
            };
            if (visibility_text == "course") refuse("--visibility course");
            if (shading_text == "course") refuse("--shading course");
            if (app.count("--samples") > 0 && samples != 1) refuse("--samples " + std::to_string(samples));
            if (!coverage_text.empty() && !quality_text.empty() && quality_text != "exact" &&
                quality_text != "analytic") {
                refuse("--quality " + quality_text);
            }
            options.visibility = Visibility::exact;
            options.shading = Shading::precise;
            options.samples = 1;
        }
        validate(scene, lights, options);  // the library's own check, before the output is touched
    } catch (const std::invalid_argument& e) {
        std::cerr << "raycaster: error: " << e.what() << "\n";
        return kExitUsage;
    }
    const bool show_progress = progress_on || (!progress_off && ::isatty(STDERR_FILENO) == 1);
    ProgressBar bar;
    if (show_progress) options.progress = [&bar](double fraction) { bar.update(fraction); };
    const std::string job = std::to_string(scene.width()) + "x" + std::to_string(scene.height()) + " scene, " +
                            std::to_string(lights.size()) + (lights.size() == 1 ? " light" : " lights");
    try {
        check_output_path(output);
        RenderStats render_stats;
        const auto t0 = clock::now();
        const Image out = render(scene, lights, options, &render_stats);
        const auto t1 = clock::now();
        bar.finish();
        timing.render_seconds = std::chrono::duration<double>(t1 - t0).count();
        scene = Image();  // not needed for the write: its pages go back before the encoder's buffers come
        {
            const DeferTerminationSignals defer;
            write_image(output, out);
        }
        timing.write_seconds = std::chrono::duration<double>(clock::now() - t1).count();
        std::cout << "wrote " << output << " (" << job << ", " << engine_name(options.engine) << " engine, "
                  << timing.render_seconds * 1e3 << " ms)\n";
        if (stats) print_stats(render_stats, timing, std::cerr);
    } catch (const std::bad_alloc&) {
        bar.finish();
        std::cerr << "raycaster: error: out of memory rendering or writing the " << job << "; nothing was written to "
                  << output << "\n";
        return kExitFailure;
    } catch (const std::system_error& e) {
        bar.finish();
        std::cerr << "raycaster: error: " << e.what() << "; nothing was written to " << output << "\n";
        return kExitFailure;
    } catch (const std::invalid_argument& e) {  // the library refused the input
        bar.finish();
        std::cerr << "raycaster: error: " << e.what() << "\n";
        return kExitUsage;
    } catch (const std::exception& e) {
        bar.finish();
        std::cerr << "raycaster: error: " << e.what() << "\n";
        return kExitFailure;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
