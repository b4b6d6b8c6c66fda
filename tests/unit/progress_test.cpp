// RenderOptions::progress: every engine reports fractions in (0, 1] that never
// decrease and end at 1, and the image is the same bits with or without it. Where
// the number of pieces follows from the engine's comment, the exact sequence is
// checked:
//   sequential: one piece per light, then the shading pass: with 5 lights the
//     reports are 1/6, 2/6, ..., 6/6.
//   columns, one thread: one piece per (block or chunk, light), plus the piece's
//     shading; nothing contends for the lock, so every piece reports. One block
//     and 5 lights: 6 reports, k/6; chunks of 4 columns on a 37-pixel-wide scene:
//     ceil(37/4) = 10 chunks, 10 * 6 = 60 reports, k/60.
#include <gtest/gtest.h>

#include <mutex>
#include <string>
#include <vector>

#include "raycaster/render.hpp"

namespace raycaster {
namespace {

// 37x23, white, with an L-shaped wall and a dark block; five lights of different
// colours (asymmetric, so a transposed or flipped render would differ).
Image scene() {
    Image img(37, 23, kWhite);
    for (int y = 3; y < 18; ++y) img.at(12, y) = kBlack;
    for (int x = 12; x < 30; ++x) img.at(x, 17) = kBlack;
    for (int y = 5; y < 8; ++y)
        for (int x = 25; x < 29; ++x) img.at(x, y) = Color{3, 3, 3};
    return img;
}

std::vector<Light> lights() {
    return {{Color{255, 0, 0}, 60, {2, 2}},
            {Color{0, 255, 0}, 400, {20, 10}},
            {Color{0, 0, 255}, 90, {35, 21}},
            {Color{200, 100, 50}, 30, {5, 20}},
            {Color{90, 90, 255}, 1000, {30, 1}}};
}

struct Recorder {
    std::mutex mutex;  // the engines promise one call at a time; the lock only guards the vector for the check
    std::vector<double> fractions;
};

std::vector<double> record(RenderOptions options, Image* out) {
    Recorder rec;
    options.progress = [&rec](double f) {
        std::lock_guard<std::mutex> lock(rec.mutex);
        rec.fractions.push_back(f);
    };
    *out = render(scene(), lights(), options);
    return rec.fractions;
}

void expect_well_formed(const std::vector<double>& f) {
    ASSERT_FALSE(f.empty());
    for (std::size_t i = 0; i < f.size(); ++i) {
        EXPECT_GT(f[i], 0.0) << "report " << i;
        EXPECT_LE(f[i], 1.0) << "report " << i;
        if (i > 0) EXPECT_GE(f[i], f[i - 1]) << "report " << i << " decreased";
    }
    EXPECT_EQ(f.back(), 1.0);
}

std::vector<double> steps_of(int n) {
    std::vector<double> v;
    for (int k = 1; k <= n; ++k) v.push_back(static_cast<double>(k) / n);
    return v;
}

TEST(Progress, EveryEngineReportsUpToOneAndChangesNoBits) {
    const Image expected = render(scene(), lights(), RenderOptions{});
    const RenderOptions cases[] = {
        {.engine = Engine::sequential},
        {.engine = Engine::lights, .max_threads = 1},
        {.engine = Engine::lights, .max_threads = 2},
        {.engine = Engine::lights, .max_threads = 3},
        {.engine = Engine::columns, .max_threads = 1},
        {.engine = Engine::columns, .max_threads = 3},
        {.engine = Engine::columns, .max_threads = 3, .column_chunk = 4},
    };
    for (const RenderOptions& o : cases) {
        SCOPED_TRACE(std::string(engine_name(o.engine)) + ", " + std::to_string(o.max_threads) + " threads, chunk " +
                     std::to_string(o.column_chunk));
        Image out;
        expect_well_formed(record(o, &out));
        EXPECT_EQ(out, expected);
    }
}

TEST(Progress, SequentialReportsEachLightThenTheShading) {
    Image out;
    EXPECT_EQ(record({.engine = Engine::sequential}, &out), steps_of(6));
}

TEST(Progress, ColumnsOnOneThreadReportsEveryPiece) {
    Image out;
    EXPECT_EQ(record({.engine = Engine::columns, .max_threads = 1}, &out), steps_of(6));
    EXPECT_EQ(record({.engine = Engine::columns, .max_threads = 1, .column_chunk = 4}, &out), steps_of(60));
}

TEST(Progress, ZeroLightsStillEndsAtOne) {
    Image out;
    Recorder rec;
    RenderOptions o{.engine = Engine::sequential};
    o.progress = [&rec](double f) { rec.fractions.push_back(f); };
    out = render(scene(), {}, o);
    EXPECT_EQ(rec.fractions, std::vector<double>{1.0});
}

}  // namespace
}  // namespace raycaster
