// The timing harness's command line and its plan of measurements: pure
// functions over strings, tested without rendering anything.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "raycaster/render.hpp"

namespace raycaster::apps {

struct ImageSize {
    int width = 0;
    int height = 0;
    friend bool operator==(ImageSize, ImageSize) = default;
};

// Renderers measured beside the library's engines.
enum class Peer {
    naive,    // the same library with prune = false: every (pixel, light) pair walked
    exact,    // the same library with exact visibility (--visibility exact), pruned
    libtcod,  // libtcod's FOV_SHADOW per light with the course's colour arithmetic
    precise,  // the same library at --quality exact (exact visibility, precise shading)
    analytic, // the same library at --quality analytic (analytic coverage)
};
std::string_view peer_name(Peer peer);

// Where the lights stand (scene_generator.hpp).
enum class Layout {
    assignment,  // two columns at w/4 and 3w/4, rows spread evenly, one in the middle when odd
    cluster,     // a tight group near the left edge: unequal work per column block
};
std::string_view layout_name(Layout layout);

// What the command line asked for. Lists left empty take the defaults of
// make_plan(). Every option is declared in timing_options.cpp (timing_app), with
// its range; `timing --help` prints them.
struct TimingOptions {
    enum class Mode { sweep, sum, accuracy };
    Mode mode = Mode::sweep;           // --sum, --accuracy

    std::vector<ImageSize> sizes;      // --sizes 128x128,512x512
    std::vector<int> lights;           // --lights 1,4,16 (>= 0)
    std::vector<double> densities;     // --densities 0,0.1,0.3 (in [0, 1))
    std::vector<int> threads;          // --threads 1,2,4,8 (>= 1)
    std::vector<Engine> engines;       // --engines sequential,lights,columns
    std::vector<int> column_chunks;    // --column-chunks 0,8: the columns engine's chunking (default kDefaultColumnChunk)
    std::vector<double> strengths;     // --strength S[,S...] (finite, > 0)
    std::vector<Layout> layouts;       // --layouts assignment,cluster (default assignment)
    std::vector<std::string> scenes;   // --scene FILE.png (repeatable): instead of generated scenes
    std::vector<Peer> peers;           // --peer naive|libtcod (repeatable or a list)
    std::string label;                 // --label NAME: the CSV's sweep column ("custom" when empty)
    int reps = 5;                      // --reps N (>= 1): measured runs per configuration
    int naive_reps = 0;                // --naive-reps N (>= 1): runs of the slow naive peer; 0: as --reps
    int warmup = 1;                    // --warmup N (>= 0): unmeasured runs before them
    double config_budget = 0;          // --config-budget S: a run (engine x threads, or peer) of a
                                       // configuration repeats no more once its renders took S seconds
                                       // (warm-ups included; it keeps >= 1 repetition); 0: no limit
    std::uint64_t seed = 1;            // --seed N: the generated scenes' seed
    std::string csv;                   // --csv FILE; empty: stdout
    bool progress = true;              // --no-progress turns the stderr bar off

    // --sum (the Task 0 lab)
    std::uint64_t sum_elements = std::uint64_t{1} << 24;  // --sum-elements N (1 .. 2^34)
    std::vector<int> sum_threads = {1, 2, 4, 10, 100, 1000};  // --sum-threads LIST: the assignment's list
};

// The command line, declared with CLI11: lists split at commas (CLI11 drops empty
// items: "1,,2" is 1,2), every number checked by the validators of numbers.hpp,
// enumerations by name. Parsing fills `options` (which must outlive the app);
// repeated engines and peers are measured once. The help is generated from the
// declarations.
std::unique_ptr<CLI::App> timing_app(TimingOptions& options);

// Parses the arguments after the program name. Throws CLI::ParseError as CLI11
// does: CLI::CallForHelp for --help, CLI::ValidationError whose message names the
// option and the offending value (e.g. "--sizes: '12y4' is not WIDTHxHEIGHT ...").
TimingOptions parse_timing_options(const std::vector<std::string>& args);

// "WIDTHxHEIGHT" with both in 1..65536, or nothing.
std::optional<ImageSize> parse_size(std::string_view text);

// One configuration to measure: the scene (generated or a file), its lights,
// and every engine x thread count to run on it.
struct SceneConfig {
    std::string sweep;       // the CSV's sweep column
    std::string scene_file;  // empty: generated from size, density, seed
    ImageSize size;
    double density = 0.0;
    int lights = 0;
    Layout layout = Layout::assignment;
    double strength = 1e5;
};

struct PlannedRun {
    Engine engine = Engine::sequential;
    int threads = 1;
    int column_chunk = 0;  // columns engine: 0 one block per thread, N > 0 chunks of N columns handed to whichever thread is free (0 for the other engines)
    bool operator==(const PlannedRun&) const = default;
};

struct PlannedConfig {
    SceneConfig scene;
    std::vector<PlannedRun> runs;    // library engines; sequential only once, with threads 1
    std::vector<Peer> peers;  // each once, one thread
};

// Expands the options into configurations. With no --sizes, --lights,
// --densities, --threads or --scene given, the study's default sweeps
// (`default_sweeps` is true in that case): threads (256x256, 8 lights, density
// 0.1, threads 1,2,4,8,16), size (64x64 .. 512x512 at 2 threads), lights (1 .. 16
// at 2 threads) and density (0 .. 0.4 at 2 threads). Otherwise the product of
// the lists given, with 256x256, 8 lights, density 0.1, strength 1e5, the
// assignment's layout and the
// machine's core count for the lists not given. Engines default to all three.
// The sequential engine ignores thread counts and is planned once per
// configuration, with threads = 1; the columns engine runs once per thread count
// and column chunk.
std::vector<PlannedConfig> make_plan(const TimingOptions& options, int cores);

}  // namespace raycaster::apps
