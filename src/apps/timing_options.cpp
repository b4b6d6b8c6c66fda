#include "apps/timing_options.hpp"

#include "raycaster/version.hpp"

#include <algorithm>
#include <limits>

#include "apps/numbers.hpp"

namespace raycaster::apps {

namespace {

// The largest count any list takes: far beyond a useful one, far below int's end.
constexpr std::uint64_t kMaxCount = std::uint64_t{1} << 30;

template <class T>
void keep_first_of_each(std::vector<T>& values) {
    std::vector<T> unique;
    for (const T& v : values) {
        if (std::find(unique.begin(), unique.end(), v) == unique.end()) unique.push_back(v);
    }
    values = unique;
}

CLI::Validator image_size() {
    return CLI::Validator(
        [](std::string& item) -> std::string {
            return parse_size(item) ? "" : "'" + item + "' is not WIDTHxHEIGHT with both in 1..65536";
        },
        "", "image_size");
}

// A name that goes into the CSV as one plain field.
CLI::Validator csv_field() {
    return CLI::Validator(
        [](std::string& item) -> std::string {
            if (!item.empty() && item.find_first_of(",\"\n\r") == std::string::npos) return "";
            return "'" + item + "' must be non-empty, without , \" or line breaks";
        },
        "", "csv_field");
}

CLI::Validator file_name() {
    return CLI::Validator([](std::string& item) -> std::string { return item.empty() ? "the file name is empty" : ""; },
                          "", "file_name");
}

}  // namespace

std::string_view peer_name(Peer peer) {
    switch (peer) {
        case Peer::naive: return "naive";
        case Peer::exact: return "exact";
        case Peer::libtcod: return "libtcod";
        case Peer::precise: return "precise";
        case Peer::analytic: return "analytic";
    }
    return "unknown";
}

std::string_view layout_name(Layout layout) {
    switch (layout) {
        case Layout::assignment: return "assignment";
        case Layout::cluster: return "cluster";
    }
    return "unknown";
}

std::optional<ImageSize> parse_size(std::string_view text) {
    const std::size_t x = text.find('x');
    if (x == std::string_view::npos) return std::nullopt;
    const std::optional<std::uint64_t> w = parse_decimal(text.substr(0, x), 65536);
    const std::optional<std::uint64_t> h = parse_decimal(text.substr(x + 1), 65536);
    if (!w || !h || *w < 1 || *h < 1) return std::nullopt;
    return ImageSize{.width = static_cast<int>(*w), .height = static_cast<int>(*h)};
}

std::unique_ptr<CLI::App> timing_app(TimingOptions& o) {
    auto app = std::make_unique<CLI::App>(
        "timing: measures raycaster's render time over sweeps of scenes, lights and threads, one CSV row per "
        "measured run (\"# key: value\" context lines first); or the Task 0 array-sum lab (--sum); or the "
        "accuracy study (--accuracy)",
        "timing");
    app->set_version_flag("--version", "timing " + std::string(kVersion));
    app->footer(
        "Lists are comma-separated; the product of the sweep lists is measured. With none of --sizes, --lights,\n"
        "--densities, --threads, --layouts, --scene: the study's four default sweeps (threads, size, lights,\n"
        "density).\n"
        "Exit codes: 0 success; 1 a render failed or differed from the course-exact image; 2 bad usage.");
    const CLI::Validator count = integer_in(0, kMaxCount);
    const CLI::Validator positive = integer_in(1, kMaxCount);
    const auto ints = [](std::vector<int>& out) {
        return [&out](const std::vector<std::string>& items) {
            out.clear();
            for (const std::string& item : items) out.push_back(static_cast<int>(*parse_decimal(item, kMaxCount)));
        };
    };

    const std::string sweep = "Sweep";
    app->add_option_function<std::vector<std::string>>(
           "--sizes",
           [&o](const std::vector<std::string>& items) {
               o.sizes.clear();
               for (const std::string& item : items) o.sizes.push_back(*parse_size(item));
           },
           "Generated scene sizes (default 256x256)")
        ->delimiter(',')->check(image_size())->type_name("WxH,...")->group(sweep);
    app->add_option_function<std::vector<std::string>>("--lights", ints(o.lights),
                                                       "Light counts, in the assignment's layout (default 8)")
        ->delimiter(',')->check(count)->type_name("N,...")->group(sweep);
    app->add_option("--densities", o.densities, "Obstacle fraction of generated scenes (default 0.1)")
        ->delimiter(',')->check(finite_real("in [0, 1)", [](double d) { return d >= 0 && d < 1; }))
        ->type_name("D,...")->group(sweep);
    app->add_option_function<std::vector<std::string>>(
           "--threads", ints(o.threads), "Thread counts for the parallel engines (default: the core count)")
        ->delimiter(',')->check(positive)->type_name("N,...")->group(sweep);
    app->add_option("--engines", o.engines, "Engines to measure (default all three)")
        ->delimiter(',')
        ->transform(one_of<Engine>({{"sequential", Engine::sequential},
                                    {"lights", Engine::lights},
                                    {"columns", Engine::columns}}))
        ->type_name("E,...")->group(sweep);
    app->add_option("--layouts", o.layouts,
                    "Where the lights stand: the assignment's columns (default) and/or a cluster near the left edge")
        ->delimiter(',')
        ->transform(one_of<Layout>({{"assignment", Layout::assignment}, {"cluster", Layout::cluster}}))
        ->type_name("L,...")->group(sweep);
    app->add_option_function<std::vector<std::string>>(
           "--column-chunks", ints(o.column_chunks),
           "Columns engine: 0 = one block per thread, N = chunks of N columns handed to whichever thread is free "
           "(default 0, the library's)")
        ->delimiter(',')->check(count)->type_name("N,...")->group(sweep);
    app->add_option("--strength", o.strengths, "Light strength, the divisor in exp(-d^2/S) (default 1e5)")
        ->delimiter(',')->check(finite_real("> 0", [](double s) { return s > 0; }))
        ->type_name("S,...")->group(sweep);
    app->add_option("--scene", o.scenes, "Measure this scene instead of generated ones (repeatable)")
        ->check(file_name())->type_name("FILE.png")->group(sweep);
    app->add_option("--peer", o.peers, "Also measure naive (prune off), exact (exact visibility), precise (--quality exact), analytic "
                    "(--quality analytic) and/or libtcod (FOV_SHADOW)")
        ->delimiter(',')
        ->transform(one_of<Peer>({{"naive", Peer::naive},
                                    {"exact", Peer::exact},
                                    {"precise", Peer::precise},
                                    {"analytic", Peer::analytic},
                                    {"libtcod", Peer::libtcod}}))
        ->type_name("P,...")->group(sweep);
    app->add_option("--naive-reps", o.naive_reps,
                    "Measured runs of the naive peer, which takes seconds (default: --reps)")
        ->check(positive)->type_name("N")->group(sweep);
    app->add_option("--config-budget", o.config_budget,
                    "A run (engine and threads, or peer) repeats no more once its renders took S seconds (it keeps "
                    "at least one); 0 = no limit")
        ->capture_default_str()->check(finite_real(">= 0", [](double s) { return s >= 0; }))->type_name("S")->group(sweep);
    app->add_option("--label", o.label, "The CSV's sweep column (default custom)")
        ->check(csv_field())->type_name("NAME")->group(sweep);
    std::vector<CLI::Option*> sweep_only;
    for (CLI::Option* option : app->get_options()) {
        if (option->get_group() == sweep) sweep_only.push_back(option);
    }

    const std::string sum = "Task 0 array sum";
    CLI::Option* sum_flag =
        app->add_flag_callback("--sum", [&o] { o.mode = TimingOptions::Mode::sum; },
                               "Run the array-sum lab instead of the sweeps")
            ->group(sum);
    CLI::Option* elements = app->add_option("--sum-elements", o.sum_elements, "Array length")
                                ->capture_default_str()->check(integer_in(1, std::uint64_t{1} << 34))->type_name("N")->group(sum);
    CLI::Option* sum_threads =
        app->add_option_function<std::vector<std::string>>("--sum-threads", ints(o.sum_threads),
                                                           "Thread counts of the parallel sum (default 1,2,4,10,100,1000)")
            ->delimiter(',')->check(positive)->type_name("N,...")->group(sum);
    CLI::Option* accuracy =
        app->add_flag_callback("--accuracy", [&o] { o.mode = TimingOptions::Mode::accuracy; },
                               "Run the accuracy study instead (its CSV: rows per mode and scene)")
            ->group("Accuracy study");
    for (CLI::Option* flag : {sum_flag, accuracy}) flag->disable_flag_override();
    sum_flag->excludes(accuracy);
    for (CLI::Option* option : {elements, sum_threads}) option->needs(sum_flag);
    for (CLI::Option* option : sweep_only) option->excludes(sum_flag)->excludes(accuracy);

    const std::string common = "Every mode";
    app->add_option("--reps", o.reps, "Measured runs per configuration")->capture_default_str()->check(positive)->type_name("N")->group(common);
    app->add_option("--warmup", o.warmup, "Unmeasured runs before them")->capture_default_str()->check(count)->type_name("N")->group(common);
    app->add_option("--seed", o.seed, "Seed of the generated scenes")
        ->capture_default_str()->check(integer_in(0, std::numeric_limits<std::uint64_t>::max()))->type_name("N")->group(common);
    app->add_option("--csv", o.csv, "Write the CSV there (default stdout)")
        ->check(file_name())->type_name("FILE")->group(common);
    app->add_flag_callback("--no-progress", [&o] { o.progress = false; },
                           "No progress bar on stderr (it only shows on a terminal)")
        ->disable_flag_override()->group(common);

    // Asking twice measures once.
    app->callback([&o] {
        keep_first_of_each(o.engines);
        keep_first_of_each(o.peers);
    });
    return app;
}

TimingOptions parse_timing_options(const std::vector<std::string>& args) {
    TimingOptions options;
    const std::unique_ptr<CLI::App> app = timing_app(options);
    std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
    app->parse(reversed);
    return options;
}

namespace {

std::vector<PlannedRun> runs_for(const std::vector<Engine>& engines, const std::vector<int>& threads,
                                 const std::vector<int>& chunks) {
    std::vector<PlannedRun> runs;
    // Sequential first: its image is the reference the others are compared with.
    for (const Engine e : engines) {
        if (e == Engine::sequential) runs.push_back({.engine = e, .threads = 1, .column_chunk = 0});
    }
    for (const Engine e : engines) {
        if (e == Engine::sequential) continue;
        for (const int t : threads) {
            for (const int chunk : e == Engine::columns ? chunks : std::vector<int>{0}) {
                const PlannedRun r{.engine = e, .threads = t, .column_chunk = chunk};
                if (std::find(runs.begin(), runs.end(), r) == runs.end()) runs.push_back(r);
            }
        }
    }
    return runs;
}

}  // namespace

std::vector<PlannedConfig> make_plan(const TimingOptions& o, int cores) {
    const std::vector<Engine> engines =
        o.engines.empty() ? std::vector<Engine>{Engine::sequential, Engine::lights, Engine::columns} : o.engines;
    const std::vector<double> strengths = o.strengths.empty() ? std::vector<double>{1e5} : o.strengths;
    std::vector<PlannedConfig> plan;
    const std::vector<Layout> layouts = o.layouts.empty() ? std::vector<Layout>{Layout::assignment} : o.layouts;
    const auto push_one = [&](const std::string& sweep, const std::string& file, ImageSize size, double density,
                              int lights, Layout layout, double strength, const std::vector<PlannedRun>& runs) {
        PlannedConfig config;
        config.scene.layout = layout;
        config.scene.sweep = sweep;
        config.scene.scene_file = file;
        config.scene.size = size;
        config.scene.density = density;
        config.scene.lights = lights;
        config.scene.strength = strength;
        config.runs = runs;
        config.peers = o.peers;
        plan.push_back(std::move(config));
    };
    const auto push = [&](const std::string& sweep, const std::string& file, ImageSize size, double density,
                          int lights, double strength, const std::vector<PlannedRun>& runs) {
        for (const Layout layout : layouts) push_one(sweep, file, size, density, lights, layout, strength, runs);
    };
    const auto add = [&](const std::string& sweep, const std::vector<ImageSize>& sizes,
                         const std::vector<int>& lights, const std::vector<double>& densities,
                         const std::vector<int>& threads) {
        const std::vector<PlannedRun> runs =
            runs_for(engines, threads, o.column_chunks.empty() ? std::vector<int>{kDefaultColumnChunk} : o.column_chunks);
        for (const double strength : strengths) {
            if (!o.scenes.empty()) {
                for (const std::string& file : o.scenes) {
                    for (const int n : lights) push(sweep, file, ImageSize{}, 0.0, n, strength, runs);
                }
                continue;
            }
            for (const ImageSize size : sizes) {
                for (const double density : densities) {
                    for (const int n : lights) push(sweep, "", size, density, n, strength, runs);
                }
            }
        }
    };
    const bool defaults = o.sizes.empty() && o.lights.empty() && o.densities.empty() && o.threads.empty() &&
                          o.scenes.empty() && o.layouts.empty();
    if (defaults) {
        const ImageSize base{256, 256};
        add(o.label.empty() ? "threads" : o.label, {base}, {8}, {0.1}, {1, 2, 4, 8, 16});
        add(o.label.empty() ? "size" : o.label, {{64, 64}, {128, 128}, {256, 256}, {512, 512}}, {8}, {0.1}, {2});
        add(o.label.empty() ? "lights" : o.label, {base}, {1, 2, 4, 8, 16}, {0.1}, {2});
        add(o.label.empty() ? "density" : o.label, {base}, {8}, {0.0, 0.05, 0.1, 0.2, 0.4}, {2});
        return plan;
    }
    add(o.label.empty() ? "custom" : o.label, o.sizes.empty() ? std::vector<ImageSize>{{256, 256}} : o.sizes,
        o.lights.empty() ? std::vector<int>{8} : o.lights, o.densities.empty() ? std::vector<double>{0.1} : o.densities,
        o.threads.empty() ? std::vector<int>{std::max(1, cores)} : o.threads);
    return plan;
}

}  // namespace raycaster::apps
