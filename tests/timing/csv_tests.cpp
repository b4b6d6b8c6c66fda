// The CSV writer's exact output, written out by hand for each case.
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "apps/timing_csv.hpp"

namespace raycaster::apps {
namespace {

TEST(CsvEscape, QuotesOnlyWhenNeeded) {
    EXPECT_EQ(csv_escape("plain"), "plain");
    EXPECT_EQ(csv_escape(""), "");
    EXPECT_EQ(csv_escape("a,b"), "\"a,b\"");
    EXPECT_EQ(csv_escape("say \"hi\""), "\"say \"\"hi\"\"\"");
    EXPECT_EQ(csv_escape("two\nlines"), "\"two\nlines\"");
}

TEST(CsvNumber, NineSignificantDigits) {
    EXPECT_EQ(csv_number(0.000125), "0.000125");
    EXPECT_EQ(csv_number(1e5), "100000");
    EXPECT_EQ(csv_number(1.0 / 3.0), "0.333333333");
    EXPECT_EQ(csv_number(0.0), "0");
    EXPECT_EQ(csv_number(2.5e-9), "2.5e-09");
}

TEST(CsvWriter, ContextThenHeaderThenRows) {
    std::ostringstream out;
    CsvWriter csv(out, {"engine", "seconds", "note"});
    csv.context("cpu", "Some CPU\nwith a break");
    csv.context("cores", "2");
    csv.row({"sequential", "0.5", ""});
    csv.row({"columns", "0.25", "a, b"});
    EXPECT_EQ(out.str(),
              "# cpu: Some CPU with a break\n"
              "# cores: 2\n"
              "engine,seconds,note\n"
              "sequential,0.5,\n"
              "columns,0.25,\"a, b\"\n");
}

TEST(CsvWriter, HeaderOnceEvenWhenCalledTwice) {
    std::ostringstream out;
    CsvWriter csv(out, {"a"});
    csv.header();
    csv.header();
    EXPECT_EQ(out.str(), "a\n");
}

TEST(CsvWriter, RefusesBadShapes) {
    std::ostringstream out;
    EXPECT_THROW(CsvWriter(out, {}), std::invalid_argument);
    EXPECT_THROW(CsvWriter(out, {"a", "b", "a"}), std::invalid_argument);
    CsvWriter csv(out, {"a", "b"});
    EXPECT_THROW(csv.context("", "x"), std::invalid_argument);
    EXPECT_THROW(csv.context("a:b", "x"), std::invalid_argument);
    try {
        csv.row({"1"});
        ADD_FAILURE() << "a short row was accepted";
    } catch (const std::invalid_argument& e) {
        EXPECT_NE(std::string(e.what()).find("1 fields for 2 columns"), std::string::npos) << e.what();
    }
    csv.row({"1", "2"});
    EXPECT_THROW(csv.context("late", "x"), std::logic_error);
}

TEST(Context, WritesEveryKeyOnce) {
    RunContext c;
    c.cpu = "CPU X";
    c.cores = 4;
    c.compiler = "GNU 12";
    c.build_type = "Release";
    c.commit = "abc1234";
    c.dirty = true;
    c.date = "2026-01-02T03:04:05Z";
    c.command = "timing --sum";
    c.load = "0.5 0.25 0.125";
    std::ostringstream out;
    CsvWriter csv(out, {"x"});
    write_context(csv, c);
    EXPECT_EQ(out.str(),
              "# cpu: CPU X\n# cores: 4\n# compiler: GNU 12\n# build_type: Release\n"
              "# commit: abc1234 (with uncommitted changes)\n# date: 2026-01-02T03:04:05Z\n"
              "# command: timing --sum\n# load: 0.5 0.25 0.125\n");
}

TEST(Context, ReadsThisMachine) {
    const RunContext c = current_context({"timing", "--x"});
    EXPECT_FALSE(c.cpu.empty());
    EXPECT_GE(c.cores, 1);
    EXPECT_FALSE(c.commit.empty());  // a hash or "unknown", never nothing
    EXPECT_EQ(c.command, "timing --x");
    ASSERT_EQ(c.date.size(), 20u);  // YYYY-MM-DDTHH:MM:SSZ
    EXPECT_EQ(c.date[10], 'T');
    EXPECT_EQ(c.date.back(), 'Z');
    EXPECT_FALSE(c.load.empty());
}

}  // namespace
}  // namespace raycaster::apps
