// ZeroedArray (include/raycaster/zeroed_array.hpp): every array starts as zero
// bytes, whether its block is fresh from the kernel, small from calloc, or reused
// from the cache after another owner wrote all over it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <thread>
#include <vector>
#include <utility>

#include "raycaster/image.hpp"
#include "raycaster/zeroed_array.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define RAYCASTER_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RAYCASTER_TEST_ASAN 1
#endif
#endif
#ifdef RAYCASTER_TEST_ASAN
#include <sanitizer/asan_interface.h>
#endif

namespace raycaster {
namespace {

using detail::ZeroedArray;

bool all_zero(const ZeroedArray<std::uint8_t>& a) {
    return std::all_of(a.data(), a.data() + a.size(), [](std::uint8_t b) { return b == 0; });
}

TEST(ZeroedArray, FreshArraysAreZero) {
    // Below the huge-page threshold (calloc), at it (64 KiB), and several huge pages.
    for (const std::size_t n : {std::size_t{1}, std::size_t{4096}, std::size_t{65535}, std::size_t{65536},
                                std::size_t{3} << 20, (std::size_t{5} << 20) + 7}) {
        const ZeroedArray<std::uint8_t> a(n);
        ASSERT_EQ(a.size(), n);
        EXPECT_TRUE(all_zero(a)) << n << " bytes";
    }
    const ZeroedArray<std::uint8_t> none;
    EXPECT_TRUE(none.empty());
    EXPECT_EQ(none.data(), nullptr);
}

TEST(ZeroedArray, AReusedBlockIsClearedAgain) {
    // A 300 KB block rounds up to one 2 MiB huge page; freed, it is kept, and the
    // next array of the same rounded length gets it back (the cache hands out the
    // most recently kept block; the same address shows the reuse path ran)
    // cleared, also when the new array is a different size.
    const std::uint8_t* first = nullptr;
    {
        ZeroedArray<std::uint8_t> a(300'000);
        std::memset(a.data(), 0xAB, a.size());
        first = a.data();
    }
    ZeroedArray<std::uint8_t> b(1'500'000);
    EXPECT_EQ(b.data(), first);
    EXPECT_TRUE(all_zero(b));
    std::memset(b.data(), 0xCD, b.size());
    const std::uint8_t* second = b.data();
    b = ZeroedArray<std::uint8_t>();  // frees it back to the cache
    const ZeroedArray<std::uint8_t> c(200'000);
    EXPECT_EQ(c.data(), second);
    EXPECT_TRUE(all_zero(c));
}

TEST(ZeroedArray, ABlockWrittenByAnUninitialisedOwnerIsClearedForTheNext) {
    // The encoder's buffers (allocate_uninitialized) reuse blocks without clearing
    // them; the next zeroed array must still read zero.
    void* raw = detail::allocate_uninitialized(400'000);
    std::memset(raw, 0x5A, 400'000);
    detail::free_zeroed(raw, 400'000);
    const ZeroedArray<std::uint8_t> a(400'000);
    EXPECT_EQ(static_cast<const void*>(a.data()), raw);
    EXPECT_TRUE(all_zero(a));
}

TEST(ZeroedArray, APageBlockIsKeptByTheThreadThatFreedIt) {
    // 20,000 and 17,000 bytes are both five 4 KiB pages with the block's header: the
    // second array gets the first's block back, cleared, on the thread that freed
    // it. Another thread cannot have it while it is kept (malloc does not hand out a
    // block it still counts as in use).
    const std::uint8_t* first = nullptr;
    std::size_t kept = 0;  // with `a` made (it may have taken a block kept before)
    {
        ZeroedArray<std::uint8_t> a(20'000);
        kept = detail::page_blocks_kept_by_this_thread();
        std::memset(a.data(), 0xAB, a.size());
        first = a.data();
    }
    EXPECT_EQ(detail::page_blocks_kept_by_this_thread(), kept + 1);
    const std::uint8_t* elsewhere = nullptr;
    std::thread([&] {
        const ZeroedArray<std::uint8_t> other(17'000);
        elsewhere = other.data();
    }).join();
    EXPECT_NE(elsewhere, first);
    ZeroedArray<std::uint8_t> b(17'000);
    EXPECT_EQ(b.data(), first);
    EXPECT_EQ(detail::page_blocks_kept_by_this_thread(), kept);
    EXPECT_TRUE(all_zero(b));
    // A block of another length (six pages) is not that one.
    std::memset(b.data(), 0xCD, b.size());
    const ZeroedArray<std::uint8_t> c(24'000);
    EXPECT_NE(c.data(), first);
    EXPECT_TRUE(all_zero(c));
}

TEST(ZeroedArray, APageBlockFreedByAnotherThreadIsNotKeptThere) {
    // Made here and freed on another thread, the block goes to the shared cache, not
    // to the other thread's list; an array of its length made here next gets it,
    // cleared (the cache hands out the block kept last; no other test here makes
    // blocks of ten pages, which this thread's own list would give first).
    auto made_here = std::make_unique<ZeroedArray<std::uint8_t>>(40'000);
    std::memset(made_here->data(), 0x77, made_here->size());
    const std::uint8_t* first = made_here->data();
    std::size_t kept_there_before = 0, kept_there_after = 0;
    std::thread([&] {
        kept_there_before = detail::page_blocks_kept_by_this_thread();
        made_here.reset();
        kept_there_after = detail::page_blocks_kept_by_this_thread();
    }).join();
    EXPECT_EQ(kept_there_after, kept_there_before);
    const std::size_t kept_here = detail::page_blocks_kept_by_this_thread();
    const ZeroedArray<std::uint8_t> again(39'000);
    EXPECT_EQ(again.data(), first);
    EXPECT_EQ(detail::page_blocks_kept_by_this_thread(), kept_here);  // not from this thread's own list
    EXPECT_TRUE(all_zero(again));
}

#ifdef RAYCASTER_TEST_ASAN
TEST(ZeroedArray, UnderTheAddressSanitizerAPageBlockIsPoisonedPastItsBytesAndWhileKept) {
    // The sanitizer sees a page block only as one larger malloc block that is never
    // freed while kept: the library poisons what the owner may not touch, so that
    // an overrun or a use after free is still reported.
    const std::uint8_t* p = nullptr;
    {
        const ZeroedArray<std::uint8_t> a(10'000);
        p = a.data();
        EXPECT_FALSE(__asan_address_is_poisoned(p));
        EXPECT_FALSE(__asan_address_is_poisoned(p + 9'999));
        EXPECT_TRUE(__asan_address_is_poisoned(p + 10'000));
        EXPECT_TRUE(__asan_address_is_poisoned(p - 1));  // the header
    }
    EXPECT_TRUE(__asan_address_is_poisoned(p));  // kept, owned by no one
    const ZeroedArray<std::uint8_t> b(10'000);
    ASSERT_EQ(b.data(), p);
    EXPECT_FALSE(__asan_address_is_poisoned(p));
}
#endif

TEST(ZeroedArray, AThreadFreesTheBlocksItKeptWhenItEnds) {
    // Run under the address sanitizer's leak check, a kept block that outlived its
    // thread would be reported; here, the blocks are written after the thread's
    // first arrays are gone, so that a block handed out twice would show.
    std::thread([] {
        for (int round = 0; round < 3; ++round) {
            std::vector<ZeroedArray<std::uint32_t>> arrays;
            for (std::size_t n = 1'024; n < 16'384; n += 1'000) arrays.emplace_back(n);
            for (auto& a : arrays) {
                EXPECT_TRUE(std::all_of(a.data(), a.data() + a.size(), [](std::uint32_t v) { return v == 0; }));
                std::fill(a.data(), a.data() + a.size(), 0xFFFFFFFFu);
            }
        }
    }).join();
}

TEST(ZeroedArray, CopiesAndMoves) {
    ZeroedArray<std::uint32_t> a(100'000);
    for (std::size_t i = 0; i < a.size(); ++i) a[i] = static_cast<std::uint32_t>(i * 7);
    const ZeroedArray<std::uint32_t> copy(a);
    ASSERT_EQ(copy.size(), a.size());
    EXPECT_NE(copy.data(), a.data());
    EXPECT_TRUE(std::equal(a.data(), a.data() + a.size(), copy.data()));
    const std::uint32_t* storage = a.data();
    const ZeroedArray<std::uint32_t> moved(std::move(a));
    EXPECT_EQ(moved.data(), storage);
    EXPECT_TRUE(a.empty());  // NOLINT(bugprone-use-after-move): a moved-from array is empty by contract
    EXPECT_EQ(moved[99'999], 99'999u * 7);
}

TEST(ZeroedArray, ImagesStartBlackOrFilled) {
    const Image black(300, 200);  // 180,000 bytes: a huge-page block
    EXPECT_TRUE(std::all_of(black.pixels().begin(), black.pixels().end(), [](Color c) { return c == kBlack; }));
    const Color fill{.r = 7, .g = 8, .b = 9};
    const Image grey(300, 200, fill);
    EXPECT_TRUE(std::all_of(grey.pixels().begin(), grey.pixels().end(), [fill](Color c) { return c == fill; }));
    Image copy = grey;
    EXPECT_TRUE(copy == grey);
    copy.at(299, 199) = Color{.r = 7, .g = 8, .b = 10};
    EXPECT_FALSE(copy == grey);
    EXPECT_FALSE(Image(2, 3) == Image(3, 2));
    // A moved-from image is 0 x 0: equal to an empty image, not to its old size.
    Image source(4, 4);
    const Image taken = std::move(source);
    EXPECT_EQ(taken.width(), 4);
    EXPECT_EQ(source.width(), 0);   // NOLINT(bugprone-use-after-move): the moved-from state is the contract
    EXPECT_TRUE(source == Image());  // NOLINT(bugprone-use-after-move)
    EXPECT_FALSE(source == Image(4, 4));
}

}  // namespace
}  // namespace raycaster
