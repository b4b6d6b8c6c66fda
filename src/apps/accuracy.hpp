// The accuracy study (issue 4): what accuracy costs in time.
//
// `timing --accuracy --csv F` renders a fixed set of generated scenes in each mode
// and compares every render with a ground truth (exact visibility, precise shading,
// 16 x 16 samples per pixel, area lights sampled). See accuracy.cpp for the scenes,
// the modes and the metrics.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "raycaster/image.hpp"
#include "raycaster/light.hpp"
#include "apps/timing_csv.hpp"
#include "raycaster/render.hpp"

namespace raycaster::apps {

// Runs the study and writes its CSV to `csv_path` (rows: mode, scene, seconds
// (median of `reps` renders), mean_abs_error, max_abs_error,
// pct_pixels_off_by_more_than_2, psnr; the harness's CSV writer and context
// lines (timing_csv.hpp: `context`, then a "study" line with the seed and reps)), and a
// summary to stdout; with an empty path (or "-") the CSV goes to stdout and the
// summary to stderr. Returns 0 on success, 1 when the CSV cannot be written or the
// ground truth fails its convergence check, 2 when reps < 1 (each with a message on
// stderr).
int run_accuracy_study(const std::string& csv_path, std::uint64_t seed, int reps, const RunContext& context);

// One scene of the study.
struct StudyScene {
    std::string name;
    Image image;
    std::vector<Light> lights;  // radius > 0 marks an area light
};

// The study's scenes for `seed`, each `width` x `height` (the study uses 96 x 64;
// tests may ask for smaller ones). Throws std::invalid_argument when width < 16 or
// height < 16.
std::vector<StudyScene> study_scenes(std::uint64_t seed, int width = 96, int height = 64);

// How far `actual` is from `truth`, over every channel of every pixel.
struct ErrorStats {
    double mean_abs = 0;      // mean |difference|, 0-255
    int max_abs = 0;          // largest |difference|
    double pct_off_by_2 = 0;  // % of pixels with some channel off by more than 2
    double psnr = 0;          // 10 log10(255^2 / MSE) in dB; +infinity when equal
};
// Precondition: both images have the same size. Throws std::invalid_argument otherwise.
ErrorStats compare_images(const Image& truth, const Image& actual);

// The study's ground truth for a scene lit by `lights`: analytic coverage (exact
// visibility, precise shading, the exact lit area of every pixel) when every light
// is a point, and sampled_truth_options() when some light has an area (analytic
// coverage covers point lights only). Analytic coverage became the truth because
// N x N samples converge to it: against 64 x 64 samples it errs less than 16 x 16
// does (docs/accuracy.md has the measurement).
RenderOptions ground_truth_options(const std::vector<Light>& lights);
// Exact visibility, precise shading, 16 x 16 samples (area lights sampled).
RenderOptions sampled_truth_options();

}  // namespace raycaster::apps
