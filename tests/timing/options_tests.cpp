// The harness's command line and its plan: every expected value below is read
// off the option text or counted by hand from the rules in timing_options.hpp;
// the messages are CLI11's form ("--option: " before ours) with the texts of
// numbers.cpp and timing_options.cpp.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "apps/timing_options.hpp"

namespace raycaster::apps {
namespace {

// Runs the parser and returns the message CLI11 throws, or "" when it accepts.
std::string error_of(const std::vector<std::string>& args) {
    try {
        parse_timing_options(args);
    } catch (const CLI::ParseError& e) {
        return e.what();
    }
    return "";
}

TEST(Sizes, ParseWidthByHeight) {
    const TimingOptions o = parse_timing_options({"--sizes", "128x128,512x256,1x3"});
    ASSERT_EQ(o.sizes.size(), 3u);
    EXPECT_EQ(o.sizes[0], (ImageSize{.width = 128, .height = 128}));
    EXPECT_EQ(o.sizes[1], (ImageSize{.width = 512, .height = 256}));  // width first: not a square, so a swap would show
    EXPECT_EQ(o.sizes[2], (ImageSize{.width = 1, .height = 3}));
    EXPECT_EQ(parse_size("65536x1"), (ImageSize{.width = 65536, .height = 1}));
}

TEST(Sizes, RefuseMalformedItemsNamingThem) {
    for (const char* bad : {"12y4", "0x5", "5x0", "x5", "5x", "-3x4", "4x4x4", "3 x4", "70000x1", "0x10x4"}) {
        EXPECT_FALSE(parse_size(bad).has_value()) << bad;
        EXPECT_EQ(error_of({"--sizes", bad}),
                  std::string("--sizes: '") + bad + "' is not WIDTHxHEIGHT with both in 1..65536");
    }
}

TEST(Lists, CliElevenDropsEmptyItemsButRefusesAnEmptyList) {
    // CLI11 splits at the delimiter and keeps no empty item; an empty argument
    // reaches the validator as one empty item.
    EXPECT_EQ(parse_timing_options({"--lights", "1,,2"}).lights, (std::vector<int>{1, 2}));
    EXPECT_EQ(parse_timing_options({"--lights", "1,2,"}).lights, (std::vector<int>{1, 2}));
    EXPECT_EQ(error_of({"--lights", ""}), "--lights: '' is not an integer in [0, 1073741824]");
}

TEST(Lists, IntegersHonourTheirRange) {
    EXPECT_EQ(parse_timing_options({"--lights", "1,4,16"}).lights, (std::vector<int>{1, 4, 16}));
    EXPECT_EQ(parse_timing_options({"--lights", "0"}).lights, (std::vector<int>{0}));
    EXPECT_EQ(parse_timing_options({"--threads", "010,+3"}).threads, (std::vector<int>{10, 3}));  // decimal, never octal
    EXPECT_EQ(error_of({"--lights", "-1"}), "--lights: '-1' is not an integer in [0, 1073741824]");
    EXPECT_EQ(error_of({"--threads", "0"}), "--threads: '0' is not an integer in [1, 1073741824]");
    EXPECT_EQ(error_of({"--threads", "2,2.5"}), "--threads: '2.5' is not an integer in [1, 1073741824]");
    EXPECT_EQ(error_of({"--threads", "4k"}), "--threads: '4k' is not an integer in [1, 1073741824]");
    EXPECT_EQ(error_of({"--threads", "0x10"}), "--threads: '0x10' is not an integer in [1, 1073741824]");
    EXPECT_EQ(error_of({"--threads", "1073741825"}), "--threads: '1073741825' is not an integer in [1, 1073741824]");
}

TEST(Lists, RealsAreWholeAndFinite) {
    EXPECT_EQ(parse_timing_options({"--strength", "0.1,0.3,1e5,42"}).strengths,
              (std::vector<double>{0.1, 0.3, 100000.0, 42.0}));
    EXPECT_EQ(parse_timing_options({"--densities", "0,0.1"}).densities, (std::vector<double>{0.0, 0.1}));
    for (const char* bad : {"abc", "0.1x", "1e400", "nan", "inf", " 1", "-5", "0"}) {
        EXPECT_EQ(error_of({"--strength", bad}), std::string("--strength: '") + bad + "' is not a finite number > 0");
    }
    EXPECT_EQ(error_of({"--densities", "0.1,1"}), "--densities: '1' is not a finite number in [0, 1)");
    EXPECT_EQ(error_of({"--densities", "-0.1"}), "--densities: '-0.1' is not a finite number in [0, 1)");
    EXPECT_EQ(error_of({"--config-budget", "-1"}), "--config-budget: '-1' is not a finite number >= 0");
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
    EXPECT_THROW(parse_timing_options({"--help"}), CLI::CallForHelp);
    const TimingOptions o = parse_timing_options(
        {"--scene", "a.png", "--scene", "b,c.png", "--peer", "libtcod,naive", "--peer", "naive"});
    EXPECT_EQ(o.scenes, (std::vector<std::string>{"a.png", "b,c.png"}));  // a file name is not split at commas
    EXPECT_EQ(o.peers, (std::vector<Peer>{Peer::libtcod, Peer::naive}));  // asked twice, measured once
    EXPECT_EQ(parse_timing_options({"--peer", "precise,analytic"}).peers,
              (std::vector<Peer>{Peer::precise, Peer::analytic}));
    const TimingOptions sum = parse_timing_options({"--sum", "--sum-threads", "3,5", "--sum-elements", "1000"});
    EXPECT_EQ(sum.sum_threads, (std::vector<int>{3, 5}));
    EXPECT_EQ(sum.sum_elements, 1000u);
    EXPECT_EQ(parse_timing_options({"--seed", "18446744073709551615"}).seed, 18446744073709551615u);
    EXPECT_EQ(parse_timing_options({"--engines", "lights,lights,sequential"}).engines,
              (std::vector<Engine>{Engine::lights, Engine::sequential}));
}

TEST(Options, ErrorsInCliElevensFormNameTheOptionAndTheValue) {
    EXPECT_EQ(error_of({"--bogus"}), "The following argument was not expected: --bogus");
    EXPECT_EQ(error_of({"--reps", "0"}), "--reps: '0' is not an integer in [1, 1073741824]");
    EXPECT_EQ(error_of({"--warmup", "-1"}), "--warmup: '-1' is not an integer in [0, 1073741824]");
    EXPECT_EQ(error_of({"--threads"}), "--threads: 1 required N,...:in [1, 1073741824] missing");
    EXPECT_EQ(error_of({"--engines", "gpu"}), "--engines: 'gpu' is not one of sequential,lights,columns");
    EXPECT_EQ(error_of({"--engines", "0"}), "--engines: '0' is not one of sequential,lights,columns");  // names only
    EXPECT_EQ(error_of({"--layouts", "ring"}), "--layouts: 'ring' is not one of assignment,cluster");
    EXPECT_EQ(error_of({"--peer", "opencv"}), "--peer: 'opencv' is not one of naive,exact,precise,analytic,libtcod");
    EXPECT_EQ(error_of({"--seed", "-1"}), "--seed: '-1' is not an integer in [0, 18446744073709551615]");
    EXPECT_EQ(error_of({"--seed", "18446744073709551616"}),
              "--seed: '18446744073709551616' is not an integer in [0, 18446744073709551615]");
    EXPECT_EQ(error_of({"--sum-elements", "0", "--sum"}), "--sum-elements: '0' is not an integer in [1, 17179869184]");
    EXPECT_EQ(error_of({"--sum=yes"}), "sum was given a disallowed flag override");
    EXPECT_EQ(error_of({"--label", "a,b"}), "--label: 'a,b' must be non-empty, without , \" or line breaks");
    EXPECT_EQ(error_of({"--csv", ""}), "--csv: the file name is empty");
    EXPECT_EQ(error_of({"--csv", "x.csv", "--reps", "2"}), "");
}

TEST(Options, ModesRefuseTheOptionsOfAnother) {
    EXPECT_EQ(error_of({"--sum", "--accuracy"}), "--sum excludes --accuracy");
    EXPECT_EQ(error_of({"--sum", "--sizes", "8x8"}), "--sizes excludes --sum");
    EXPECT_EQ(error_of({"--accuracy", "--lights", "2"}), "--lights excludes --accuracy");
    EXPECT_EQ(error_of({"--sum-threads", "2"}), "--sum-threads requires --sum");
    // What every mode takes.
    EXPECT_EQ(error_of({"--accuracy", "--reps", "2", "--seed", "3", "--csv", "a.csv"}), "");
    EXPECT_EQ(error_of({"--sum", "--reps", "2", "--warmup", "0", "--no-progress"}), "");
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
    EXPECT_EQ(error_of({"--column-chunks", "-1"}), "--column-chunks: '-1' is not an integer in [0, 1073741824]");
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
        parse_timing_options(
            {"--scene", "a.png", "--scene", "b.png", "--lights", "8", "--strength", "1e5,42", "--peer", "naive"}),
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
