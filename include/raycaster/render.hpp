// The entry points: render a scene lit by point lights.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"

namespace raycaster {

// How the work is scheduled. Every engine produces the same bits.
enum class Engine {
    sequential,  // one thread, no threading code at all
    lights,      // pthreads, each a contiguous share of the lights, added band by band under a mutex per band
    columns,     // pthreads, each a contiguous block of columns (or chunks: column_chunk)
};

// "sequential", "lights" or "columns". Throws std::invalid_argument otherwise.
Engine parse_engine(std::string_view name);
std::string_view engine_name(Engine engine);

// Which pixels a light reaches (see raycaster.hpp and the README for each rule).
enum class Visibility {
    course,  // the course's walk, bit for bit (the default)
    exact,   // the open segment between pixel centres crosses no obstacle interior
    fast,    // an O(1)-per-pixel approximation
};

// How contributions are summed.
enum class Shading {
    course,   // each light truncated to 8 bits, summed saturating (the default)
    precise,  // summed unrounded (fixed point), rounded once at the end
};

Visibility parse_visibility(std::string_view name);  // throws std::invalid_argument
Shading parse_shading(std::string_view name);        // throws std::invalid_argument
std::string_view visibility_name(Visibility v);
std::string_view shading_name(Shading s);

// The columns engine's default: one contiguous block per thread (the assignment's).
// Measured against chunks of 8, 16 and 64 columns handed to whichever thread is
// free, on the course's 400 x 400 scenes and generated 256 x 256 ones with spread
// and clustered lights (README, "How the course model runs fast"): blocks were as
// fast or faster everywhere (chunks of 64: 0-3% slower; of 16: about 10%).
inline constexpr int kDefaultColumnChunk = 0;

struct RenderOptions {
    Engine engine = Engine::sequential;  // which scheduler runs the kernel
    int max_threads = 1;                 // upper bound on threads for the parallel engines; >= 1
    int column_chunk = kDefaultColumnChunk;  // columns engine: 0 gives each thread one
                           // contiguous block (the assignment's); N > 0 hands out chunks of N
                           // columns to whichever thread is free, for uneven work or cores
    bool prune = true;  // exact shortcuts (radius cull, obstacle-free boxes, saturation);
                        // false walks every (pixel, light) pair: the reference path
    Visibility visibility = Visibility::course;  // which visibility rule decides shadows
    Shading shading = Shading::course;           // how contributions are summed
    int samples = 1;  // N: N x N stratified points per receiving pixel (exact visibility); >= 1
    // Called with the fraction of the work done (0 < fraction <= 1, never
    // decreasing), once per light, band or column piece finished, never per
    // pixel; from the engine's threads, one call at a time; empty: no calls.
    // It must not throw. The CLI draws its progress bar with it.
    std::function<void(double fraction)> progress = {};

    // True when these options ask for nothing but the course model.
    bool course_model() const {
        return visibility == Visibility::course && shading == Shading::course && samples == 1;
    }
};

// What a render did, summed over all threads. Counts are of (pixel, light) pairs.
struct RenderStats {
    std::uint64_t pairs_considered = 0;  // pairs inside the image and some light's region
    std::uint64_t obstacle_pixels = 0;   // pairs skipped because the pixel is solid (within the cull)
    std::uint64_t culled_by_radius = 0;  // pairs whose contribution truncates to 0 (solid or not:
                                         // the cull is applied first, a row at a time)
    std::uint64_t saturated = 0;         // pairs skipped because the pixel was already white
    std::uint64_t adjacent = 0;          // pairs lit because P is within one pixel of L
    std::uint64_t clear_boxes = 0;       // pairs lit because no obstacle lies between light and region
    std::uint64_t map_decided = 0;       // pairs decided by the light's shadow map, without a walk
    std::uint64_t walks = 0;             // course walks performed (the map's "unknown" fallbacks)
    std::uint64_t steps = 0;             // steps taken by those walks
    std::uint64_t shadowed = 0;          // pairs found in shadow (by map or walk)
    std::uint64_t map_cells = 0;         // obstacle cells entered into shadow maps
    int threads = 0;                     // threads the engine started (0 for sequential)
    double prepare_seconds = 0;          // building the obstacle tables
    double light_seconds = 0;            // accumulating light (and, for the parallel engines, shading)
    double shade_seconds = 0;            // the final shading pass (0 for the parallel engines: their
                                         // threads shade as they go)
};

// Renders `scene` lit by `lights`. With the default options this is the course
// model: each non-obstacle pixel receives the saturating sum of the contributions
// of the lights whose course walk reaches it, shaded by the scene's own colour;
// obstacle pixels are black (see raycaster.hpp for the rules). Other visibility,
// shading and samples options select the accuracy modes (README, quality.hpp).
// Zero lights give a black image.
// Throws std::invalid_argument when options.max_threads < 1, column_chunk < 0 or
// samples is out of range (or > 1 without exact visibility), when the scene is
// empty, or when a light lies outside the scene, has a strength that is not finite
// and positive, or a radius outside [0, kMaxLightRadius]; std::system_error when a
// thread cannot be started (the threads already started are joined first).
Image render(const Image& scene, const std::vector<Light>& lights, const RenderOptions& options = {},
             RenderStats* stats = nullptr);

// The assignment's three entry points, each equal to render() with that engine.
Image raycast_sequential(const Image& scene, const std::vector<Light>& lights);
Image raycast_parallel_lights(const Image& scene, const std::vector<Light>& lights, int max_threads);
Image raycast_parallel_columns(const Image& scene, const std::vector<Light>& lights, int max_threads);

}  // namespace raycaster
