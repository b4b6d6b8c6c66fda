// Analytic coverage (src/visibility/coverage.hpp) against an independent
// computation, pixel by pixel, on thousands of random small scenes from fixed
// seeds (RAYCASTER_HARD_SEED runs the same checks on scenes nobody has seen).
//
// The reference knows nothing of the sweep, its octants or its windows. Seen from
// the light's centre L, the shadow of one obstacle square S (any solid cell but
// L's own) is the set of points Q whose open segment LQ meets S's interior: the
// open cone between the two rays that graze S, intersected with the open
// half-planes beyond the edges of S that face L. That is a convex region given by
// at most four strict linear inequalities. On a horizontal scan line through a
// pixel each shadow is an open interval; the lit length of the line is the
// pixel's width minus the length of the union of those intervals. That length is
// linear in the line's height between the heights where two of the boundary lines
// (the shadows' and the pixel's own sides) cross, so scan lines at the midpoints
// between consecutive crossing heights give the area exactly (the midpoint rule is
// exact for linear functions): the tolerance is rounding only, 1e-9. A second
// check uses N evenly spaced scan lines instead; the midpoint rule is then exact on
// every strip without a crossing, and off by at most the strip's height (1/N) on
// each of the K strips that hold one, so the tolerance there is K / N.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "hard_support.hpp"
#include "kernel.hpp"
#include "raycaster/quality.hpp"
#include "raycaster/render.hpp"
#include "visibility/coverage.hpp"
#include "visibility/exact.hpp"

namespace raycaster {
namespace {

// a x + b y + c > 0.
struct HalfPlane {
    double a = 0, b = 0, c = 0;
    double at(double x, double y) const { return a * x + b * y + c; }
};

// The open half-plane to the left of the directed line p -> q.
HalfPlane left_of(double px, double py, double qx, double qy) {
    // cross(q - p, X - p) > 0
    return {.a = -(qy - py), .b = qx - px, .c = (qy - py) * px - (qx - px) * py};
}

using Shadow = std::vector<HalfPlane>;

// The shadow of cell (sx, sy) seen from the point (lx, ly) (outside the cell).
Shadow shadow_of(double lx, double ly, int sx, int sy) {
    Shadow s;
    // The grazing rays: the corners with the smallest and the largest angle.
    const double cx[4] = {double(sx), double(sx + 1), double(sx + 1), double(sx)};
    const double cy[4] = {double(sy), double(sy), double(sy + 1), double(sy + 1)};
    int first = 0, last = 0;
    const auto cross = [&](int i, int j) { return (cx[i] - lx) * (cy[j] - ly) - (cy[i] - ly) * (cx[j] - lx); };
    for (int k = 1; k < 4; ++k) {
        if (cross(first, k) < 0) first = k;  // k lies clockwise of first
        if (cross(last, k) > 0) last = k;
    }
    s.push_back(left_of(lx, ly, cx[first], cy[first]));   // counter-clockwise of the first ray
    s.push_back(left_of(cx[last], cy[last], lx, ly));     // clockwise of the last
    // Beyond each edge that faces L.
    if (lx < sx) s.push_back({.a = 1, .b = 0, .c = -double(sx)});
    if (lx > sx + 1) s.push_back({.a = -1, .b = 0, .c = double(sx + 1)});
    if (ly < sy) s.push_back({.a = 0, .b = 1, .c = -double(sy)});
    if (ly > sy + 1) s.push_back({.a = 0, .b = -1, .c = double(sy + 1)});
    return s;
}

// Whether some corner of the pixel satisfies every half-plane (not strictly): a
// necessary condition for the shadow to meet the pixel, so it only drops shadows
// that cannot matter.
bool may_meet(const Shadow& s, int px, int py) {
    for (const HalfPlane& h : s) {
        bool some = false;
        for (int k = 0; k < 4; ++k) some = some || h.at(px + (k & 1), py + (k >> 1)) >= 0;
        if (!some) return false;
    }
    return true;
}

// The lit length of the scan line at height y across [px, px + 1].
double lit_length(const std::vector<Shadow>& shadows, int px, double y) {
    std::vector<std::pair<double, double>> cut;
    for (const Shadow& s : shadows) {
        double lo = px, hi = px + 1;
        for (const HalfPlane& h : s) {
            // a x + (b y + c) > 0
            const double rest = h.b * y + h.c;
            if (h.a == 0) {
                if (!(rest > 0)) hi = lo;
            } else if (h.a > 0) {
                lo = std::max(lo, -rest / h.a);
            } else {
                hi = std::min(hi, -rest / h.a);
            }
        }
        if (lo < hi) cut.push_back({lo, hi});
    }
    std::sort(cut.begin(), cut.end());
    double shadowed = 0, end = px;
    for (const auto& [a, b] : cut) {
        const double from = std::max(a, end);
        if (b > from) shadowed += b - from, end = b;
    }
    return 1.0 - shadowed;
}

struct Reference {
    double f = 0;
    int crossings = 0;  // heights inside the pixel where two boundary lines cross
};

// The lit fraction of pixel (px, py) seen from the centre of `light`'s cell.
std::vector<Shadow> shadows_for(const Image& scene, PixelLocation light, int px, int py) {
    const double lx = light.x + 0.5, ly = light.y + 0.5;
    std::vector<Shadow> shadows;
    for (int y = 0; y < scene.height(); ++y) {
        for (int x = 0; x < scene.width(); ++x) {
            if (!is_obstacle(scene.at(x, y)) || (x == light.x && y == light.y)) continue;
            Shadow s = shadow_of(lx, ly, x, y);
            if (may_meet(s, px, py)) shadows.push_back(std::move(s));
        }
    }
    return shadows;
}

std::vector<double> crossing_heights(const std::vector<Shadow>& shadows, int px, int py) {
    std::vector<HalfPlane> lines = {{.a = 1, .b = 0, .c = -double(px)}, {.a = 1, .b = 0, .c = -double(px + 1)}};
    for (const Shadow& s : shadows) lines.insert(lines.end(), s.begin(), s.end());
    std::vector<double> ys = {double(py), double(py + 1)};
    for (std::size_t i = 0; i < lines.size(); ++i) {
        if (lines[i].a == 0) ys.push_back(-lines[i].c / lines[i].b);
        for (std::size_t j = i + 1; j < lines.size(); ++j) {
            const HalfPlane& p = lines[i];
            const HalfPlane& q = lines[j];
            const double det = p.a * q.b - q.a * p.b;
            if (det == 0) continue;
            ys.push_back((q.a * p.c - p.a * q.c) / det);
        }
    }
    std::vector<double> inside;
    for (double y : ys) {
        if (y >= py && y <= py + 1) inside.push_back(y);
    }
    std::sort(inside.begin(), inside.end());
    inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
    return inside;
}

Reference exact_scan(const Image& scene, PixelLocation light, int px, int py) {
    const std::vector<Shadow> shadows = shadows_for(scene, light, px, py);
    const std::vector<double> ys = crossing_heights(shadows, px, py);
    Reference r;
    r.crossings = static_cast<int>(ys.size()) - 2;
    for (std::size_t k = 0; k + 1 < ys.size(); ++k) {
        const double h = ys[k + 1] - ys[k];
        if (h > 0) r.f += h * lit_length(shadows, px, ys[k] + h / 2);
    }
    return r;
}

Reference even_scan(const Image& scene, PixelLocation light, int px, int py, int lines) {
    const std::vector<Shadow> shadows = shadows_for(scene, light, px, py);
    Reference r;
    r.crossings = static_cast<int>(crossing_heights(shadows, px, py).size());
    for (int k = 0; k < lines; ++k) r.f += lit_length(shadows, px, py + (k + 0.5) / lines) / lines;
    return r;
}

// f of every pixel of the scene from the coverage sweep (no cull).
std::vector<double> coverage_of(const detail::ObstacleMap& map, PixelLocation light, detail::SweepCounts& counts,
                                std::size_t* partial = nullptr) {
    const int w = map.width(), h = map.height();
    const std::int64_t far = std::int64_t{w} * w + std::int64_t{h} * h;
    const detail::CoverageMap cov = detail::sweep_coverage(map, light, map.bounds(), far, counts);
    std::vector<double> f(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            if (cov.full.test(x, y)) f[static_cast<std::size_t>(y * w + x)] = 1.0;
        }
        // Row by row, so that each row's pixels are seen to be that row's.
        cov.for_each_partial(detail::Box{.x0 = 0, .y0 = y, .x1 = w, .y1 = y + 1}, [&](int x, int py, double v) {
            EXPECT_EQ(py, y);
            EXPECT_FALSE(cov.full.test(x, y)) << "pixel (" << x << ", " << y << ") both full and partial";
            EXPECT_GT(v, 0.0);
            EXPECT_LT(v, 1.0);
            f[static_cast<std::size_t>(y * w + x)] = v;
        });
    }
    if (partial) *partial += cov.partial.size();
    return f;
}

TEST(AnalyticCoverage, AreaBelowKnownValues) {
    // Square (1, 0) = [1/2, 3/2] x [-1/2, 1/2]: slope 0 halves it, slope 1 passes
    // its near top corner so all of it lies below.
    EXPECT_EQ(detail::area_below(1, 0, 0, 1), 0.5);
    EXPECT_EQ(detail::area_below(1, 0, 1, 1), 1.0);
    // Square (2, 2): the diagonal halves it.
    EXPECT_EQ(detail::area_below(2, 2, 1, 1), 0.5);
    // Square (2, 1) = [3/2, 5/2] x [1/2, 3/2], slope 1/2: the line enters at
    // (3/2, 3/4) and leaves at (5/2, 5/4): a trapezoid of mean height 1/2.
    EXPECT_EQ(detail::area_below(2, 1, 1, 2), 0.5);
    // Slope 1/3 through square (2, 1): from (3/2, 1/2) to (5/2, 5/6): a triangle
    // 1 wide and 1/3 high, area 1/6.
    EXPECT_NEAR(detail::area_below(2, 1, 1, 3), 1.0 / 6.0, 1e-16);
}

void against_reference(std::uint64_t fixed_seed, int count, int max_size, int solid_low, int solid_high) {
    const std::uint64_t seed = hard::seed_or(fixed_seed);
    hard::Rng rng(seed);
    std::size_t partial = 0, compared = 0;
    int bad = 0;
    for (int n = 0; n < hard::scaled(count); ++n) {
        const int w = rng.between(1, max_size), h = rng.between(1, max_size);
        const Image scene = hard::random_scene(rng, w, h, rng.between(solid_low, solid_high));
        const detail::ObstacleMap map(scene);
        const PixelLocation light{rng.between(0, w - 1), rng.between(0, h - 1)};
        detail::SweepCounts counts;
        const std::vector<double> f = coverage_of(map, light, counts, &partial);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (is_obstacle(scene.at(x, y))) continue;
                const Reference ref = exact_scan(scene, light, x, y);
                const double got = f[static_cast<std::size_t>(y * w + x)];
                ++compared;
                if (std::fabs(got - ref.f) > 1e-9 && bad++ < 8) {
                    ADD_FAILURE() << "seed " << seed << " scene " << n << " (" << w << "x" << h << "), light ("
                                  << light.x << ", " << light.y << "), pixel (" << x << ", " << y << "): analytic "
                                  << got << ", scan lines " << ref.f;
                }
            }
        }
    }
    EXPECT_EQ(bad, 0);
    EXPECT_GT(partial, compared / 50) << "too few partial pixels for the check to mean much";
}

TEST(AnalyticCoverage, MatchesScanLinesOnSparseScenes) { against_reference(1401, 4000, 12, 0, 25); }
TEST(AnalyticCoverage, MatchesScanLinesOnDenseScenes) { against_reference(1402, 3000, 14, 25, 60); }
TEST(AnalyticCoverage, MatchesScanLinesOnWiderScenes) { against_reference(1403, 300, 32, 2, 15); }

TEST(AnalyticCoverage, EvenScanLinesWithinTheirBound) {
    // N = 400 evenly spaced lines: |error| <= K / N for K crossing heights.
    constexpr int kLines = 400;
    hard::Rng rng(hard::seed_or(1404));
    for (int n = 0; n < hard::scaled(200); ++n) {
        const int w = rng.between(2, 10), h = rng.between(2, 10);
        const Image scene = hard::random_scene(rng, w, h, rng.between(5, 35));
        const detail::ObstacleMap map(scene);
        const PixelLocation light{rng.between(0, w - 1), rng.between(0, h - 1)};
        detail::SweepCounts counts;
        const std::vector<double> f = coverage_of(map, light, counts);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                if (is_obstacle(scene.at(x, y))) continue;
                const Reference ref = even_scan(scene, light, x, y, kLines);
                ASSERT_NEAR(f[static_cast<std::size_t>(y * w + x)], ref.f, double(ref.crossings) / kLines + 1e-9)
                    << "scene " << n << ", light (" << light.x << ", " << light.y << "), pixel (" << x << ", " << y
                    << ")";
            }
        }
    }
}

TEST(AnalyticCoverage, OpenSceneIsWhollyLit) {
    // No obstacle: every pixel sees the light everywhere, f = 1 exactly.
    const Image scene(9, 7, Color{200, 200, 200});
    const detail::ObstacleMap map(scene);
    for (const PixelLocation light : {PixelLocation{0, 0}, PixelLocation{4, 3}, PixelLocation{8, 6}}) {
        detail::SweepCounts counts;
        std::size_t partial = 0;
        const std::vector<double> f = coverage_of(map, light, counts, &partial);
        for (double v : f) EXPECT_EQ(v, 1.0);
        EXPECT_EQ(partial, 0u);
    }
}

TEST(AnalyticCoverage, AReachBeyondWhatAThreadKeepsThenShortOnes) {
    // A reach of 9000 pixels needs more memory for the lines where octants meet
    // than a thread keeps between lights (sweep.cpp, CoverageSink), which gives it
    // back after the light: the lights after it, on the same thread, must still
    // start from empty lines. The open column is wholly lit, f = 1 exactly; the
    // short lights after it match the scan lines.
    const Image scene(3, 9000, Color{200, 200, 200});
    const detail::ObstacleMap map(scene);
    detail::SweepCounts counts;
    std::size_t partial = 0;
    const std::vector<double> f = coverage_of(map, PixelLocation{1, 0}, counts, &partial);
    for (double v : f) ASSERT_EQ(v, 1.0);
    EXPECT_EQ(partial, 0u);
    against_reference(1404, 200, 12, 10, 40);
}

TEST(AnalyticCoverage, NothingBehindAThickWall) {
    // A wall three cells thick at x = 5..7 across the whole height: every point
    // beyond it (x >= 8) is cut off from a light at x = 1.
    Image scene(14, 11, Color{220, 220, 220});
    for (int y = 0; y < 11; ++y) {
        for (int x = 5; x <= 7; ++x) scene.at(x, y) = kBlack;
    }
    const detail::ObstacleMap map(scene);
    detail::SweepCounts counts;
    const std::vector<double> f = coverage_of(map, {1, 5}, counts);
    for (int y = 0; y < 11; ++y) {
        for (int x = 8; x < 14; ++x) EXPECT_EQ(f[static_cast<std::size_t>(y * 14 + x)], 0.0) << x << ", " << y;
        for (int x = 0; x < 5; ++x) EXPECT_EQ(f[static_cast<std::size_t>(y * 14 + x)], 1.0) << x << ", " << y;
    }
}

TEST(AnalyticCoverage, FortyFiveDegreeEdgeHalvesTheDiagonal) {
    // Light at (3, 3). The cell right of its diagonal neighbour, (5, 4), has the
    // corner (5, 5) on the light's 45-degree diagonal, and the ray through it is
    // the upper edge of its shadow: every pixel (3 + k, 3 + k), k >= 2, is cut
    // along its own diagonal, the half below it shadowed: f = 1/2 exactly. The
    // same in the other seven orientations (mirrors and the transpose).
    for (int variant = 0; variant < 8; ++variant) {
        const int n = 12;
        Image scene(n, n, Color{210, 220, 230});
        const auto place = [&](int x, int y) {
            if (variant & 1) x = n - 1 - x;
            if (variant & 2) y = n - 1 - y;
            if (variant & 4) std::swap(x, y);
            return PixelLocation{x, y};
        };
        const PixelLocation cell = place(5, 4), light = place(3, 3);
        scene.at(cell.x, cell.y) = kBlack;
        const detail::ObstacleMap map(scene);
        detail::SweepCounts counts;
        const std::vector<double> f = coverage_of(map, light, counts);
        for (int k = 2; 3 + k < n; ++k) {
            const PixelLocation p = place(3 + k, 3 + k);
            EXPECT_EQ(f[static_cast<std::size_t>(p.y * n + p.x)], 0.5) << "variant " << variant << ", k " << k;
        }
    }
}

TEST(AnalyticCoverage, SymmetricUnderMirrorAndTranspose) {
    hard::Rng rng(hard::seed_or(1405));
    for (int n = 0; n < hard::scaled(400); ++n) {
        const int w = rng.between(1, 20), h = rng.between(1, 20);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 45));
        const PixelLocation light{rng.between(0, w - 1), rng.between(0, h - 1)};
        detail::SweepCounts counts;
        const std::vector<double> f = coverage_of(detail::ObstacleMap(scene), light, counts);
        const std::vector<double> m =
            coverage_of(detail::ObstacleMap(hard::mirrored(scene)), {w - 1 - light.x, light.y}, counts);
        const std::vector<double> t =
            coverage_of(detail::ObstacleMap(hard::transposed(scene)), {light.y, light.x}, counts);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const double v = f[static_cast<std::size_t>(y * w + x)];
                ASSERT_EQ(v, m[static_cast<std::size_t>(y * w + (w - 1 - x))]) << "mirror, scene " << n;
                ASSERT_EQ(v, t[static_cast<std::size_t>(x * h + y)]) << "transpose, scene " << n;
            }
        }
    }
}

TEST(AnalyticCoverage, SamplesConvergeLikeOneOverN) {
    // The fraction of a pixel's N x N stratified points that see the light's
    // centre (each decided by the exact rule) tends to f. On the pixels a shadow
    // edge crosses, a straight edge misclassifies about N of the N^2 points, so the
    // mean error falls about like 1 / N.
    hard::Rng rng(hard::seed_or(1406));
    const int ns[] = {2, 4, 8, 16, 32};
    double error[5] = {};
    std::size_t pixels = 0;
    for (int scene_index = 0; scene_index < hard::scaled(40); ++scene_index) {
        const int w = rng.between(8, 16), h = rng.between(8, 16);
        const Image scene = hard::random_scene(rng, w, h, rng.between(5, 20));
        const detail::ObstacleMap map(scene);
        const PixelLocation light{rng.between(0, w - 1), rng.between(0, h - 1)};
        detail::SweepCounts counts;
        const std::vector<double> f = coverage_of(map, light, counts);
        for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
                const double exact = f[static_cast<std::size_t>(y * w + x)];
                if (is_obstacle(scene.at(x, y)) || exact == 0.0 || exact == 1.0) continue;
                ++pixels;
                for (int k = 0; k < 5; ++k) {
                    const int n = ns[k];
                    const std::int64_t q = 2 * n;  // sample centres at odd multiples of 1/(2n)
                    int seen = 0;
                    for (int sy = 0; sy < n; ++sy) {
                        for (int sx = 0; sx < n; ++sx) {
                            const detail::SubPoint a{light.x * q + n, light.y * q + n};
                            const detail::SubPoint b{x * q + 2 * sx + 1, y * q + 2 * sy + 1};
                            detail::VisibilityCounts vc;
                            seen += detail::exact_segment_clear(map, a, b, q, light, vc) ? 1 : 0;
                        }
                    }
                    error[k] += std::fabs(double(seen) / (n * n) - exact);
                }
            }
        }
    }
    ASSERT_GT(pixels, 100u);
    for (int k = 0; k < 5; ++k) error[k] /= static_cast<double>(pixels);
    for (int k = 0; k + 1 < 5; ++k) {
        // Doubling N about halves the error (1/N); allow from 1.4x to 3x per step.
        EXPECT_LT(error[k + 1], error[k] / 1.4) << "N " << ns[k] << " -> " << ns[k + 1];
        EXPECT_GT(error[k + 1], error[k] / 3.0) << "N " << ns[k] << " -> " << ns[k + 1];
    }
}

RenderOptions analytic(Engine engine = Engine::sequential, int threads = 1, int chunk = 0) {
    return {.engine = engine,
            .max_threads = threads,
            .column_chunk = chunk,
            .visibility = Visibility::exact,
            .shading = Shading::precise,
            .coverage = Coverage::analytic};
}

TEST(AnalyticRender, EveryEngineAndThreadCountGivesTheSameBits) {
    hard::Rng rng(hard::seed_or(1407));
    std::uint64_t partial = 0;
    for (int n = 0; n < hard::scaled(60); ++n) {
        const int w = rng.between(1, 40), h = rng.between(1, 40);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 40));
        const std::vector<Light> lights = hard::random_lights(rng, scene, rng.between(1, 5));
        RenderStats base_stats;
        const Image base = render(scene, lights, analytic(), &base_stats);
        partial += base_stats.coverage_partial;
        EXPECT_EQ(base_stats.coverage_full + base_stats.coverage_partial, base_stats.lit);
        EXPECT_EQ(base_stats.coverage_empty, base_stats.shadowed);
        struct Run {
            Engine engine;
            int threads = 1, chunk = 0;
        };
        for (const Run r : {Run{.engine = Engine::lights, .threads = 2, .chunk = 0},
                            Run{.engine = Engine::lights, .threads = 3, .chunk = 0},
                            Run{.engine = Engine::columns, .threads = 2, .chunk = 0},
                            Run{.engine = Engine::columns, .threads = 3, .chunk = 0},
                            Run{.engine = Engine::columns, .threads = 2, .chunk = 5}}) {
            RenderStats s;
            const Image img = render(scene, lights, analytic(r.engine, r.threads, r.chunk), &s);
            ASSERT_TRUE(img == base) << "scene " << n << ", " << engine_name(r.engine) << " with "
                                                   << r.threads << " threads, chunk " << r.chunk;
            EXPECT_EQ(s.coverage_full, base_stats.coverage_full);
            EXPECT_EQ(s.coverage_partial, base_stats.coverage_partial);
            EXPECT_EQ(s.coverage_empty, base_stats.coverage_empty);
        }
    }
    EXPECT_GT(partial, 0u);  // the partial path ran
}

TEST(AnalyticRender, WithoutPruningTheSameBits) {
    // Without pruning the coverage sweep covers the whole image (no radius cull):
    // beyond the cull every contribution rounds to 0 in fixed point, so the bits agree.
    hard::Rng rng(hard::seed_or(1408));
    for (int n = 0; n < hard::scaled(30); ++n) {
        const int w = rng.between(1, 50), h = rng.between(1, 50);
        const Image scene = hard::random_scene(rng, w, h, rng.between(0, 35));
        const std::vector<Light> lights = hard::random_lights(rng, scene, rng.between(1, 3));
        RenderOptions no_prune = analytic(Engine::columns, 2);
        no_prune.prune = false;
        RenderStats s;
        ASSERT_TRUE(render(scene, lights, no_prune, &s) == render(scene, lights, analytic()))
            << "scene " << n;
        EXPECT_EQ(s.culled_by_radius, 0u);
    }
}

TEST(AnalyticRender, WhollyLitPixelsMatchExactMode) {
    // A pixel with f = 1 receives exactly what exact visibility with precise
    // shading gives it; in a scene without obstacles that is every pixel.
    const Image scene(30, 20, Color{180, 200, 220});
    const std::vector<Light> lights = {hard::light_at(4, 5, {255, 200, 100}, 300),
                                       hard::light_at(25, 15, {90, 160, 255}, 80)};
    RenderStats s;
    const Image a = render(scene, lights, analytic(), &s);
    const Image e = render(scene, lights, quality_options(Quality::exact));
    EXPECT_TRUE(a == e);
    EXPECT_EQ(s.coverage_partial, 0u);
    EXPECT_GT(s.coverage_full, 0u);
}

TEST(AnalyticRender, PartialPixelsGetTheirShare) {
    // Light (3, 3), obstacle (5, 4): pixel (7, 7) is halved by the 45-degree edge
    // (f = 1/2), so it receives half of what an unshadowed pixel at its centre
    // would: with strength huge, k ~ 1 and a white light, 255 / 2 of light on a
    // scene value of 200 shades to round(127.5 * 200 / 255) = 100.
    Image scene(12, 12, Color{200, 200, 200});
    scene.at(5, 4) = kBlack;
    const std::vector<Light> lights = {hard::light_at(3, 3, {255, 255, 255}, 1e12)};
    RenderStats s;
    const Image img = render(scene, lights, analytic(), &s);
    EXPECT_EQ(img.at(7, 7), (Color{100, 100, 100}));
    EXPECT_GT(s.coverage_partial, 0u);
}

TEST(AnalyticRender, RefusesWhatItCannotDo) {
    const Image scene(8, 8, Color{200, 200, 200});
    const std::vector<Light> point = {hard::light_at(2, 2, {255, 255, 255}, 50)};
    const auto message = [&](RenderOptions o, const std::vector<Light>& lights) {
        try {
            validate(scene, lights, o);
        } catch (const std::invalid_argument& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    RenderOptions o = analytic();
    o.visibility = Visibility::course;
    EXPECT_EQ(message(o, point), "coverage 'analytic' needs visibility 'exact', got 'course'");
    o = analytic();
    o.shading = Shading::course;
    EXPECT_EQ(message(o, point), "coverage 'analytic' needs shading 'precise', got 'course'");
    o = analytic();
    o.samples = 4;
    EXPECT_EQ(message(o, point), "coverage 'analytic' replaces sampling: samples must be 1, got 4");
    const std::vector<Light> area = {hard::light_at(2, 2, {255, 255, 255}, 50, 1.5)};
    EXPECT_EQ(message(analytic(), area),
              "coverage 'analytic' covers point lights only: light 0 has radius 1.5 (sample area lights with "
              "--samples instead)");
    EXPECT_EQ(message(analytic(), point), "accepted");
}

}  // namespace
}  // namespace raycaster
