// The work split (src/engines/split.hpp): pure arithmetic, tested without threads.
#include <gtest/gtest.h>

#include <cstddef>
#include <stdexcept>
#include <vector>

#include "engines/split.hpp"

namespace raycaster::detail {
namespace {

TEST(Split, EveryItemExactlyOnceInOrderForAllSmallCounts) {
    // For every count 0..50 and parts 1..60 (so more parts than items too), the
    // parts laid end to end cover 0..count-1 once each, in order: each part begins
    // where the previous ended, the first at 0 and the last ends at count.
    for (std::size_t count = 0; count <= 50; ++count) {
        for (std::size_t parts = 1; parts <= 60; ++parts) {
            std::vector<int> seen(count, 0);
            std::size_t next = 0;
            for (std::size_t i = 0; i < parts; ++i) {
                const Range r = split(count, parts, i);
                ASSERT_EQ(r.begin, next) << "count " << count << " parts " << parts << " part " << i;
                ASSERT_LE(r.begin, r.end) << "count " << count << " parts " << parts << " part " << i;
                ASSERT_LE(r.end, count) << "count " << count << " parts " << parts << " part " << i;
                for (std::size_t item = r.begin; item < r.end; ++item) ++seen[item];
                next = r.end;
            }
            ASSERT_EQ(next, count) << "count " << count << " parts " << parts;
            for (std::size_t item = 0; item < count; ++item) {
                ASSERT_EQ(seen[item], 1) << "item " << item << " count " << count << " parts " << parts;
            }
        }
    }
}

TEST(Split, SizesDifferByAtMostOneAndTheFirstRemainderPartsAreLarger) {
    // With q = count / parts and r = count % parts, parts 0..r-1 hold q + 1 items
    // and parts r..parts-1 hold q (worked out from the two facts that the sizes
    // sum to count and differ by at most one, the larger ones first).
    for (std::size_t count = 0; count <= 50; ++count) {
        for (std::size_t parts = 1; parts <= 60; ++parts) {
            const std::size_t q = count / parts;
            const std::size_t r = count % parts;
            for (std::size_t i = 0; i < parts; ++i) {
                const std::size_t expected = i < r ? q + 1 : q;
                ASSERT_EQ(split(count, parts, i).size(), expected)
                    << "count " << count << " parts " << parts << " part " << i;
            }
        }
    }
}

TEST(Split, HandWorkedExamples) {
    // 10 items in 3 parts: 10 = 3 * 3 + 1, so sizes 4, 3, 3: [0,4) [4,7) [7,10).
    EXPECT_EQ(split(10, 3, 0), (Range{0, 4}));
    EXPECT_EQ(split(10, 3, 1), (Range{4, 7}));
    EXPECT_EQ(split(10, 3, 2), (Range{7, 10}));
    // 7 items in 7 parts: one each.
    EXPECT_EQ(split(7, 7, 3), (Range{3, 4}));
    // 1 part takes everything.
    EXPECT_EQ(split(13, 1, 0), (Range{0, 13}));
}

TEST(Split, MorePartsThanItems) {
    // 3 items in 5 parts: q = 0, r = 3: one item each for parts 0..2, then empty
    // parts that start (and end) at 3.
    EXPECT_EQ(split(3, 5, 0), (Range{0, 1}));
    EXPECT_EQ(split(3, 5, 1), (Range{1, 2}));
    EXPECT_EQ(split(3, 5, 2), (Range{2, 3}));
    EXPECT_EQ(split(3, 5, 3), (Range{3, 3}));
    EXPECT_EQ(split(3, 5, 4), (Range{3, 3}));
    EXPECT_TRUE(split(3, 5, 4).empty());
}

TEST(Split, ZeroItems) {
    for (std::size_t parts = 1; parts <= 8; ++parts) {
        for (std::size_t i = 0; i < parts; ++i) {
            EXPECT_EQ(split(0, parts, i), (Range{0, 0})) << "parts " << parts << " part " << i;
        }
    }
}

TEST(Split, LargeCountsDoNotOverflow) {
    // count near the top of size_t: the last part must still end at count.
    const std::size_t count = static_cast<std::size_t>(-1) - 6;
    const std::size_t parts = 7;
    EXPECT_EQ(split(count, parts, parts - 1).end, count);
    EXPECT_EQ(split(count, parts, 0).begin, 0u);
}

TEST(Split, InvalidArgumentsThrow) {
    EXPECT_THROW(split(10, 0, 0), std::invalid_argument);  // no parts
    EXPECT_THROW(split(10, 3, 3), std::invalid_argument);  // index == parts
    EXPECT_THROW(split(0, 1, 1), std::invalid_argument);
    EXPECT_THROW(split(5, 2, 100), std::invalid_argument);
}

TEST(Split, UsableAtCompileTime) {
    // constexpr: the split of 10 into 4 is 3, 3, 2, 2.
    static_assert(split(10, 4, 0) == Range{0, 3});
    static_assert(split(10, 4, 1) == Range{3, 6});
    static_assert(split(10, 4, 2) == Range{6, 8});
    static_assert(split(10, 4, 3) == Range{8, 10});
}

}  // namespace
}  // namespace raycaster::detail
