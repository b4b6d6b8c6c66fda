// Compiled by compile_check.cmake: as it is, it must compile (the designated
// spellings); with -DRAYCASTER_POSITIONAL=n each positional spelling n must fail.
#include "raycaster/render.hpp"

using raycaster::Engine;
using raycaster::RenderOptions;

RenderOptions named() { return {.engine = Engine::lights, .max_threads = 3, .prune = false}; }
raycaster::Image named_argument(const raycaster::Image& scene) {
    return raycaster::render(scene, {}, {.engine = Engine::columns, .max_threads = 2, .column_chunk = 4});
}

#if RAYCASTER_POSITIONAL == 1
RenderOptions positional() {
    const RenderOptions o{Engine::lights, 3, false};
    return o;
}
#elif RAYCASTER_POSITIONAL == 2
RenderOptions positional() {
    const RenderOptions o{{}, Engine::lights, 3};  // skipping the guard with {}
    return o;
}
#elif RAYCASTER_POSITIONAL == 3
raycaster::Image positional(const raycaster::Image& scene) {
    return raycaster::render(scene, {}, {Engine::sequential, 1, false});  // the spelling of issue 11
}
#endif
