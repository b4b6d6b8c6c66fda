#include "raycaster/zeroed_array.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <new>
#include <vector>

namespace raycaster::detail {
namespace {

// Measured on this project's VM (AMD EPYC, 2026-12-17; a 4 MiB block touched once
// per 4 KiB): a first write to a 4 KiB page costs 11 us, a whole huge page 180 us,
// so a huge page is cheaper as soon as 16 of its 512 small pages would be
// touched. Blocks from kHugeFrom up are therefore whole huge pages; below, calloc.
constexpr std::size_t kHugeFrom = std::size_t{64} << 10;
constexpr std::size_t kHuge = std::size_t{2} << 20;  // x86-64's transparent huge page

constexpr std::size_t round_up(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

// Freed blocks kept for the next allocation of the same length, so that a process
// that renders again and again (the timing harness, a game baking many maps)
// reuses pages it has already faulted in: clearing a warm block costs a memset
// (about 60 us per 2 MiB here), a fresh one a fault per huge page (180 us).
// Bounded, and small, because kept blocks stay resident: with 32 MiB blocks kept, a
// 4096 x 4096 render on the column engine peaked 50 MB higher (its two 25 MB
// buffers stayed mapped while the caller copied the image).
class BlockCache {
public:
    static constexpr std::size_t kLargestKept = std::size_t{8} << 20;
    static constexpr std::size_t kMostKept = std::size_t{32} << 20;

    // Room for every block the cache may hold, so that keep() never allocates.
    BlockCache() { blocks_.reserve(kMostKept / kHuge); }

    // A cached block of exactly `length` bytes, the most recently kept one (its
    // pages are the likeliest still in cache), or null.
    void* take(std::size_t length) {
        const std::lock_guard lock(mutex_);
        for (std::size_t i = blocks_.size(); i-- > 0;) {
            if (blocks_[i].length != length) continue;
            void* p = blocks_[i].p;
            blocks_.erase(blocks_.begin() + static_cast<std::ptrdiff_t>(i));  // keeps the others in order
            kept_ -= length;
            return p;
        }
        return nullptr;
    }
    // True when the cache took the block.
    bool keep(void* p, std::size_t length) {
        if (length > kLargestKept) return false;
        const std::lock_guard lock(mutex_);
        if (kept_ + length > kMostKept) return false;
        blocks_.push_back({.p = p, .length = length});
        kept_ += length;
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
};

// Never destroyed: blocks freed by static destructors after main may still come back.
BlockCache& cache() {
    static BlockCache* c = new BlockCache;
    return *c;
}

}  // namespace

namespace {

void* allocate(std::size_t bytes, bool clear) {
    if (bytes < kHugeFrom) {
        const std::size_t n = std::max<std::size_t>(bytes, 1);
        void* p = clear ? std::calloc(1, n) : std::malloc(n);
        if (!p) throw std::bad_alloc();
        return p;
    }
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
void* allocate_uninitialized(std::size_t bytes) { return allocate(bytes, false); }

void free_zeroed(void* p, std::size_t bytes) noexcept {
    if (!p) return;
    if (bytes < kHugeFrom) {
        std::free(p);
        return;
    }
    const std::size_t length = round_up(bytes, kHuge);
    if (!cache().keep(p, length)) ::munmap(p, length);
}

}  // namespace raycaster::detail
