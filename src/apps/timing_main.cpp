// timing: the study's harness. Renders generated (or given) scenes through the
// library's engines and its peers, one CSV row per measured run; or runs the
// Task 0 array-sum lab (--sum); or the accuracy study (--accuracy).
//
// Only the render call is timed (steady clock): scene generation, PNG reading,
// the comparison with the course-exact image and the CSV are outside it. Each
// configuration gets its warm-up runs first; the measured repetitions are then
// interleaved across engines (rep 0 of every engine, then rep 1, ...) so that a
// change in the machine's load during the run spreads over all of them instead
// of biasing one.
//
// Exit codes: 0 success; 1 a render failed or a library render differed from the
// course-exact image; 2 bad usage (CLI11's message), or a part that is not built.
#include <malloc.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string_view>
#include <stdexcept>
#include <string>
#include <vector>

#include "apps/accuracy.hpp"
#include "apps/scene_generator.hpp"
#include "apps/timing_csv.hpp"
#include "apps/timing_options.hpp"
#include "apps/timing_peers.hpp"
#include "apps/timing_sum.hpp"
#include "raycaster/png.hpp"
#include "raycaster/render.hpp"


namespace {

using namespace raycaster;
using namespace raycaster::apps;
using Clock = std::chrono::steady_clock;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// A one-line progress bar with an ETA on stderr, drawn only when stderr is a
// terminal (a CSV piped to a file or a CI log stays clean).
class Progress {
public:
    Progress(std::size_t total, bool wanted) : total_(total), enabled_(wanted && isatty(STDERR_FILENO) == 1) {}
    ~Progress() {
        if (enabled_ && drawn_) std::fputc('\n', stderr);
    }
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    // Counts `n` planned steps as done without drawing (repetitions a budget cut).
    void skip(std::size_t n) { done_ += n; }

    void advance(const std::string& what) {
        ++done_;
        if (!enabled_) return;
        const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
        const double eta = done_ == 0 ? 0.0 : elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
        constexpr int kWidth = 24;
        const int filled = total_ == 0 ? kWidth : static_cast<int>(kWidth * done_ / total_);
        std::string bar(static_cast<std::size_t>(filled), '#');
        bar.resize(kWidth, '.');
        char line[160];
        std::snprintf(line, sizeof line, "\r[%s] %3d%% %zu/%zu ETA %dm%02ds  %-30.30s", bar.c_str(),
                      total_ == 0 ? 100 : static_cast<int>(100 * done_ / total_), done_, total_,
                      static_cast<int>(eta) / 60, static_cast<int>(eta) % 60, what.c_str());
        std::fputs(line, stderr);
        std::fflush(stderr);
        drawn_ = true;
    }

private:
    std::size_t total_;
    std::size_t done_ = 0;
    bool enabled_;
    bool drawn_ = false;
    Clock::time_point start_ = Clock::now();
};

template <class F>
double seconds_of(F&& f) {
    const auto t0 = Clock::now();
    f();
    return std::chrono::duration<double>(Clock::now() - t0).count();
}

const std::vector<std::string> kSweepColumns = {
    "sweep", "scene", "renderer", "engine", "width", "height", "lights", "layout", "density", "obstacle_fraction",
    "strength", "threads", "column_chunk", "rep", "seconds", "pixels_per_second", "differing_fraction", "threads_started",
    "pairs_considered", "obstacle_pixels", "culled_by_radius", "saturated", "adjacent", "clear_boxes", "lit",
    "walks", "steps", "shadowed", "sweep_steps", "sweep_windows", "sweep_runs", "sweep_cells",
    "sweep_clear_quadrants", "coverage_full", "coverage_empty", "coverage_partial", "prepare_seconds",
    "light_seconds", "shade_seconds", "seed"};

// One thing to time on a configuration: a library engine or a peer.
struct Measured {
    std::string renderer;  // "course" (the library, pruned), "naive", "exact", "precise", "analytic" or "libtcod"
    Engine engine = Engine::sequential;
    int threads = 1;
    int column_chunk = 0;
    bool library = true;  // renders through raycaster::render (so must be course-exact with course visibility)
    bool prune = true;
    Visibility visibility = Visibility::course;
    Shading shading = Shading::course;
    Coverage coverage = Coverage::samples;
    int reps = 1;  // measured repetitions
};

struct Outcome {
    Image image;
    double seconds = 0;
    std::optional<RenderStats> stats;
};

Outcome render_once(const Measured& m, const Image& scene, const std::vector<Light>& lights) {
    Outcome o;
    if (m.library) {
        const RenderOptions options{.engine = m.engine,
                                    .max_threads = m.threads,
                                    .column_chunk = m.column_chunk,
                                    .prune = m.prune,
                                    .visibility = m.visibility,
                                    .shading = m.shading,
                                    .coverage = m.coverage};
        RenderStats stats;
        o.seconds = seconds_of([&] { o.image = render(scene, lights, options, &stats); });
        o.stats = stats;
    } else {
        o.seconds = seconds_of([&] { o.image = render_libtcod(scene, lights); });
    }
    return o;
}

std::vector<std::string> row_of(const SceneConfig& c, const Image& scene, double fraction, const Measured& m,
                                int rep, const Outcome& o, double differing, std::uint64_t seed) {
    const double pixels = static_cast<double>(scene.width()) * static_cast<double>(scene.height());
    std::vector<std::string> r = {
        c.sweep,
        c.scene_file.empty() ? "generated" : std::filesystem::path(c.scene_file).filename().string(),
        m.renderer,
        std::string(engine_name(m.engine)),
        std::to_string(scene.width()),
        std::to_string(scene.height()),
        std::to_string(c.lights),
        std::string(layout_name(c.layout)),
        csv_number(c.scene_file.empty() ? c.density : fraction),
        csv_number(fraction),
        csv_number(c.strength),
        std::to_string(m.threads),
        std::to_string(m.column_chunk),
        std::to_string(rep),
        csv_number(o.seconds),
        csv_number(o.seconds > 0 ? pixels / o.seconds : 0.0),
        csv_number(differing)};
    if (o.stats) {
        const RenderStats& s = *o.stats;
        const auto counts = [&r](std::initializer_list<std::uint64_t> values) {
            for (const std::uint64_t v : values) r.push_back(std::to_string(v));
        };
        counts({static_cast<std::uint64_t>(s.threads), s.pairs_considered, s.obstacle_pixels, s.culled_by_radius,
                s.saturated, s.adjacent, s.clear_boxes, s.lit, s.walks, s.steps, s.shadowed, s.sweep_steps,
                s.sweep_windows, s.sweep_runs, s.sweep_cells, s.sweep_clear_quadrants, s.coverage_full,
                s.coverage_empty, s.coverage_partial});
        r.push_back(csv_number(s.prepare_seconds));
        r.push_back(csv_number(s.light_seconds));
        r.push_back(csv_number(s.shade_seconds));
    } else {
        r.insert(r.end(), 22, "");  // a peer outside the library has no counters
    }
    r.push_back(c.scene_file.empty() ? std::to_string(seed) : "");
    return r;
}

std::string describe(const SceneConfig& c) {
    std::string s = c.sweep + " ";
    s += c.scene_file.empty() ? std::to_string(c.size.width) + "x" + std::to_string(c.size.height) +
                                    " density " + csv_number(c.density)
                              : std::filesystem::path(c.scene_file).filename().string();
    return s + ", " + std::to_string(c.lights) + " lights (" + std::string(layout_name(c.layout)) + "), strength " +
           csv_number(c.strength);
}

int run_sweeps(const TimingOptions& options, CsvWriter& csv) {
    const long cores = sysconf(_SC_NPROCESSORS_ONLN);
    const std::vector<PlannedConfig> plan = make_plan(options, cores > 0 ? static_cast<int>(cores) : 1);
    std::size_t total = 0;
    const bool has_naive = std::find(options.peers.begin(), options.peers.end(), Peer::naive) != options.peers.end();
    const int naive_reps = options.naive_reps > 0 ? options.naive_reps : options.reps;
    for (const PlannedConfig& p : plan) {
        const std::size_t others = p.runs.size() + p.peers.size() - (has_naive ? 1 : 0);
        total += others * static_cast<std::size_t>(options.warmup + options.reps);
        if (has_naive) total += static_cast<std::size_t>(options.warmup + naive_reps);
    }
    Progress progress(total, options.progress);
    bool all_exact = true;
    csv.header();

    for (const PlannedConfig& p : plan) {
        const SceneConfig& c = p.scene;
        Image scene;
        std::vector<Light> lights;
        try {
            const auto place = [&](int w, int h) {
                return c.layout == Layout::cluster ? cluster_lights(w, h, c.lights, c.strength)
                                                   : assignment_lights(w, h, c.lights, c.strength);
            };
            if (!c.scene_file.empty()) {
                scene = read_png(c.scene_file);
                lights = place(scene.width(), scene.height());
            } else {
                lights = place(c.size.width, c.size.height);
                std::vector<PixelLocation> at;
                for (const Light& light : lights) at.push_back(light.position);
                const SceneSpec spec{
                    .width = c.size.width, .height = c.size.height, .density = c.density, .seed = options.seed};
                scene = generate_scene(spec, at);
            }
        } catch (const std::invalid_argument& e) {  // an unreadable scene file, a bad light count
            std::cerr << "timing: error: " << describe(c) << ": " << e.what() << "\n";
            return kExitUsage;
        } catch (const std::exception& e) {  // a density the generator cannot reach
            std::cerr << "timing: error: " << describe(c) << ": " << e.what() << "\n";
            return kExitFailure;
        }
        const double fraction = obstacle_fraction(scene);

        std::vector<Measured> measured;
        for (const PlannedRun& r : p.runs) {
            measured.push_back({.renderer = "course",
                                .engine = r.engine,
                                .threads = r.threads,
                                .column_chunk = r.column_chunk,
                                .reps = options.reps});
        }
        for (const Peer peer : p.peers) {
            switch (peer) {
                case Peer::naive:
                    measured.push_back({.renderer = "naive", .prune = false, .reps = naive_reps});
                    break;
                case Peer::exact:
                    measured.push_back({.renderer = "exact", .visibility = Visibility::exact, .reps = options.reps});
                    break;
                case Peer::precise:
                    measured.push_back({.renderer = "precise",
                                        .visibility = Visibility::exact,
                                        .shading = Shading::precise,
                                        .reps = options.reps});
                    break;
                case Peer::analytic:
                    measured.push_back({.renderer = "analytic",
                                        .visibility = Visibility::exact,
                                        .shading = Shading::precise,
                                        .coverage = Coverage::analytic,
                                        .reps = options.reps});
                    break;
                case Peer::libtcod:
                    measured.push_back({.renderer = "libtcod", .library = false, .reps = options.reps});
                    break;
            }
        }

        try {
            // The course-exact image every output is compared with: the first
            // library render of this configuration (sequential when measured).
            std::optional<Image> reference;
            if (std::none_of(measured.begin(), measured.end(),
                             [](const Measured& m) { return m.library && m.visibility == Visibility::course; })) {
                reference = render(scene, lights, RenderOptions{});
            }
            const auto check = [&](const Measured& m, const Outcome& o) {
                if (!reference) {
                    const bool course_exact = m.library && m.visibility == Visibility::course;
                    reference = course_exact ? o.image : render(scene, lights, RenderOptions{});
                }
                const double differing = differing_fraction(*reference, o.image);
                if (m.library && m.visibility == Visibility::course && differing != 0.0) {
                    all_exact = false;
                    std::cerr << "timing: error: " << describe(c) << ": " << m.renderer << " "
                              << engine_name(m.engine) << " with " << m.threads
                              << (m.threads == 1 ? " thread" : " threads") << " differs from the "
                              << "course-exact image on " << differing * 100 << "% of pixels\n";
                }
                return differing;
            };
            std::vector<double> spent(measured.size(), 0.0);  // render seconds per item, warm-ups included
            for (std::size_t i = 0; i < measured.size(); ++i) {
                for (int w = 0; w < options.warmup; ++w) {
                    const Outcome o = render_once(measured[i], scene, lights);
                    spent[i] += o.seconds;
                    check(measured[i], o);
                    progress.advance(describe(c));
                }
            }
            const int most = std::max_element(measured.begin(), measured.end(), [](const Measured& a,
                                                                                     const Measured& b) {
                                 return a.reps < b.reps;
                             })->reps;
            std::vector<int> reps(measured.size());
            for (std::size_t i = 0; i < measured.size(); ++i) reps[i] = measured[i].reps;
            for (int rep = 0; rep < most; ++rep) {
                for (std::size_t i = 0; i < measured.size(); ++i) {
                    const Measured& m = measured[i];
                    if (rep >= reps[i]) continue;
                    if (rep > 0 && options.config_budget > 0 && spent[i] > options.config_budget) {
                        progress.skip(static_cast<std::size_t>(reps[i] - rep));
                        reps[i] = rep;
                        std::cerr << "timing: note: " << describe(c) << ": " << m.renderer << " "
                                  << engine_name(m.engine) << " with " << m.threads
                                  << (m.threads == 1 ? " thread" : " threads") << " stopped after "
                                  << rep << (rep == 1 ? " repetition" : " repetitions") << " (--config-budget "
                                  << options.config_budget << " s spent)\n";
                        continue;
                    }
                    const Outcome o = render_once(m, scene, lights);
                    spent[i] += o.seconds;
                    csv.row(row_of(c, scene, fraction, m, rep, o, check(m, o), options.seed));
                    progress.advance(describe(c));
                }
            }
        } catch (const std::exception& e) {
            std::cerr << "timing: error: " << describe(c) << ": " << e.what() << "\n";
            return kExitFailure;
        }
    }
    if (!all_exact) {
        std::cerr << "timing: error: some library renders differed from the course-exact image (see above)\n";
        return kExitFailure;
    }
    return 0;
}

int run_sum_lab(const TimingOptions& options, CsvWriter& csv) {
    csv.header();
    const std::vector<std::uint32_t> values = make_sum_array(options.sum_elements);
    const std::uint64_t expected = expected_sum(options.sum_elements);
    struct Variant {
        std::string mode;
        int threads;
    };
    std::vector<Variant> variants = {{.mode = "sequential", .threads = 1}};
    for (const int t : options.sum_threads) variants.push_back({.mode = "parallel", .threads = t});
    Progress progress(variants.size() * static_cast<std::size_t>(options.warmup + options.reps), options.progress);
    bool all_correct = true;
    const auto once = [&](const Variant& v, double& seconds) {
        std::uint64_t sum = 0;
        seconds = seconds_of([&] { sum = v.mode == "sequential" ? sum_sequential(values) : sum_parallel(values, v.threads); });
        if (sum != expected) {
            all_correct = false;
            std::cerr << "timing: error: " << v.mode << " sum with " << v.threads << " threads gave " << sum
                      << ", expected " << expected << "\n";
        }
        return sum;
    };
    try {
        for (const Variant& v : variants) {
            for (int w = 0; w < options.warmup; ++w) {
                double s = 0;
                once(v, s);
                progress.advance("sum " + v.mode + " " + std::to_string(v.threads));
            }
        }
        for (int rep = 0; rep < options.reps; ++rep) {
            for (const Variant& v : variants) {
                double s = 0;
                const std::uint64_t sum = once(v, s);
                csv.row({v.mode, std::to_string(v.threads), std::to_string(options.sum_elements), std::to_string(rep),
                         csv_number(s), std::to_string(sum), std::to_string(expected),
                         sum == expected ? "true" : "false"});
                progress.advance("sum " + v.mode + " " + std::to_string(v.threads));
            }
        }
    } catch (const std::exception& e) {
        std::cerr << "timing: error: sum lab: " << e.what() << "\n";
        return kExitFailure;
    }
    return all_correct ? 0 : kExitFailure;
}

int run(int argc, char** argv) {
    TimingOptions options;
    const std::unique_ptr<CLI::App> app = timing_app(options);
    try {
        app->parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app->exit(e) == 0 ? 0 : kExitUsage;  // --help prints the help and exits 0
    }
    if (options.reps + options.warmup > 1) {
        // Repeated renders in one process: glibc would hand the freed accumulators
        // and images back to the kernel between renders (heap trimming, or mmap for
        // large blocks) and fault every page in again in the next, so that which
        // render paid for page faults depended on the order of earlier allocations
        // (large_dense.png, 8 lights of 1e5, sequential: 4.1 ms with the faults,
        // 1.1 ms without). Keeping freed memory measures the render itself; a single
        // render (the benchmark's memory check) keeps glibc's defaults, and the whole
        // process, faults included, is measured by tools/io_benchmark --end-to-end.
        mallopt(M_TRIM_THRESHOLD, 1 << 30);
        mallopt(M_MMAP_THRESHOLD, 1 << 30);
    }
    const std::vector<std::string> args(argv + 1, argv + argc);
    std::vector<std::string> command = {"timing"};
    command.insert(command.end(), args.begin(), args.end());
    if (options.mode == TimingOptions::Mode::accuracy) {
        try {
            return run_accuracy_study(options.csv, options.seed, options.reps, current_context(command));
        } catch (const std::exception& e) {
            std::cerr << "timing: error: accuracy study: " << e.what() << "\n";
            return kExitFailure;
        }
    }
    if (std::find(options.peers.begin(), options.peers.end(), Peer::libtcod) != options.peers.end() &&
        !libtcod_peer_built()) {
        std::cerr << "timing: error: --peer libtcod: the libtcod peer was not built (install libtcod-dev, "
                     "then re-run cmake)\n";
        return kExitUsage;
    }

    std::ofstream file;
    if (!options.csv.empty()) {
        file.open(options.csv, std::ios::out | std::ios::trunc);
        if (!file) {
            std::cerr << "timing: error: --csv " << options.csv << ": cannot open for writing\n";
            return kExitFailure;
        }
    }
    std::ostream& out = options.csv.empty() ? std::cout : file;
    const bool sum = options.mode == TimingOptions::Mode::sum;
    CsvWriter csv(out, sum ? std::vector<std::string>{"mode", "threads", "elements", "rep", "seconds", "sum",
                                                      "expected", "correct"}
                           : kSweepColumns);
    write_context(csv, current_context(command));
    const int code = sum ? run_sum_lab(options, csv) : run_sweeps(options, csv);
    out.flush();
    if (!out) {
        std::cerr << "timing: error: writing " << (options.csv.empty() ? "stdout" : options.csv) << " failed\n";
        return kExitFailure;
    }
    return code;
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
