#include "apps/timing_options.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>

namespace raycaster::apps {

namespace {

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

std::vector<std::string_view> split_list(std::string_view text, std::string_view option) {
    std::vector<std::string_view> items;
    if (text.empty()) throw std::invalid_argument(std::string(option) + ": the list is empty");
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = text.find(',', start);
        const std::string_view item = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
        if (item.empty()) {
            throw std::invalid_argument(std::string(option) + ": empty item in " + quoted(text));
        }
        items.push_back(item);
        if (comma == std::string_view::npos) break;
        start = comma + 1;
    }
    return items;
}

// Whole-string integer, or nothing.
bool to_int64(std::string_view s, std::int64_t& v) {
    const char* end = s.data() + s.size();
    const auto [ptr, ec] = std::from_chars(s.data(), end, v);
    return ec == std::errc{} && ptr == end;
}

int parse_int(std::string_view s, std::string_view option, int min_value) {
    std::int64_t v = 0;
    if (!to_int64(s, v) || v < min_value || v > (std::int64_t{1} << 30)) {
        throw std::invalid_argument(std::string(option) + ": " + quoted(s) + " is not an integer >= " +
                                    std::to_string(min_value));
    }
    return static_cast<int>(v);
}

double parse_double(std::string_view s, std::string_view option) {
    // std::stod accepts leading spaces and trailing junk; demand the whole item.
    std::size_t used = 0;
    double v = 0;
    try {
        v = std::stod(std::string(s), &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != s.size() || s.empty() || s.front() == ' ' || !std::isfinite(v)) {
        throw std::invalid_argument(std::string(option) + ": " + quoted(s) + " is not a finite number");
    }
    return v;
}

}  // namespace

std::string_view peer_name(Peer peer) {
    switch (peer) {
        case Peer::naive: return "naive";
        case Peer::libtcod: return "libtcod";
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

std::vector<ImageSize> parse_size_list(std::string_view text, std::string_view option) {
    std::vector<ImageSize> sizes;
    for (const std::string_view item : split_list(text, option)) {
        const std::size_t x = item.find('x');
        std::int64_t w = 0, h = 0;
        if (x == std::string_view::npos || !to_int64(item.substr(0, x), w) || !to_int64(item.substr(x + 1), h) ||
            w < 1 || h < 1 || w > 65536 || h > 65536) {
            throw std::invalid_argument(std::string(option) + ": " + quoted(item) +
                                        " is not WIDTHxHEIGHT with both in 1..65536");
        }
        sizes.push_back({static_cast<int>(w), static_cast<int>(h)});
    }
    return sizes;
}

std::vector<int> parse_int_list(std::string_view text, std::string_view option, int min_value) {
    std::vector<int> values;
    for (const std::string_view item : split_list(text, option)) values.push_back(parse_int(item, option, min_value));
    return values;
}

std::vector<double> parse_double_list(std::string_view text, std::string_view option) {
    std::vector<double> values;
    for (const std::string_view item : split_list(text, option)) values.push_back(parse_double(item, option));
    return values;
}

std::string timing_usage() {
    return "timing: measures raycaster's render time over sweeps of scenes, lights and threads\n"
           "\n"
           "usage: timing [sweep options] [--csv FILE]\n"
           "       timing --sum [--sum-elements N] [--sum-threads LIST] [--reps N] [--csv FILE]\n"
           "       timing --accuracy [--seed N] [--reps N] [--csv FILE]\n"
           "\n"
           "Sweep options (lists are comma-separated; the product of the lists is measured):\n"
           "  --sizes WxH,...        generated scene sizes (default 256x256)\n"
           "  --lights N,...         light counts, in the assignment's layout (default 8)\n"
           "  --densities D,...      obstacle fraction of generated scenes, 0 <= D < 1 (default 0.1)\n"
           "  --threads N,...        thread counts for the parallel engines (default: the core count)\n"
           "  --engines E,...        sequential, lights, columns (default all three)\n"
           "  --layouts L,...        assignment (default) and/or cluster (8 lights near the left edge)\n"
           "  --column-chunks N,...  columns engine: 0 = one block per thread, N = chunks of N columns\n"
           "                         handed to whichever thread is free (default 0, the library's)\n"
           "  --strength S,...       light strength, the divisor in exp(-d^2/S) (default 1e5)\n"
           "  --scene FILE.png       measure this scene instead of generated ones (repeatable)\n"
           "  --peer P,...           also measure naive (prune off) and/or libtcod (FOV_SHADOW)\n"
           "  --reps N               measured runs per configuration (default 5)\n"
           "  --naive-reps N         measured runs of the naive peer, which takes seconds (default: --reps)\n"
           "  --warmup N             unmeasured runs before them (default 1)\n"
           "  --config-budget S      a run (engine and threads, or peer) repeats no more once its renders\n"
           "                         took S seconds (it keeps at least one); 0 = no limit (default)\n"
           "  --seed N               seed of the generated scenes (default 1)\n"
           "  --label NAME           the CSV's sweep column (default custom)\n"
           "  --csv FILE             write the CSV there (default stdout)\n"
           "  --no-progress          no progress bar on stderr (it only shows on a terminal)\n"
           "With none of --sizes, --lights, --densities, --threads, --layouts, --scene: the study's four\n"
           "default sweeps (threads, size, lights, density).\n"
           "\n"
           "Exit codes: 0 success; 1 a render failed or differed from the course-exact image;\n"
           "2 bad usage, or a part that is not built.\n";
}

TimingOptions parse_timing_options(const std::vector<std::string>& args) {
    TimingOptions o;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        std::string name = arg;
        std::string value;
        bool has_value = false;
        if (const std::size_t eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
            name = arg.substr(0, eq);
            value = arg.substr(eq + 1);
            has_value = true;
        }
        const auto take = [&]() -> std::string {
            if (has_value) return value;
            if (i + 1 >= args.size()) throw std::invalid_argument(name + ": a value is required");
            return args[++i];
        };
        const auto flag = [&] {
            if (has_value) throw std::invalid_argument(name + ": takes no value, got " + quoted(value));
        };
        if (name == "--help" || name == "-h") {
            flag();
            o.mode = TimingOptions::Mode::help;
        } else if (name == "--sum") {
            flag();
            o.mode = TimingOptions::Mode::sum;
        } else if (name == "--accuracy") {
            flag();
            o.mode = TimingOptions::Mode::accuracy;
        } else if (name == "--no-progress") {
            flag();
            o.progress = false;
        } else if (name == "--sizes") {
            o.sizes = parse_size_list(take(), name);
        } else if (name == "--lights") {
            o.lights = parse_int_list(take(), name, 0);
        } else if (name == "--densities") {
            o.densities = parse_double_list(take(), name);
            for (const double d : o.densities) {
                if (!(d >= 0.0 && d < 1.0)) {
                    throw std::invalid_argument(name + ": density " + std::to_string(d) + " is outside [0, 1)");
                }
            }
        } else if (name == "--threads") {
            o.threads = parse_int_list(take(), name, 1);
        } else if (name == "--engines") {
            o.engines.clear();
            const std::string list = take();  // the views below point into it
            for (const std::string_view item : split_list(list, name)) {
                try {
                    o.engines.push_back(parse_engine(item));
                } catch (const std::invalid_argument& e) {
                    throw std::invalid_argument(name + ": " + e.what());
                }
            }
        } else if (name == "--column-chunks") {
            o.column_chunks = parse_int_list(take(), name, 0);
        } else if (name == "--strength") {
            o.strengths = parse_double_list(take(), name);
            for (const double s : o.strengths) {
                if (!(s > 0.0)) throw std::invalid_argument(name + ": strength " + std::to_string(s) + " must be > 0");
            }
        } else if (name == "--layouts") {
            const std::string list = take();  // the views below point into it
            o.layouts.clear();
            for (const std::string_view item : split_list(list, name)) {
                if (item == "assignment") {
                    o.layouts.push_back(Layout::assignment);
                } else if (item == "cluster") {
                    o.layouts.push_back(Layout::cluster);
                } else {
                    throw std::invalid_argument(name + ": unknown layout " + quoted(item) +
                                                " (expected assignment or cluster)");
                }
            }
        } else if (name == "--scene") {
            const std::string file = take();
            if (file.empty()) throw std::invalid_argument(name + ": the file name is empty");
            o.scenes.push_back(file);
        } else if (name == "--peer") {
            const std::string list = take();  // the views below point into it
            for (const std::string_view item : split_list(list, name)) {
                if (item == "naive") {
                    o.peers.push_back(Peer::naive);
                } else if (item == "libtcod") {
                    o.peers.push_back(Peer::libtcod);
                } else {
                    throw std::invalid_argument(name + ": unknown peer " + quoted(item) + " (expected naive or libtcod)");
                }
            }
        } else if (name == "--label") {
            o.label = take();
            if (o.label.empty() || o.label.find_first_of(",\"\n\r") != std::string::npos) {
                throw std::invalid_argument(name + ": " + quoted(o.label) + " must be non-empty, without , \" or line breaks");
            }
        } else if (name == "--reps") {
            o.reps = parse_int(take(), name, 1);
        } else if (name == "--naive-reps") {
            o.naive_reps = parse_int(take(), name, 1);
        } else if (name == "--config-budget") {
            const std::string text = take();
            o.config_budget = parse_double(text, name);
            if (o.config_budget < 0) {
                throw std::invalid_argument(name + ": " + quoted(text) + " must be >= 0 seconds");
            }
        } else if (name == "--warmup") {
            o.warmup = parse_int(take(), name, 0);
        } else if (name == "--seed") {
            const std::string text = take();
            std::uint64_t seed = 0;
            const char* end = text.data() + text.size();
            const auto [ptr, ec] = std::from_chars(text.data(), end, seed);
            if (ec != std::errc{} || ptr != end || text.empty()) {
                throw std::invalid_argument(name + ": " + quoted(text) + " is not a non-negative integer");
            }
            o.seed = seed;
        } else if (name == "--csv") {
            o.csv = take();
            if (o.csv.empty()) throw std::invalid_argument(name + ": the file name is empty");
        } else if (name == "--sum-elements") {
            const std::string text = take();
            std::int64_t n = 0;
            if (!to_int64(text, n) || n < 1 || n > (std::int64_t{1} << 34)) {
                throw std::invalid_argument(name + ": " + quoted(text) + " is not an integer in 1..2^34");
            }
            o.sum_elements = static_cast<std::uint64_t>(n);
        } else if (name == "--sum-threads") {
            o.sum_threads = parse_int_list(take(), name, 1);
        } else {
            throw std::invalid_argument("unknown option " + quoted(arg) + " (see --help)");
        }
    }
    // Deduplicate engines and peers: asking twice measures once.
    std::vector<Engine> engines;
    for (const Engine e : o.engines) {
        if (std::find(engines.begin(), engines.end(), e) == engines.end()) engines.push_back(e);
    }
    o.engines = engines;
    std::vector<Peer> peers;
    for (const Peer p : o.peers) {
        if (std::find(peers.begin(), peers.end(), p) == peers.end()) peers.push_back(p);
    }
    o.peers = peers;
    if (o.sum_threads.empty()) o.sum_threads = {1, 2, 4, 10, 100, 1000};
    return o;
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
