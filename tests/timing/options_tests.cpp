// The harness's command line and its plan: every expected value below is read
// off the option text or counted by hand from the rules in timing_options.hpp.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "apps/timing_options.hpp"

namespace raycaster::apps {
namespace {

// Runs the parser and returns the message it throws, or "" when it accepts.
std::string error_of(const std::vector<std::string>& args) {
    try {
        parse_timing_options(args);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "";
}

TEST(SizeList, ParsesWidthByHeight) {
    const std::vector<ImageSize> sizes = parse_size_list("128x128,512x256,1x3", "--sizes");
    ASSERT_EQ(sizes.size(), 3u);
    EXPECT_EQ(sizes[0], (ImageSize{128, 128}));
    EXPECT_EQ(sizes[1], (ImageSize{512, 256}));  // width first: not a square, so a swap would show
    EXPECT_EQ(sizes[2], (ImageSize{1, 3}));
}

TEST(SizeList, RefusesMalformedItemsNamingThem) {
    for (const char* bad : {"12y4", "0x5", "5x0", "x5", "5x", "-3x4", "4x4x4", "3 x4", "70000x1"}) {
        try {
            parse_size_list(bad, "--sizes");
            ADD_FAILURE() << "accepted " << bad;
        } catch (const std::invalid_argument& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find("--sizes"), std::string::npos) << message;
            EXPECT_NE(message.find(bad), std::string::npos) << message;
        }
    }
}

TEST(Lists, RefuseEmptyListsAndEmptyItems) {
    EXPECT_THROW(parse_int_list("", "--lights", 0), std::invalid_argument);
    EXPECT_THROW(parse_int_list("1,,2", "--lights", 0), std::invalid_argument);
    EXPECT_THROW(parse_int_list("1,2,", "--lights", 0), std::invalid_argument);
    EXPECT_THROW(parse_double_list(",0.1", "--densities"), std::invalid_argument);
}

TEST(IntList, ParsesAndHonoursTheMinimum) {
    EXPECT_EQ(parse_int_list("1,4,16", "--lights", 0), (std::vector<int>{1, 4, 16}));
    EXPECT_EQ(parse_int_list("0", "--lights", 0), (std::vector<int>{0}));
    EXPECT_THROW(parse_int_list("-1", "--lights", 0), std::invalid_argument);
    EXPECT_THROW(parse_int_list("0", "--threads", 1), std::invalid_argument);
    EXPECT_THROW(parse_int_list("2.5", "--threads", 1), std::invalid_argument);
    EXPECT_THROW(parse_int_list("4k", "--threads", 1), std::invalid_argument);
}

TEST(DoubleList, ParsesWholeFiniteNumbersOnly) {
    EXPECT_EQ(parse_double_list("0,0.1,0.3,1e5", "--strength"), (std::vector<double>{0.0, 0.1, 0.3, 100000.0}));
    EXPECT_THROW(parse_double_list("abc", "--strength"), std::invalid_argument);
    EXPECT_THROW(parse_double_list("0.1x", "--strength"), std::invalid_argument);
    EXPECT_THROW(parse_double_list("1e400", "--strength"), std::invalid_argument);  // overflows to inf
    EXPECT_THROW(parse_double_list("nan", "--strength"), std::invalid_argument);
    EXPECT_THROW(parse_double_list(" 1", "--strength"), std::invalid_argument);
}

TEST(Options, DefaultsWhenNothingIsGiven) {
    const TimingOptions o = parse_timing_options({});
    EXPECT_EQ(o.mode, TimingOptions::Mode::sweep);
    EXPECT_EQ(o.reps, 5);
    EXPECT_EQ(o.naive_reps, 0);  // as --reps
    EXPECT_EQ(o.config_budget, 0.0);  // no limit
    EXPECT_EQ(o.warmup, 1);
    EXPECT_EQ(o.seed, 1u);
    EXPECT_TRUE(o.csv.empty());
    EXPECT_TRUE(o.sizes.empty());
    EXPECT_EQ(o.sum_threads, (std::vector<int>{1, 2, 4, 10, 100, 1000}));  // the assignment's Task 0 list
}

TEST(Options, ParsesEverySweepOption) {
    const TimingOptions o = parse_timing_options(
        {"--sizes", "128x128,512x512", "--lights", "1,4,16", "--densities", "0,0.1,0.3", "--threads", "1,2,4,8",
         "--engines", "columns,sequential", "--strength", "42", "--reps", "3", "--warmup", "0", "--seed", "77",
         "--csv=out.csv", "--label", "mine", "--peer", "naive", "--no-progress", "--naive-reps", "2",
         "--config-budget", "2.5"});
    EXPECT_EQ(o.sizes, (std::vector<ImageSize>{{128, 128}, {512, 512}}));
    EXPECT_EQ(o.lights, (std::vector<int>{1, 4, 16}));
    EXPECT_EQ(o.densities, (std::vector<double>{0.0, 0.1, 0.3}));
    EXPECT_EQ(o.threads, (std::vector<int>{1, 2, 4, 8}));
    EXPECT_EQ(o.engines, (std::vector<Engine>{Engine::columns, Engine::sequential}));
    EXPECT_EQ(o.strengths, (std::vector<double>{42.0}));
    EXPECT_EQ(o.reps, 3);
    EXPECT_EQ(o.naive_reps, 2);
    EXPECT_EQ(o.config_budget, 2.5);
    EXPECT_EQ(o.warmup, 0);
    EXPECT_EQ(o.seed, 77u);
    EXPECT_EQ(o.csv, "out.csv");
    EXPECT_EQ(o.label, "mine");
    EXPECT_EQ(o.peers, (std::vector<Peer>{Peer::naive}));
    EXPECT_FALSE(o.progress);
}

TEST(Options, ModesAndRepeatableOptions) {
    EXPECT_EQ(parse_timing_options({"--sum"}).mode, TimingOptions::Mode::sum);
    EXPECT_EQ(parse_timing_options({"--accuracy"}).mode, TimingOptions::Mode::accuracy);
    EXPECT_EQ(parse_timing_options({"--help"}).mode, TimingOptions::Mode::help);
    const TimingOptions o = parse_timing_options(
        {"--scene", "a.png", "--scene", "b.png", "--peer", "libtcod,naive", "--peer", "naive", "--sum-threads", "3,5",
         "--sum-elements", "1000"});
    EXPECT_EQ(o.scenes, (std::vector<std::string>{"a.png", "b.png"}));
    EXPECT_EQ(o.peers, (std::vector<Peer>{Peer::libtcod, Peer::naive}));  // asked twice, measured once
    EXPECT_EQ(o.sum_threads, (std::vector<int>{3, 5}));
    EXPECT_EQ(o.sum_elements, 1000u);
}

TEST(Options, ErrorsNameTheOptionAndTheValue) {
    const std::string density = error_of({"--densities", "0.1,1"});
    EXPECT_NE(density.find("--densities"), std::string::npos) << density;
    EXPECT_NE(error_of({"--bogus"}).find("--bogus"), std::string::npos);
    EXPECT_NE(error_of({"--reps", "0"}).find("'0'"), std::string::npos);
    EXPECT_NE(error_of({"--threads"}).find("a value is required"), std::string::npos);
    EXPECT_NE(error_of({"--engines", "gpu"}).find("gpu"), std::string::npos);
    EXPECT_NE(error_of({"--peer", "opencv"}).find("opencv"), std::string::npos);
    EXPECT_NE(error_of({"--strength", "-5"}).find("--strength"), std::string::npos);
    EXPECT_NE(error_of({"--seed", "-1"}).find("--seed"), std::string::npos);
    EXPECT_NE(error_of({"--config-budget", "-1"}).find("--config-budget"), std::string::npos);
    EXPECT_NE(error_of({"--sum=yes"}).find("takes no value"), std::string::npos);
    EXPECT_NE(error_of({"--label", "a,b"}).find("--label"), std::string::npos);
    EXPECT_EQ(error_of({"--csv", "x.csv", "--reps", "2"}), "");
}

std::size_t count_sweep(const std::vector<PlannedConfig>& plan, const std::string& sweep) {
    std::size_t n = 0;
    for (const PlannedConfig& p : plan) n += p.scene.sweep == sweep ? 1 : 0;
    return n;
}

TEST(Plan, DefaultSweepsCoverTheStudy) {
    const std::vector<PlannedConfig> plan = make_plan(parse_timing_options({}), 2);
    // threads: one configuration; size: 64, 128, 256, 512; lights: 1, 2, 4, 8, 16;
    // density: 0, 0.05, 0.1, 0.2, 0.4.
    EXPECT_EQ(count_sweep(plan, "threads"), 1u);
    EXPECT_EQ(count_sweep(plan, "size"), 4u);
    EXPECT_EQ(count_sweep(plan, "lights"), 5u);
    EXPECT_EQ(count_sweep(plan, "density"), 5u);
    ASSERT_EQ(plan.size(), 15u);
    // The threads configuration: sequential once, then lights and columns at 1, 2,
    // 4, 8 and 16 threads: 1 + 5 + 5 runs.
    EXPECT_EQ(plan[0].runs.size(), 11u);
    EXPECT_EQ(plan[0].runs[0], (PlannedRun{.engine = Engine::sequential, .threads = 1}));
}

TEST(Plan, ProductOfTheListsGiven) {
    const std::vector<PlannedConfig> plan =
        make_plan(parse_timing_options({"--sizes", "16x16,32x8", "--lights", "1,2,3", "--threads", "1,2"}), 2);
    ASSERT_EQ(plan.size(), 6u);  // 2 sizes x 3 light counts x 1 density x 1 strength
    for (const PlannedConfig& p : plan) {
        EXPECT_EQ(p.scene.sweep, "custom");
        EXPECT_EQ(p.scene.density, 0.1);  // the default density
        EXPECT_EQ(p.runs.size(), 5u);     // sequential + 2 engines x 2 thread counts
    }
    EXPECT_EQ(plan[0].scene.size, (ImageSize{16, 16}));
    EXPECT_EQ(plan[3].scene.size, (ImageSize{32, 8}));
    EXPECT_EQ(plan[4].scene.lights, 2);
}

TEST(Plan, LayoutsMultiplyTheConfigurations) {
    const std::vector<PlannedConfig> plan =
        make_plan(parse_timing_options({"--layouts", "assignment,cluster", "--lights", "4,8"}), 2);
    ASSERT_EQ(plan.size(), 4u);  // 2 light counts x 2 layouts, layouts innermost
    EXPECT_EQ(plan[0].scene.layout, Layout::assignment);
    EXPECT_EQ(plan[1].scene.layout, Layout::cluster);
    EXPECT_EQ(plan[1].scene.lights, 4);
    EXPECT_EQ(plan[2].scene.lights, 8);
    EXPECT_NE(error_of({"--layouts", "ring"}).find("ring"), std::string::npos);
}

TEST(Plan, ColumnChunksMultiplyOnlyTheColumnsEngine) {
    const std::vector<PlannedConfig> plan =
        make_plan(parse_timing_options({"--threads", "2", "--column-chunks", "0,8"}), 2);
    ASSERT_EQ(plan.size(), 1u);
    // sequential; lights at 2; columns at 2 in blocks, then in chunks of 8.
    const std::vector<PlannedRun> expected = {{.engine = Engine::sequential, .threads = 1, .column_chunk = 0},
                                              {.engine = Engine::lights, .threads = 2, .column_chunk = 0},
                                              {.engine = Engine::columns, .threads = 2, .column_chunk = 0},
                                              {.engine = Engine::columns, .threads = 2, .column_chunk = 8}};
    EXPECT_EQ(plan[0].runs, expected);
    EXPECT_THROW(parse_timing_options({"--column-chunks", "-1"}), std::invalid_argument);
}

TEST(Plan, SequentialIgnoresThreadCounts) {
    const std::vector<PlannedConfig> plan =
        make_plan(parse_timing_options({"--engines", "sequential", "--threads", "4,8"}), 2);
    ASSERT_EQ(plan.size(), 1u);
    EXPECT_EQ(plan[0].runs, (std::vector<PlannedRun>{{.engine = Engine::sequential, .threads = 1}}));
}

TEST(Plan, UnspecifiedThreadsUseTheCores) {
    const std::vector<PlannedConfig> plan = make_plan(parse_timing_options({"--lights", "4", "--engines", "columns"}), 3);
    ASSERT_EQ(plan.size(), 1u);
    // Without --column-chunks the columns engine runs with the library's default (blocks).
    EXPECT_EQ(plan[0].runs,
              (std::vector<PlannedRun>{
                  {.engine = Engine::columns, .threads = 3, .column_chunk = raycaster::kDefaultColumnChunk}}));
    EXPECT_EQ(raycaster::kDefaultColumnChunk, 0);
}

TEST(Plan, ScenesReplaceGeneratedOnesAndPeersRideAlong) {
    const std::vector<PlannedConfig> plan = make_plan(
        parse_timing_options({"--scene", "a.png", "--scene", "b.png", "--lights", "8", "--strength", "1e5,42",
                              "--peer", "naive"}),
        2);
    ASSERT_EQ(plan.size(), 4u);  // 2 strengths x 2 scenes
    EXPECT_EQ(plan[0].scene.scene_file, "a.png");
    EXPECT_EQ(plan[0].scene.strength, 1e5);
    EXPECT_EQ(plan[1].scene.scene_file, "b.png");
    EXPECT_EQ(plan[2].scene.strength, 42.0);
    EXPECT_EQ(plan[0].peers, (std::vector<Peer>{Peer::naive}));
}

}  // namespace
}  // namespace raycaster::apps
