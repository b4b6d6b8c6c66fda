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
};

// How contributions are summed.
enum class Shading {
    course,   // each light truncated to 8 bits, summed saturating (the default)
    precise,  // summed unrounded (fixed point), rounded once at the end
};

// How much of a pixel a light reaches (issue 14).
enum class Coverage {
    samples,   // N x N points per pixel (RenderOptions::samples; 1: the centre alone), the default
    analytic,  // the exact fraction of the pixel's square that sees the light's centre, times the
               // contribution at the pixel's centre (docs/accuracy.md; visibility/coverage.hpp
               // states the error bound: below 1e-14 of the fraction)
};

Visibility parse_visibility(std::string_view name);  // throws std::invalid_argument
Shading parse_shading(std::string_view name);        // throws std::invalid_argument
Coverage parse_coverage(std::string_view name);      // "samples" or "analytic"; throws std::invalid_argument
std::string_view visibility_name(Visibility v);
std::string_view shading_name(Shading s);
std::string_view coverage_name(Coverage c);

// The columns engine's default: one contiguous block per thread (the assignment's).
// Measured against chunks of 8, 16 and 64 columns handed to whichever thread is
// free, on the course's 400 x 400 scenes and generated 256 x 256 ones with spread
// and clustered lights (README, "How the course model runs fast"): blocks were as
// fast or faster everywhere (chunks of 64: 0-3% slower; of 16: about 10%).
inline constexpr int kDefaultColumnChunk = 0;

// The type of RenderOptions' first member, which makes positional braces such as
// RenderOptions{Engine::lights, 3} fail to compile: the first value would have to
// become a NamedFieldsOnly, which nothing converts to (its constructor is explicit,
// so not even {} does). Name the fields instead:
// RenderOptions{.engine = Engine::lights, .max_threads = 3}. Positional fields
// shift silently when one is added in the middle (issue 11: a `false` meant for
// prune landed in column_chunk).
struct NamedFieldsOnly {
    explicit NamedFieldsOnly() = default;
};

struct RenderOptions {
    [[no_unique_address]] NamedFieldsOnly named_fields_only{};  // the guard above; never set it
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
    // analytic: each open pixel receives, from each point light, the contribution at
    // its centre times the exact fraction of its square that sees the light's centre.
    // Needs exact visibility, precise shading, samples == 1 and point lights (radius
    // 0): validate() refuses anything else, naming the field and its value.
    Coverage coverage = Coverage::samples;
    // Called with the fraction of the work done (0 < fraction <= 1, never
    // decreasing), once per light, band or column piece finished, never per
    // pixel; from the engine's threads, one call at a time; empty: no calls.
    // It must not throw. The CLI draws its progress bar with it.
    std::function<void(double fraction)> progress = {};

    // True when these options ask for nothing but the course model.
    bool course_model() const {
        return visibility == Visibility::course && shading == Shading::course && samples == 1 &&
               coverage == Coverage::samples;
    }
};

// What a render did, summed over all threads. Counts are of (pixel, light) pairs.
struct RenderStats {
    std::uint64_t pairs_considered = 0;  // pairs inside the image and some light's region
    std::uint64_t culled_by_radius = 0;  // pairs whose contribution truncates to 0 (solid or not)
    std::uint64_t obstacle_pixels = 0;   // pairs skipped because the pixel is solid (walking paths only;
                                         // the sweep lights solid pixels too, and they shade to black)
    std::uint64_t saturated = 0;         // pairs skipped because the pixel was already white (sampled modes)
    std::uint64_t adjacent = 0;          // pairs lit because P is within one pixel of L (walking paths)
    std::uint64_t clear_boxes = 0;       // pairs lit because no obstacle lies between light and pixel:
                                         // a whole reach found clear, or a sampled pixel's box (0 when
                                         // the scene has no obstacle near its lights: nothing is tested)
    std::uint64_t lit = 0;               // pairs that received the light
    std::uint64_t shadowed = 0;          // pairs within the cull found in shadow (solid pixels included
                                         // on the sweep's paths)
    std::uint64_t walks = 0;             // segments walked cell by cell: the course walk where the sweep
                                         // cannot decide (or every pair without pruning), exact traversals
    std::uint64_t steps = 0;             // cells entered by those walks
    std::uint64_t sweep_steps = 0;       // visibility sweep: octant columns or rows swept
    std::uint64_t sweep_windows = 0;     // lit windows visited, summed over the steps
    std::uint64_t sweep_runs = 0;        // lit runs emitted
    std::uint64_t sweep_cells = 0;       // solid cells that cut a window
    std::uint64_t sweep_clear_quadrants = 0;  // quadrants lit whole without a sweep (no obstacle near);
                                              // per piece under the column engine
    // Analytic coverage (Coverage::analytic), pairs within the light's reach; full and
    // empty are decided by the integer sweep, partial pixels get their area in double.
    std::uint64_t coverage_full = 0;     // open or solid pixels wholly lit (f = 1), as the sweep's lit
    std::uint64_t coverage_empty = 0;    // pixels wholly shadowed (f = 0)
    std::uint64_t coverage_partial = 0;  // open pixels a shadow edge crosses (0 < f < 1), area computed
    int threads = 0;                     // threads the engine started (0 for sequential)
    int column_pieces = 0;               // columns engine: the pieces its threads lit, one block per
                                         // thread or chunks of column_chunk columns (0 for the others)
    double prepare_seconds = 0;          // the lights' reach and the kernel's tables (with sampled
                                         // lights, also the obstacle map and its summed-area table)
    double light_seconds = 0;            // the obstacle map (without sampled lights; built by the
                                         // engine's threads), visibility and accumulating light (and,
                                         // for the parallel engines, shading)
    double shade_seconds = 0;            // the final shading pass (0 for the parallel engines: their
                                         // threads shade as they go)
};

// The one check of a render's inputs, which render() makes first and the CLI makes
// before it starts (no range is checked twice in two places): the scene is not
// empty; every light lies inside it with a finite strength > 0 (validate_lights);
// options.max_threads >= 1, column_chunk >= 0, samples >= 1; and, for the
// accuracy modes (options not course_model()), samples at most 64 and > 1 only
// with exact visibility, every light's radius finite and in [0, kMaxLightRadius];
// analytic coverage only with exact visibility, precise shading, samples 1 and
// point lights.
// Throws std::invalid_argument naming the field and the value.
void validate(const Image& scene, const std::vector<Light>& lights, const RenderOptions& options);

// Renders `scene` lit by `lights`. With the default options this is the course
// model: each non-obstacle pixel receives the saturating sum of the contributions
// of the lights whose course walk reaches it, shaded by the scene's own colour;
// obstacle pixels are black (see raycaster.hpp for the rules). Other visibility,
// shading and samples options select the accuracy modes (README, quality.hpp).
// Zero lights give a black image.
// Throws std::invalid_argument when validate() does; std::system_error when a
// thread cannot be started (the threads already started are joined first). An
// exception inside a worker thread is rethrown after the joins, of the same kind,
// its message prefixed with the thread's share ("light engine, thread 1 of 2
// (lights 4-7): ", "columns engine, thread 0 of 3 (columns 0-7): ").
Image render(const Image& scene, const std::vector<Light>& lights, const RenderOptions& options = {},
             RenderStats* stats = nullptr);

// The assignment's three entry points, each equal to render() with that engine.
Image raycast_sequential(const Image& scene, const std::vector<Light>& lights);
Image raycast_parallel_lights(const Image& scene, const std::vector<Light>& lights, int max_threads);
Image raycast_parallel_columns(const Image& scene, const std::vector<Light>& lights, int max_threads);

}  // namespace raycaster
