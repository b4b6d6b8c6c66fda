// Named combinations of the accuracy options (--quality), from cheapest to most
// accurate. Each preset sets RenderOptions::visibility, shading, samples and
// coverage, and nothing else (engine, threads and pruning are left as they are):
//
// | preset   | visibility | shading | samples  | what it is for                                      |
// |----------|------------|---------|----------|-----------------------------------------------------|
// | course   | course     | course  | 1        | the course's reference model, bit for bit (default)  |
// | exact    | exact      | precise | 1        | exact centre-to-centre shadows, faint lights kept    |
// | analytic | exact      | precise | analytic | exact area of each pixel lit, at about exact's cost  |
// | fine     | exact      | precise | 4        | 4 x 4 samples: anti-aliased edges, soft area lights  |
// | ultra    | exact      | precise | 16       | 16 x 16 samples: area lights' ground truth           |
//
// Area lights (Light::radius > 0) are sampled only with exact visibility, so they
// cast soft shadows from `exact` upwards; `analytic` covers point lights only and
// refuses area lights (use `fine` or `ultra` for those).
#pragma once

#include <string_view>

#include "raycaster/render.hpp"

namespace raycaster {

enum class Quality { course, exact, analytic, fine, ultra };

// "course", "exact", "analytic", "fine" or "ultra". Throws std::invalid_argument
// naming the value and the accepted names otherwise.
Quality parse_quality(std::string_view name);
std::string_view quality_name(Quality q);

// Sets options.visibility, shading, samples and coverage from the table above.
void apply_quality(Quality q, RenderOptions& options);

// The options of a preset, all other fields at their defaults.
RenderOptions quality_options(Quality q);

}  // namespace raycaster
