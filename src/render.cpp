// The dispatcher: validates the inputs once, prepares what every engine shares,
// and hands the job to the chosen scheduler.
#include "raycaster/render.hpp"

#include <chrono>
#include <stdexcept>
#include <string>

#include "engines/engines.hpp"

namespace raycaster {

Engine parse_engine(std::string_view name) {
    if (name == "sequential") return Engine::sequential;
    if (name == "lights") return Engine::lights;
    if (name == "columns") return Engine::columns;
    throw std::invalid_argument("unknown engine '" + std::string(name) +
                                "' (expected sequential, lights or columns)");
}

std::string_view engine_name(Engine engine) {
    switch (engine) {
        case Engine::sequential: return "sequential";
        case Engine::lights: return "lights";
        case Engine::columns: return "columns";
    }
    return "unknown";
}

Image render(const Image& scene, const std::vector<Light>& lights, const RenderOptions& options,
             RenderStats* stats) {
    if (options.max_threads < 1) {
        throw std::invalid_argument("max_threads must be at least 1, got " + std::to_string(options.max_threads));
    }
    if (scene.empty()) {
        throw std::invalid_argument("scene is empty (" + std::to_string(scene.width()) + "x" +
                                    std::to_string(scene.height()) + ")");
    }
    validate_lights(lights, scene);

    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    const detail::ObstacleMap obstacles(scene);
    std::vector<detail::PreparedLight> prepared;
    prepared.reserve(lights.size());
    for (const Light& light : lights) prepared.push_back(detail::prepare_light(light, obstacles.bounds()));
    const double prepare_seconds = std::chrono::duration<double>(clock::now() - t0).count();

    RenderStats local;
    RenderStats& s = stats ? *stats : local;
    s = RenderStats{};
    s.prepare_seconds = prepare_seconds;
    const detail::RenderJob job{scene, obstacles, prepared, options.prune, options.max_threads};
    switch (options.engine) {
        case Engine::sequential: return detail::run_sequential(job, s);
        case Engine::lights: return detail::run_parallel_lights(job, s);
        case Engine::columns: return detail::run_parallel_columns(job, s);
    }
    throw std::invalid_argument("unknown engine value " + std::to_string(static_cast<int>(options.engine)));
}

Image raycast_sequential(const Image& scene, const std::vector<Light>& lights) {
    return render(scene, lights, {Engine::sequential, 1});
}

Image raycast_parallel_lights(const Image& scene, const std::vector<Light>& lights, int max_threads) {
    return render(scene, lights, {Engine::lights, max_threads});
}

Image raycast_parallel_columns(const Image& scene, const std::vector<Light>& lights, int max_threads) {
    return render(scene, lights, {Engine::columns, max_threads});
}

}  // namespace raycaster
