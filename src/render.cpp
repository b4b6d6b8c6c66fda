// The dispatcher: validates the inputs once, prepares what every engine shares,
// and hands the job to the chosen scheduler.
#include "raycaster/render.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <stdexcept>
#include <string>

#include "engines/engines.hpp"
#include "engines/threads.hpp"
#include "modes.hpp"

namespace raycaster {

Engine parse_engine(std::string_view name) {
    if (name == "sequential") return Engine::sequential;
    if (name == "lights") return Engine::lights;
    if (name == "columns") return Engine::columns;
    throw std::invalid_argument("unknown engine '" + std::string(name) +
                                "' (expected sequential, lights or columns)");
}

Visibility parse_visibility(std::string_view name) {
    if (name == "course") return Visibility::course;
    if (name == "exact") return Visibility::exact;
    throw std::invalid_argument("unknown visibility '" + std::string(name) + "' (expected course or exact)");
}

Shading parse_shading(std::string_view name) {
    if (name == "course") return Shading::course;
    if (name == "precise") return Shading::precise;
    throw std::invalid_argument("unknown shading '" + std::string(name) + "' (expected course or precise)");
}

Coverage parse_coverage(std::string_view name) {
    if (name == "samples") return Coverage::samples;
    if (name == "analytic") return Coverage::analytic;
    throw std::invalid_argument("unknown coverage '" + std::string(name) + "' (expected samples or analytic)");
}

std::string_view coverage_name(Coverage c) {
    switch (c) {
        case Coverage::samples: return "samples";
        case Coverage::analytic: return "analytic";
    }
    return "unknown";
}

std::string_view visibility_name(Visibility v) {
    switch (v) {
        case Visibility::course: return "course";
        case Visibility::exact: return "exact";
    }
    return "unknown";
}

std::string_view shading_name(Shading s) {
    switch (s) {
        case Shading::course: return "course";
        case Shading::precise: return "precise";
    }
    return "unknown";
}

std::string_view engine_name(Engine engine) {
    switch (engine) {
        case Engine::sequential: return "sequential";
        case Engine::lights: return "lights";
        case Engine::columns: return "columns";
    }
    return "unknown";
}

void validate(const Image& scene, const std::vector<Light>& lights, const RenderOptions& options) {
    if (options.max_threads < 1) {
        throw std::invalid_argument("max_threads must be at least 1, got " + std::to_string(options.max_threads));
    }
    if (scene.empty()) {
        throw std::invalid_argument("scene is empty (" + std::to_string(scene.width()) + "x" +
                                    std::to_string(scene.height()) + ")");
    }
    if (options.column_chunk < 0) {
        throw std::invalid_argument("column_chunk must be 0 or more, got " + std::to_string(options.column_chunk));
    }
    if (options.samples < 1) {
        throw std::invalid_argument("samples must be at least 1, got " + std::to_string(options.samples));
    }
    validate_lights(lights, scene);
    if (!options.course_model()) detail::validate_modes(options, lights);
}

Image render(const Image& scene, const std::vector<Light>& lights, const RenderOptions& options,
             RenderStats* stats) {
    validate(scene, lights, options);
    // The workers of a parallel engine wake while the scene is prepared (threads.hpp):
    // the light engine runs a thread per light at most, the column engine splits
    // columns whatever the light count.
    const bool threaded = (options.engine == Engine::lights && lights.size() > 1) ||
                          (options.engine == Engine::columns && !lights.empty());
    if (threaded && options.max_threads > 1) {
        detail::warm_pooled_threads(static_cast<std::size_t>(options.max_threads) - 1);
    }
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    std::vector<detail::PreparedLight> prepared;
    prepared.reserve(lights.size());
    const detail::Box image{0, 0, scene.width(), scene.height()};
    for (const Light& light : lights) prepared.push_back(detail::prepare_light(light, image));
    // The kernel reads obstacles only within the lights' reach (all of the image
    // without pruning; light_plan), and the engine's threads build that part of the
    // map together, first thing (RenderJob::prepare). Sampled lights instead test
    // the box between each pixel and the light's samples, through the summed-area
    // table, which needs the map whole, here.
    std::vector<detail::Box> active;
    bool sampled = false;
    for (const detail::PreparedLight& p : prepared) {
        const detail::LightPlan plan = detail::light_plan(p, options, image);
        sampled = sampled || plan.sampled;
        if (plan.max_d2 >= 0) active.push_back(plan.reach);
    }
    detail::ObstacleMap obstacles = sampled ? detail::ObstacleMap(scene)
                                            : detail::ObstacleMap(scene, active, detail::ObstacleMap::Deferred{});
    const detail::LightKernel kernel(scene, obstacles, prepared, options);
    const double prepare_seconds = std::chrono::duration<double>(clock::now() - t0).count();

    RenderStats local;
    RenderStats& s = stats ? *stats : local;
    s = RenderStats{};
    s.prepare_seconds = prepare_seconds;
    const detail::RenderJob job{.kernel = kernel,
                                .prepare = [&obstacles] { obstacles.build(); },
                                .image = image,
                                .lights = prepared,
                                .max_threads = options.max_threads,
                                .column_chunk = options.column_chunk,
                                .progress = options.progress};
    switch (options.engine) {
        case Engine::sequential: return detail::run_sequential(job, s);
        case Engine::lights: return detail::run_parallel_lights(job, s);
        case Engine::columns: return detail::run_parallel_columns(job, s);
    }
    throw std::invalid_argument("unknown engine value " + std::to_string(static_cast<int>(options.engine)));
}

Image raycast_sequential(const Image& scene, const std::vector<Light>& lights) {
    return render(scene, lights, {.engine = Engine::sequential, .max_threads = 1});
}

Image raycast_parallel_lights(const Image& scene, const std::vector<Light>& lights, int max_threads) {
    return render(scene, lights, {.engine = Engine::lights, .max_threads = max_threads});
}

Image raycast_parallel_columns(const Image& scene, const std::vector<Light>& lights, int max_threads) {
    // column_chunk 0: the assignment's contiguous blocks.
    return render(scene, lights, {.engine = Engine::columns, .max_threads = max_threads, .column_chunk = 0});
}

}  // namespace raycaster
