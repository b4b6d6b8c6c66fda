// The ground truth: the course's five published references and the 60 cases of an
// independent model, through every engine and several thread counts, bit for bit.
// The files are read from ../shared (or $RAYCASTER_SHARED_DIR); without them the
// tests skip and say so, or fail under CI=true (tests/conformance/CMakeLists.txt
// checks both).
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "raycaster/png.hpp"
#include "raycaster/render.hpp"
#include "test_support.hpp"

namespace raycaster {
namespace {

namespace fs = std::filesystem;

struct Case {
    std::string name;
    fs::path scene, lights, expected;
};

std::vector<Case> load_cases(const fs::path& dir, const char* expected_key) {
    std::ifstream in(dir / "cases.json");
    const auto doc = nlohmann::json::parse(in);
    std::vector<Case> cases;
    for (const auto& c : doc.at("cases")) {
        cases.push_back({c.at("name").get<std::string>(), dir / c.at("scene").get<std::string>(),
                         dir / c.at("lights").get<std::string>(), dir / c.at(expected_key).get<std::string>()});
    }
    return cases;
}

void check_all_engines(const std::vector<Case>& cases, std::size_t expected_count) {
    ASSERT_EQ(cases.size(), expected_count);
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const Image scene = read_png(c.scene.string());
        const std::vector<Light> lights = load_lights_file(c.lights.string());
        const Image expected = read_png(c.expected.string());
        EXPECT_TRUE(testing::same_image(expected, raycast_sequential(scene, lights))) << "sequential";
        RenderStats unpruned;
        EXPECT_TRUE(testing::same_image(
            expected,
            render(scene, lights, {.engine = Engine::sequential, .max_threads = 1, .prune = false}, &unpruned)))
            << "sequential without pruning";
        EXPECT_TRUE(testing::walked_every_pair(unpruned, scene, lights));
        const int many = static_cast<int>(std::max<std::size_t>(lights.size(), scene.width())) + 3;
        for (int threads : {1, 2, 3, 7, many}) {
            EXPECT_TRUE(testing::same_image(expected, raycast_parallel_lights(scene, lights, threads)))
                << "lights engine, " << threads << " threads";
            EXPECT_TRUE(testing::same_image(expected, raycast_parallel_columns(scene, lights, threads)))
                << "columns engine, " << threads << " threads";
            for (int chunk : {1, 5}) {
                const RenderOptions dealt{.engine = Engine::columns, .max_threads = threads, .column_chunk = chunk};
                RenderStats st;
                EXPECT_TRUE(testing::same_image(expected, render(scene, lights, dealt, &st)))
                    << "columns engine, " << threads << " threads, chunks of " << chunk;
                // Every chunk of `chunk` columns was lit once, by min(threads, chunks) threads.
                const int chunks = (scene.width() + chunk - 1) / chunk;
                EXPECT_EQ(st.column_pieces, chunks) << threads << " threads, chunks of " << chunk;
                EXPECT_EQ(st.threads, std::min(threads, chunks)) << threads << " threads, chunks of " << chunk;
            }
        }
    }
}

TEST(Conformance, CourseReferences) {
    const auto dir = testing::shared_subdir("course", "course references");
    if (!dir) return;  // skipped, or failed under CI=true, naming the folder
    check_all_engines(load_cases(*dir, "reference"), 5);
}

TEST(Conformance, IndependentModelCases) {
    const auto dir = testing::shared_subdir("conformance", "conformance cases");
    if (!dir) return;
    check_all_engines(load_cases(*dir, "expected"), 60);
}

}  // namespace
}  // namespace raycaster
