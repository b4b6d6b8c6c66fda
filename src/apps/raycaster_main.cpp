// raycaster: the command-line face of the library.
//
// Exit codes: 0 success; 1 runtime or I/O failure (e.g. the output cannot be
// written); 2 bad usage or bad input (options, scene, lights).
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "apps/default_scene.hpp"
#include "raycaster/png.hpp"
#include "raycaster/render.hpp"

namespace {

using namespace raycaster;

constexpr int kExitFailure = 1;
constexpr int kExitUsage = 2;

// "X,Y,STRENGTH[,#RRGGBB]"
Light parse_light_option(const std::string& text) {
    std::vector<std::string> parts;
    std::stringstream in(text);
    for (std::string part; std::getline(in, part, ',');) parts.push_back(part);
    const std::string prefix = "--light '" + text + "': ";
    if (parts.size() != 3 && parts.size() != 4) {
        throw std::invalid_argument(prefix + "expected X,Y,STRENGTH[,#RRGGBB]");
    }
    auto integer = [&](const std::string& s, const char* field) {
        std::size_t used = 0;
        long v = 0;
        try {
            v = std::stol(s, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != s.size() || s.empty() || v < 0 || v > (1L << 30)) {
            throw std::invalid_argument(prefix + field + " must be a non-negative integer, got '" + s + "'");
        }
        return static_cast<int>(v);
    };
    Light light;
    light.position.x = integer(parts[0], "X");
    light.position.y = integer(parts[1], "Y");
    std::size_t used = 0;
    try {
        light.strength = std::stod(parts[2], &used);
    } catch (const std::exception&) {
        used = 0;
    }
    if (used != parts[2].size() || parts[2].empty()) {
        throw std::invalid_argument(prefix + "STRENGTH must be a number, got '" + parts[2] + "'");
    }
    if (parts.size() == 4) {
        try {
            light.color = parse_hex_color(parts[3]);
        } catch (const std::invalid_argument& e) {
            throw std::invalid_argument(prefix + e.what());
        }
    }
    return light;
}

void print_stats(const RenderStats& s, std::ostream& out) {
    out << "threads            " << s.threads << "\n"
        << "pairs considered   " << s.pairs_considered << "\n"
        << "  obstacle pixels  " << s.obstacle_pixels << "\n"
        << "  culled by radius " << s.culled_by_radius << "\n"
        << "  already white    " << s.saturated << "\n"
        << "  adjacent         " << s.adjacent << "\n"
        << "  clear boxes      " << s.clear_boxes << "\n"
        << "  walks            " << s.walks << " (" << s.shadowed << " shadowed)\n"
        << "steps              " << s.steps << "\n"
        << "prepare seconds    " << s.prepare_seconds << "\n"
        << "light seconds      " << s.light_seconds << "\n"
        << "shade seconds      " << s.shade_seconds << "\n";
}

int run(int argc, char** argv) {
    CLI::App app{"raycaster: light a 2D scene with point lights (the course model, bit for bit)"};
    std::string scene_path;
    std::string lights_path;
    std::vector<std::string> light_texts;
    std::string output = "raycast.png";
    std::string engine_text = "sequential";
    long threads = static_cast<long>(sysconf(_SC_NPROCESSORS_ONLN));
    if (threads < 1) threads = 1;
    bool stats = false;
    bool no_prune = false;

    app.add_option("scene", scene_path, "Scene PNG (dark pixels, r+g+b < 10, are obstacles); "
                                        "without it an embedded default scene is rendered");
    app.add_option("--lights", lights_path, "Lights JSON file: {\"lights\": [{\"x\":..,\"y\":..,"
                                            "\"color\":[r,g,b] or \"#rrggbb\",\"strength\":..}]}");
    app.add_option("--light", light_texts, "A light X,Y,STRENGTH[,#RRGGBB] (white by default); repeatable");
    app.add_option("-o,--output", output, "Output PNG")->capture_default_str();
    app.add_option("--engine", engine_text, "sequential, lights or columns")
        ->check(CLI::IsMember({"sequential", "lights", "columns"}))
        ->capture_default_str();
    app.add_option("--threads", threads, "Maximum threads for the parallel engines (default: the core count)")
        ->check(CLI::PositiveNumber)
        ->capture_default_str();
    app.add_flag("--stats", stats, "Print what the render did and where the time went to stderr");
    app.add_flag("--no-prune", no_prune, "Walk every (pixel, light) pair: the slow reference path");

    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int code = app.exit(e);
        return code == 0 ? 0 : kExitUsage;
    }

    Image scene;
    std::vector<Light> lights;
    try {
        if (scene_path.empty()) {
            scene = apps::default_scene();
            if (lights_path.empty() && light_texts.empty()) lights = apps::default_lights();
        } else {
            scene = read_png(scene_path);
        }
        if (!lights_path.empty()) lights = load_lights_file(lights_path);
        for (const std::string& text : light_texts) lights.push_back(parse_light_option(text));
        if (!scene_path.empty() && lights_path.empty() && light_texts.empty()) {
            throw std::invalid_argument("no lights given for " + scene_path +
                                        ": use --lights FILE.json or --light X,Y,STRENGTH[,#RRGGBB]");
        }
        try {
            validate_lights(lights, scene);
        } catch (const std::invalid_argument& e) {
            const std::string source = lights_path.empty() ? "--light" : lights_path + " / --light";
            throw std::invalid_argument(source + ": " + e.what());
        }
    } catch (const std::exception& e) {
        std::cerr << "raycaster: error: " << e.what() << "\n";
        return kExitUsage;
    }

    try {
        RenderOptions options;
        options.engine = parse_engine(engine_text);
        options.max_threads = threads > (1L << 20) ? (1 << 20) : static_cast<int>(threads);
        options.prune = !no_prune;
        RenderStats render_stats;
        const auto t0 = std::chrono::steady_clock::now();
        const Image out = render(scene, lights, options, &render_stats);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        write_png(output, out);
        std::cout << "wrote " << output << " (" << out.width() << "x" << out.height() << ", " << lights.size()
                  << (lights.size() == 1 ? " light" : " lights") << ", " << engine_name(options.engine) << " engine, "
                  << seconds * 1e3 << " ms)\n";
        if (stats) print_stats(render_stats, std::cerr);
    } catch (const std::exception& e) {
        std::cerr << "raycaster: error: " << e.what() << "\n";
        return kExitFailure;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
