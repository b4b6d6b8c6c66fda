#include "raycaster/zeroed_array.hpp"

#include <pthread.h>
#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <vector>

#if defined(__SANITIZE_ADDRESS__)
#define RAYCASTER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RAYCASTER_ASAN 1
#endif
#endif
#ifdef RAYCASTER_ASAN
#include <sanitizer/asan_interface.h>
#endif

namespace raycaster::detail {
namespace {

// Under the address sanitizer, the parts of a page block its owner may not touch
// (the header, the tail past its bytes, and all of a kept block) are poisoned, so
// that an overrun or a use after free is still reported; elsewhere these do nothing.
void poison(const void* p, std::size_t n) {
#ifdef RAYCASTER_ASAN
    ASAN_POISON_MEMORY_REGION(p, n);
#else
    static_cast<void>(p), static_cast<void>(n);
#endif
}
void unpoison(const void* p, std::size_t n) {
#ifdef RAYCASTER_ASAN
    ASAN_UNPOISON_MEMORY_REGION(p, n);
#else
    static_cast<void>(p), static_cast<void>(n);
#endif
}

// Measured on this project's VM (AMD EPYC, 2026-12-17; a 4 MiB block touched once
// per 4 KiB): a first write to a 4 KiB page costs 11 us, a whole huge page 180 us,
// so a huge page is cheaper as soon as 16 of its 512 small pages would be
// touched. Blocks from kHugeFrom up are therefore whole huge pages.
constexpr std::size_t kHugeFrom = std::size_t{64} << 10;
constexpr std::size_t kHuge = std::size_t{2} << 20;  // x86-64's transparent huge page
// Blocks from kPageFrom up to kHugeFrom are page blocks: malloc's, their lengths
// whole 4 KiB pages, which the thread that allocated one keeps when it frees it
// (ThreadPages).
// Why: glibc gives a thread's free memory back to the kernel (madvise) once more
// than 128 KiB of it lies at the top of the thread's heap, and a worker frees its
// per-light blocks (a sweep's masks, a table by d^2, the steps' buckets) at the end
// of every render, so the next render took every page again as a fault. On
// large.png with 8 lights of 1e5, rendered again and again by a program that
// leaves glibc's defaults, two threads took 999-1,014 us against 991-1,001 on one
// (AMD EPYC, 2 vCPUs, 2026-12-24; 556-579 us against 974-1,007 with them kept).
// Smaller blocks come from calloc: a render's few never add up to what glibc trims.
constexpr std::size_t kPageFrom = std::size_t{4} << 10;
constexpr std::size_t kPage = std::size_t{4} << 10;
// A page block starts with a header naming the thread that allocated it, 64 bytes
// long, so that what follows is aligned as malloc's blocks are.
struct PageHeader {
    const void* thread;
};
constexpr std::size_t kPageHeader = 64;
static_assert(sizeof(PageHeader) <= kPageHeader);

constexpr std::size_t round_up(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

// Freed blocks kept for the next allocation of the same length, so that a process
// that renders again and again (the timing harness, a game baking many maps)
// reuses pages it has already faulted in: clearing a warm block costs a memset
// (about 60 us per 2 MiB here), a fresh one a fault per huge page (180 us).
// Bounded, and small, because kept blocks stay resident: with 32 MiB blocks kept, a
// 4096 x 4096 render on the column engine peaked 50 MB higher (its two 25 MB
// buffers stayed mapped while the caller copied the image). It also holds page
// blocks that a thread freed but another had made (see ThreadPages), within the
// same 32 MiB and at most 64 of them, so that a search of the list stays short.
// fork() copies only the forking thread: the mutex is held across a fork
// (pthread_atfork), so that the child's copy is not left locked by a thread it
// does not have.
class BlockCache;
BlockCache& cache();

class BlockCache {
public:
    static constexpr std::size_t kLargestKept = std::size_t{8} << 20;
    static constexpr std::size_t kMostKept = std::size_t{32} << 20;
    static constexpr std::size_t kMostPageBlocksKept = 64;

    // Room for every block the cache may hold, so that keep() never allocates.
    BlockCache() {
        blocks_.reserve(kMostKept / kHuge + kMostPageBlocksKept);
        // Fails only for want of memory, and then a fork amid an allocation may hang the child.
        static_cast<void>(pthread_atfork([] { cache().mutex_.lock(); }, [] { cache().mutex_.unlock(); },
                                         [] { cache().mutex_.unlock(); }));
    }

    // A cached block of exactly `length` bytes, the most recently kept one (its
    // pages are the likeliest still in cache), or null.
    void* take(std::size_t length) {
        const std::lock_guard lock(mutex_);
        for (std::size_t i = blocks_.size(); i-- > 0;) {
            if (blocks_[i].length != length) continue;
            void* p = blocks_[i].p;
            blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(i));  // keeps the others in order
            kept_ -= length;
            if (length < kHuge) --page_blocks_;
            return p;
        }
        return nullptr;
    }
    // True when the cache took the block.
    bool keep(void* p, std::size_t length) {
        if (length > kLargestKept) return false;
        const bool page_block = length < kHuge;
        const std::lock_guard lock(mutex_);
        if (kept_ + length > kMostKept || (page_block && page_blocks_ == kMostPageBlocksKept)) return false;
        blocks_.push_back({.p = p, .length = length});
        kept_ += length;
        if (page_block) ++page_blocks_;
        return true;
    }

private:
    struct Block {
        void* p = nullptr;
        std::size_t length = 0;
    };
    std::mutex mutex_;
    std::vector<Block> blocks_;
    std::size_t kept_ = 0;
    std::size_t page_blocks_ = 0;  // blocks shorter than a huge page

    friend BlockCache& cache();
};

// Never destroyed: blocks freed by static destructors after main may still come back.
BlockCache& cache() {
    static BlockCache* c = new BlockCache;
    return *c;
}

// The page blocks this thread allocated and then freed, kept for its own next
// allocations of the same length, without a lock. Only its own: their lines are
// still in this core's cache (with one list for all threads, a block freed by one
// went to the other, and two threads rendering large_dense.png took 90-92 us
// against 78-79, large.png 608-612 against 587, in `timing`'s pairs). A block
// that another thread frees (the lights' shared steps, a setup the column engine
// shares) goes to the shared cache, where a thread looks when its own list has no
// block of the length: returned to malloc instead, such blocks grew the other
// thread's heap past what glibc trims (two threads of the column engine, 8 lights
// of 1e5 over 400 x 400 with walls: 4-62 faults in 380 renders, against 0-1; a
// loop, 2026-12-24). At most 64 blocks of up to 68 KiB, 4.25 MiB, a thread that
// allocates them, until it ends. Plain data, so that it can still be read after
// the thread's destructors ran (`closed`: blocks freed then go back to malloc). The
// closer is registered by the thread's first page block: one first made in a
// static destructor, after the main thread's thread_local destructors ran, is
// kept until the process ends.
struct ThreadPages {
    static constexpr std::size_t kMostKept = 64;
    struct Block {
        void* base;
        std::size_t length;
    };
    Block blocks[kMostKept];
    std::size_t count;
    bool closed;

    void* take(std::size_t length) {
        for (std::size_t i = count; i-- > 0;) {  // the most recently kept first
            if (blocks[i].length != length) continue;
            void* base = blocks[i].base;
            std::copy(blocks + i + 1, blocks + count, blocks + i);  // keeps the others in order
            --count;
            return base;
        }
        return nullptr;
    }
    void keep(void* base, std::size_t length);
};
constinit thread_local ThreadPages t_pages{};

// Frees the thread's kept page blocks as it ends (a thread_local's destructor,
// registered by its first page block), and closes its list.
struct ThreadPagesCloser {
    ~ThreadPagesCloser() {
        for (std::size_t i = 0; i < t_pages.count; ++i) {
            unpoison(t_pages.blocks[i].base, t_pages.blocks[i].length);
            std::free(t_pages.blocks[i].base);
        }
        t_pages.count = 0;
        t_pages.closed = true;
    }
};
thread_local ThreadPagesCloser t_pages_closer;

void ThreadPages::keep(void* base, std::size_t length) {
    if (closed) {
        unpoison(base, length);
        std::free(base);
        return;
    }
    if (count == kMostKept) {  // the least recently kept block makes room
        if (!cache().keep(blocks[0].base, blocks[0].length)) {
            unpoison(blocks[0].base, blocks[0].length);
            std::free(blocks[0].base);
        }
        std::copy(blocks + 1, blocks + count, blocks);
        --count;
    }
    blocks[count++] = {.base = base, .length = length};
}

// The length of the page block that holds `bytes`, its header included.
std::size_t page_block_length(std::size_t bytes) { return round_up(bytes + kPageHeader, kPage); }

void* allocate_page_block(std::size_t bytes, bool clear) {
    static_cast<void>(&t_pages_closer);  // constructed on first use: its destructor then runs at thread exit
    const std::size_t length = page_block_length(bytes);
    void* base = t_pages.take(length);
    if (!base) base = cache().take(length);
    char* p = nullptr;
    if (base) {
        unpoison(base, length);
        p = static_cast<char*>(base) + kPageHeader;
        if (clear) std::memset(p, 0, bytes);  // this owner's bytes only
    } else {
        base = clear ? std::calloc(1, length) : std::malloc(length);
        if (!base) throw std::bad_alloc();
        p = static_cast<char*>(base) + kPageHeader;
    }
    *static_cast<PageHeader*>(base) = {.thread = &t_pages};
    poison(base, kPageHeader);
    poison(p + bytes, length - kPageHeader - bytes);
    return p;
}

void free_page_block(void* p, std::size_t bytes) noexcept {
    void* base = static_cast<char*>(p) - kPageHeader;
    const std::size_t length = page_block_length(bytes);
    unpoison(base, kPageHeader);
    const bool mine = static_cast<const PageHeader*>(base)->thread == &t_pages;
    poison(base, length);  // kept: no one's until it is handed out again
    if (mine) {
        t_pages.keep(base, length);
    } else if (!cache().keep(base, length)) {
        unpoison(base, length);
        std::free(base);
    }
}

}  // namespace

namespace {

void* allocate(std::size_t bytes, bool clear) {
    if (bytes < kPageFrom) {
        const std::size_t n = std::max<std::size_t>(bytes, 1);
        void* p = clear ? std::calloc(1, n) : std::malloc(n);
        if (!p) throw std::bad_alloc();
        return p;
    }
    if (bytes < kHugeFrom) return allocate_page_block(bytes, clear);
    if (bytes > SIZE_MAX - 2 * kHuge) throw std::bad_alloc();
    // Map a huge page more than needed and trim both ends, so that the block
    // starts on a huge-page boundary and is whole huge pages.
    const std::size_t length = round_up(bytes, kHuge), mapped = length + kHuge;
    if (void* p = cache().take(length)) {
        if (clear) std::memset(p, 0, bytes);  // only what this owner may read; the rest is cleared when handed out
        return p;
    }
    void* raw = ::mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t start = round_up(base, kHuge), end = start + length, mapped_end = base + mapped;
    if (start > base) ::munmap(raw, start - base);
    if (mapped_end > end) ::munmap(reinterpret_cast<void*>(end), mapped_end - end);
    void* p = reinterpret_cast<void*>(start);
    ::madvise(p, length, MADV_HUGEPAGE);  // advice only: without THP the block is plain pages
    return p;
}

}  // namespace

void* allocate_zeroed(std::size_t bytes) { return allocate(bytes, true); }
std::size_t page_blocks_kept_by_this_thread() { return t_pages.count; }
void* allocate_uninitialized(std::size_t bytes) { return allocate(bytes, false); }

void free_zeroed(void* p, std::size_t bytes) noexcept {
    if (!p) return;
    if (bytes < kPageFrom) {
        std::free(p);
        return;
    }
    if (bytes < kHugeFrom) {
        free_page_block(p, bytes);
        return;
    }
    const std::size_t length = round_up(bytes, kHuge);
    if (!cache().keep(p, length)) ::munmap(p, length);
}

}  // namespace raycaster::detail
