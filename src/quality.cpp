#include "raycaster/quality.hpp"

#include <stdexcept>
#include <string>

namespace raycaster {

Quality parse_quality(std::string_view name) {
    if (name == "course") return Quality::course;
    if (name == "exact") return Quality::exact;
    if (name == "analytic") return Quality::analytic;
    if (name == "fine") return Quality::fine;
    if (name == "ultra") return Quality::ultra;
    throw std::invalid_argument("unknown quality '" + std::string(name) +
                                "' (expected course, exact, analytic, fine or ultra)");
}

std::string_view quality_name(Quality q) {
    switch (q) {
        case Quality::course: return "course";
        case Quality::exact: return "exact";
        case Quality::analytic: return "analytic";
        case Quality::fine: return "fine";
        case Quality::ultra: return "ultra";
    }
    return "unknown";
}

void apply_quality(Quality q, RenderOptions& options) {
    struct Preset {
        Visibility visibility;
        Shading shading;
        int samples;
    };
    Preset p = {.visibility = Visibility::course, .shading = Shading::course, .samples = 1};
    switch (q) {
        case Quality::course: p = {.visibility = Visibility::course, .shading = Shading::course, .samples = 1}; break;
        case Quality::exact: p = {.visibility = Visibility::exact, .shading = Shading::precise, .samples = 1}; break;
        case Quality::analytic:
            p = {.visibility = Visibility::exact, .shading = Shading::precise, .samples = 1};
            break;
        case Quality::fine: p = {.visibility = Visibility::exact, .shading = Shading::precise, .samples = 4}; break;
        case Quality::ultra: p = {.visibility = Visibility::exact, .shading = Shading::precise, .samples = 16}; break;
    }
    options.visibility = p.visibility;
    options.shading = p.shading;
    options.samples = p.samples;
    options.coverage = q == Quality::analytic ? Coverage::analytic : Coverage::samples;
}

RenderOptions quality_options(Quality q) {
    RenderOptions options;
    apply_quality(q, options);
    return options;
}

}  // namespace raycaster
