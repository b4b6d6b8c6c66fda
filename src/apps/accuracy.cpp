// The accuracy study.
//
// Scenes (96 x 64, generated from the seed with apps::Rng, so the same seed gives
// the same pixels with any standard library). The floor is a
// pattern of light tones (so shading is not a constant); obstacles are black:
//   rooms      1-pixel walls on a 3 x 2 grid of rooms, each wall with a 3-pixel door
//              at a random place; 3 point lights in different rooms.
//   pillars    about 60 pillars of 1 x 1 to 3 x 3 pixels at random places; 2 point
//              lights.
//   diagonals  a dozen 1-pixel lines at random slopes (Bresenham), the kind of
//              obstacle whose cells touch only at corners; 2 point lights.
//   soft       a wall with a gap and a few pillars, lit by 2 area lights
//              (radius 2.5 and 4 pixels): the scene that calls for soft shadows.
//   slits      solid but for 2-pixel channels running from each of 2 point lights
//              to random points of the border: light that travels far only along
//              narrow openings, as in the course's own large_dense.png.
// Lights keep their 3 x 3 block open.
//
// Modes (visibility / shading / samples; "points" = every light's radius set to 0):
//   course         course / course / 1, points (the course model)
//   exact          exact / course / 1, points
//   exact+precise  exact / precise / 1, points
//   analytic       exact / precise / analytic coverage, points
//   samples2/4/8   exact / precise / 2, 4, 8, points
//   soft           exact / precise / 8, area lights sampled (radius kept)
// Ground truth (ground_truth_options): analytic coverage where every light is a
// point; exact / precise / 16 with area lights sampled where some light has an
// area (the soft scene). Convergence check, within 0.5 mean absolute error (0-255)
// of the truth on every scene or the study fails: 16 x 16 samples against analytic
// coverage (rows "truth-check16"), or, with area lights, the 12 x 12 render against
// the 16 x 16 one (rows "truth-check12").
//
// Targets, printed PASS or FAIL with the summary: analytic coverage within 1.5x
// of exact+precise's time on every scene (the median of 31 paired ratios, the two
// renders interleaved, so that the machine's drift cancels), and its mean error
// against 16 x 16 samples (the former truth) no larger than samples4's.
//
// Timing: the sequential engine (one thread, no threading code), `reps` renders,
// the median. Errors: over every channel of every pixel (obstacle pixels are black
// in every mode).
#include "apps/accuracy.hpp"

#include "apps/rng.hpp"
#include "apps/timing_csv.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <stdexcept>

namespace raycaster::apps {
namespace {

Image floor_image(int width, int height) {
    Image img(width, height);
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const bool tile = ((x / 8) + (y / 8)) % 2 == 0;
            img.at(x, y) = tile ? Color{235, 230, 220} : Color{200, 215, 235};
        }
    }
    return img;
}

void solid(Image& img, int x, int y) {
    if (img.contains(x, y)) img.at(x, y) = kBlack;
}

void open_around(Image& img, const std::vector<Light>& lights) {
    const Image floor = floor_image(img.width(), img.height());
    for (const Light& l : lights) {
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                const int x = l.position.x + dx, y = l.position.y + dy;
                if (img.contains(x, y)) img.at(x, y) = floor.at(x, y);
            }
        }
    }
}

// Calls fn(x, y) for the cells of the Bresenham line from (x0, y0) to (x1, y1), ends
// included: 8-connected, so consecutive cells of a diagonal step touch only at a corner.
template <class Fn>
void for_each_line_cell(int x0, int y0, int x1, int y1, Fn&& fn) {
    const int dx = std::abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    const int dy = -std::abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        fn(x0, y0);
        if (x0 == x1 && y0 == y1) return;
        const int e2 = 2 * err;
        if (e2 >= dy) err += dy, x0 += sx;
        if (e2 <= dx) err += dx, y0 += sy;
    }
}

StudyScene rooms(Rng& rng, int w, int h) {
    StudyScene s{"rooms", floor_image(w, h), {}};
    const int xs[2] = {w / 3, 2 * w / 3};
    const int y_mid = h / 2;
    for (int x : xs) {
        for (int y = 0; y < h; ++y) solid(s.image, x, y);
        for (int part = 0; part < 2; ++part) {  // a door in each half of the wall
            const int y0 = part == 0 ? rng.between(2, y_mid - 5) : rng.between(y_mid + 2, h - 5);
            for (int y = y0; y < y0 + 3; ++y) s.image.at(x, y) = Color{235, 230, 220};
        }
    }
    for (int x = 0; x < w; ++x) solid(s.image, x, y_mid);
    for (int room = 0; room < 3; ++room) {  // a door in each room's stretch of the middle wall
        const int x0 = room * w / 3 + rng.between(2, w / 3 - 5);
        for (int x = x0; x < x0 + 3; ++x) s.image.at(x, y_mid) = Color{200, 215, 235};
    }
    s.lights = {Light{{255, 220, 160}, 900, {w / 6, h / 4}},
                Light{{160, 200, 255}, 1200, {w / 2 + rng.between(-4, 4), 3 * h / 4}},
                Light{{200, 255, 180}, 700, {5 * w / 6, h / 4 + rng.between(-3, 3)}}};
    open_around(s.image, s.lights);
    return s;
}

StudyScene pillars(Rng& rng, int w, int h) {
    StudyScene s{"pillars", floor_image(w, h), {}};
    const int count = std::max(4, w * h / 100);
    for (int i = 0; i < count; ++i) {
        const int size = rng.between(1, 3);
        const int x0 = rng.between(0, w - size), y0 = rng.between(0, h - size);
        for (int y = y0; y < y0 + size; ++y) {
            for (int x = x0; x < x0 + size; ++x) solid(s.image, x, y);
        }
    }
    s.lights = {Light{{255, 240, 200}, 1500, {w / 4, h / 3}},
                Light{{180, 200, 255}, 1500, {3 * w / 4, 2 * h / 3}}};
    open_around(s.image, s.lights);
    return s;
}

StudyScene diagonals(Rng& rng, int w, int h) {
    StudyScene s{"diagonals", floor_image(w, h), {}};
    for (int i = 0; i < 12; ++i) {
        // A line between two random points.
        const int x0 = rng.between(0, w - 1), y0 = rng.between(0, h - 1);
        const int x1 = std::clamp(x0 + rng.between(-w / 4, w / 4), 0, w - 1);
        const int y1 = std::clamp(y0 + rng.between(-h / 4, h / 4), 0, h - 1);
        for_each_line_cell(x0, y0, x1, y1, [&](int x, int y) { solid(s.image, x, y); });
    }
    s.lights = {Light{{255, 230, 200}, 1600, {w / 3, h / 2}}, Light{{190, 255, 230}, 1000, {4 * w / 5, h / 4}}};
    open_around(s.image, s.lights);
    return s;
}

StudyScene soft(Rng& rng, int w, int h) {
    StudyScene s{"soft", floor_image(w, h), {}};
    const int wall_x = w / 2;
    const int gap = rng.between(h / 4, h / 2);
    for (int y = 0; y < h; ++y) {
        if (y < gap || y > gap + 5) solid(s.image, wall_x, y);
    }
    for (int i = 0; i < 8; ++i) {
        const int x0 = rng.between(2, w - 5), y0 = rng.between(2, h - 5);
        for (int y = y0; y < y0 + 2; ++y) {
            for (int x = x0; x < x0 + 2; ++x) solid(s.image, x, y);
        }
    }
    s.lights = {Light{{255, 230, 190}, 2500, {w / 5, h / 3}, 2.5},
                Light{{190, 210, 255}, 2000, {4 * w / 5, 2 * h / 3}, 4.0}};
    // An area light's disk stays open, so its samples start in the open.
    const Image floor = floor_image(w, h);
    for (const Light& l : s.lights) {
        const int r = static_cast<int>(std::ceil(l.radius)) + 1;
        for (int y = l.position.y - r; y <= l.position.y + r; ++y) {
            for (int x = l.position.x - r; x <= l.position.x + r; ++x) {
                if (s.image.contains(x, y)) s.image.at(x, y) = floor.at(x, y);
            }
        }
    }
    return s;
}

StudyScene slits(Rng& rng, int w, int h) {
    StudyScene s{"slits", Image(w, h, kBlack), {}};
    const Image floor = floor_image(w, h);
    s.lights = {Light{{255, 235, 180}, 3000, {w / 3, h / 2}}, Light{{180, 215, 255}, 3000, {3 * w / 4, h / 3}}};
    for (const Light& l : s.lights) {
        for (int i = 0; i < 4; ++i) {
            // A 2-pixel channel (the line drawn with a 2 x 2 brush) from the light
            // to a random point of the border.
            const int side = rng.between(0, 3);
            const int x1 = side == 0 ? 0 : side == 1 ? w - 1 : rng.between(0, w - 1);
            const int y1 = side == 2 ? 0 : side == 3 ? h - 1 : rng.between(0, h - 1);
            for_each_line_cell(l.position.x, l.position.y, x1, y1, [&](int x, int y) {
                for (int by = 0; by < 2; ++by) {
                    for (int bx = 0; bx < 2; ++bx) {
                        if (s.image.contains(x + bx, y + by)) s.image.at(x + bx, y + by) = floor.at(x + bx, y + by);
                    }
                }
            });
        }
    }
    open_around(s.image, s.lights);
    return s;
}

struct Mode {
    std::string name;
    Visibility visibility;
    Shading shading;
    int samples;
    bool area_lights;  // keep each light's radius; otherwise every light is a point
    Coverage coverage = Coverage::samples;
};

const std::vector<Mode>& study_modes() {
    static const std::vector<Mode> modes = {
        {"course", Visibility::course, Shading::course, 1, false},
        {"exact", Visibility::exact, Shading::course, 1, false},
        {"exact+precise", Visibility::exact, Shading::precise, 1, false},
        // Timed right after exact+precise, its baseline, before the sampled modes run long.
        {"analytic", Visibility::exact, Shading::precise, 1, false, Coverage::analytic},
        {"samples2", Visibility::exact, Shading::precise, 2, false},
        {"samples4", Visibility::exact, Shading::precise, 4, false},
        {"samples8", Visibility::exact, Shading::precise, 8, false},
        {"soft", Visibility::exact, Shading::precise, 8, true},
    };
    return modes;
}

std::vector<Light> as_points(std::vector<Light> lights) {
    for (Light& l : lights) l.radius = 0;
    return lights;
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 == 1 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

// Renders `reps` times; returns the image and the median seconds.
std::pair<Image, double> timed_render(const Image& scene, const std::vector<Light>& lights,
                                      const RenderOptions& options, int reps) {
    std::vector<double> seconds;
    Image out;
    for (int i = 0; i < reps; ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        out = render(scene, lights, options);
        seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return {out, median(seconds)};
}

std::string format(double v, int precision) {
    std::ostringstream out;
    out.precision(precision);
    out << v;
    return out.str();
}

}  // namespace

std::vector<StudyScene> study_scenes(std::uint64_t seed, int width, int height) {
    if (width < 16 || height < 16) {
        throw std::invalid_argument("study scene size " + std::to_string(width) + "x" + std::to_string(height) +
                                    " is below 16x16");
    }
    Rng rng(seed);
    std::vector<StudyScene> scenes;
    scenes.push_back(rooms(rng, width, height));
    scenes.push_back(pillars(rng, width, height));
    scenes.push_back(diagonals(rng, width, height));
    scenes.push_back(soft(rng, width, height));
    scenes.push_back(slits(rng, width, height));
    return scenes;
}

ErrorStats compare_images(const Image& truth, const Image& actual) {
    if (truth.width() != actual.width() || truth.height() != actual.height()) {
        throw std::invalid_argument("compare_images: sizes differ (" + std::to_string(truth.width()) + "x" +
                                    std::to_string(truth.height()) + " vs " + std::to_string(actual.width()) + "x" +
                                    std::to_string(actual.height()) + ")");
    }
    ErrorStats e;
    double abs_sum = 0, sq_sum = 0;
    std::size_t off = 0;
    const std::size_t n = truth.pixels().size();
    for (std::size_t i = 0; i < n; ++i) {
        const Color a = truth.pixels()[i], b = actual.pixels()[i];
        const int d[3] = {std::abs(int{a.r} - int{b.r}), std::abs(int{a.g} - int{b.g}), std::abs(int{a.b} - int{b.b})};
        int worst = 0;
        for (int c : d) {
            abs_sum += c;
            sq_sum += double(c) * c;
            worst = std::max(worst, c);
        }
        e.max_abs = std::max(e.max_abs, worst);
        if (worst > 2) ++off;
    }
    const double values = 3.0 * static_cast<double>(n);
    e.mean_abs = n ? abs_sum / values : 0;
    e.pct_off_by_2 = n ? 100.0 * static_cast<double>(off) / static_cast<double>(n) : 0;
    const double mse = n ? sq_sum / values : 0;
    e.psnr = mse == 0 ? std::numeric_limits<double>::infinity() : 10 * std::log10(255.0 * 255.0 / mse);
    return e;
}

RenderOptions sampled_truth_options() {
    return RenderOptions{.visibility = Visibility::exact, .shading = Shading::precise, .samples = 16};
}

RenderOptions ground_truth_options(const std::vector<Light>& lights) {
    if (std::any_of(lights.begin(), lights.end(), [](const Light& l) { return l.radius > 0; })) {
        return sampled_truth_options();
    }
    return RenderOptions{.visibility = Visibility::exact, .shading = Shading::precise, .coverage = Coverage::analytic};
}

int run_accuracy_study(const std::string& csv_path, std::uint64_t seed, int reps, const RunContext& context) {
    if (reps < 1) {
        std::cerr << "accuracy study: reps must be at least 1, got " << reps << "\n";
        return 2;
    }
    // Without a path the CSV goes to stdout and the summary to stderr.
    const bool to_stdout = csv_path.empty() || csv_path == "-";
    std::ostream& info = to_stdout ? std::cerr : std::cout;
    constexpr double kConvergenceLimit = 0.5;  // mean abs error of the check against the truth
    std::ostringstream text;
    CsvWriter csv(text, {"mode", "scene", "seconds", "mean_abs_error", "max_abs_error", "pct_pixels_off_by_more_than_2",
                         "psnr"});
    write_context(csv, context);
    csv.context("study", "seed " + std::to_string(seed) + "; " + std::to_string(reps) +
                             " reps (median); sequential engine; ground truth analytic coverage (exact+precise) for "
                             "point lights, exact+precise+16x16 with area lights sampled");
    const auto row = [&csv](const std::string& mode, const std::string& scene, double seconds, const ErrorStats& e) {
        csv.row({mode, scene, csv_number(seconds), csv_number(e.mean_abs), std::to_string(e.max_abs),
                 csv_number(e.pct_off_by_2), csv_number(e.psnr)});
    };
    bool converged = true;
    struct Totals {
        double seconds = 0, error = 0, error16 = 0;
    };
    std::map<std::string, Totals> totals;
    std::vector<std::string> targets;
    bool targets_hold = true;
    const auto target = [&](bool ok, const std::string& what) {
        targets.push_back(std::string(ok ? "PASS " : "FAIL ") + what);
        targets_hold = targets_hold && ok;
    };
    for (const StudyScene& scene : study_scenes(seed)) {
        const RenderOptions truth_options = ground_truth_options(scene.lights);
        const bool sampled_truth = truth_options.coverage == Coverage::samples;
        const auto [truth, truth_seconds] = timed_render(scene.image, scene.lights, truth_options, 1);
        // The check: 16 x 16 samples against analytic coverage, or 12 x 12 against
        // 16 x 16 when the truth is sampled.
        RenderOptions check = sampled_truth_options();
        if (sampled_truth) check.samples = 12;
        const auto [near_truth, check_seconds] = timed_render(scene.image, scene.lights, check, 1);
        const ErrorStats ce = compare_images(truth, near_truth);
        if (ce.mean_abs > kConvergenceLimit) converged = false;
        const std::string check_name = sampled_truth ? "12x12 vs 16x16" : "16x16 vs analytic";
        info << scene.name << ": ground truth " << format(truth_seconds, 3) << " s; " << check_name << " mean abs "
             << format(ce.mean_abs, 4) << ", max " << ce.max_abs
             << (ce.mean_abs > kConvergenceLimit ? " NOT CONVERGED" : "") << "\n";
        row(sampled_truth ? "truth-check12" : "truth-check16", scene.name, check_seconds, ce);
        // 16 x 16 samples with the scene's own lights: the former truth, for the target.
        const Image samples16 = sampled_truth ? truth : near_truth;
        for (const Mode& mode : study_modes()) {
            const RenderOptions o{.visibility = mode.visibility,
                                  .shading = mode.shading,
                                  .samples = mode.samples,
                                  .coverage = mode.coverage};
            const std::vector<Light> lights = mode.area_lights ? scene.lights : as_points(scene.lights);
            const auto [img, seconds] = timed_render(scene.image, lights, o, reps);
            const ErrorStats e = compare_images(truth, img);
            row(mode.name, scene.name, seconds, e);
            totals[mode.name].seconds += seconds;
            totals[mode.name].error += e.mean_abs;
            totals[mode.name].error16 += compare_images(samples16, img).mean_abs;
        }
        // Analytic coverage against exact+precise, interleaved and paired.
        const std::vector<Light> points = as_points(scene.lights);
        const RenderOptions exact{.visibility = Visibility::exact, .shading = Shading::precise};
        const RenderOptions analytic{
            .visibility = Visibility::exact, .shading = Shading::precise, .coverage = Coverage::analytic};
        std::vector<double> ratios;
        for (int k = 0; k < 31; ++k) {
            const double a = timed_render(scene.image, points, analytic, 1).second;
            const double b = timed_render(scene.image, points, exact, 1).second;
            ratios.push_back(a / b);
        }
        const double ratio = median(ratios);
        target(ratio <= 1.5, scene.name + ": analytic takes " + format(ratio, 3) +
                                 "x exact+precise's time (median of 31 paired ratios; <= 1.5x)");
    }
    const double scene_count = static_cast<double>(study_scenes(seed).size());
    const double a16 = totals["analytic"].error16 / scene_count, s4 = totals["samples4"].error16 / scene_count,
                 s8 = totals["samples8"].error16 / scene_count;
    target(a16 <= s4, "against 16x16 samples, analytic's mean abs error " + format(a16, 4) + " <= samples4's " +
                          format(s4, 4) + " (samples8's: " + format(s8, 4) + ")");
    if (to_stdout) {
        std::cout << text.str() << std::flush;
    } else {
        const std::string tmp = csv_path + ".tmp";
        std::ofstream out(tmp, std::ios::binary);
        out << text.str();
        out.close();
        if (!out || std::rename(tmp.c_str(), csv_path.c_str()) != 0) {
            std::remove(tmp.c_str());
            std::cerr << "accuracy study: cannot write " << csv_path << "\n";
            return 1;
        }
    }
    info << "mode            total seconds   mean abs error (mean over scenes)\n";
    const std::size_t scenes = study_scenes(seed).size();
    for (const Mode& mode : study_modes()) {
        const Totals t = totals[mode.name];
        char line[128];
        std::snprintf(line, sizeof line, "%-15s %13.6f   %.4f\n", mode.name.c_str(), t.seconds,
                      t.error / static_cast<double>(scenes));
        info << line;
    }
    for (const std::string& t : targets) info << t << "\n";
    if (!to_stdout) info << "wrote " << csv_path << "\n";
    if (!converged) {
        std::cerr << "accuracy study: the ground truth has not converged (its check differs from it by more than "
                  << kConvergenceLimit << " mean abs error on some scene)\n";
        return 1;
    }
    return 0;
}

}  // namespace raycaster::apps
