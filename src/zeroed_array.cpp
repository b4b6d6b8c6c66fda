#include "raycaster/zeroed_array.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <new>

namespace raycaster::detail {
namespace {

constexpr std::size_t kMapFrom = std::size_t{1} << 20;   // smaller blocks: calloc
constexpr std::size_t kHugeFrom = std::size_t{4} << 20;  // larger blocks: huge pages where allowed
constexpr std::size_t kHuge = std::size_t{2} << 20;      // x86-64's transparent huge page
constexpr std::size_t kPage = 4096;

constexpr std::size_t round_up(std::size_t n, std::size_t to) { return (n + to - 1) / to * to; }

}  // namespace

void* allocate_zeroed(std::size_t bytes) {
    if (bytes < kMapFrom) {
        void* p = std::calloc(1, std::max<std::size_t>(bytes, 1));
        if (!p) throw std::bad_alloc();
        return p;
    }
    if (bytes > SIZE_MAX - 2 * kHuge) throw std::bad_alloc();
    const std::size_t length = round_up(bytes, kPage);
    if (length < kHugeFrom) {
        void* p = ::mmap(nullptr, length, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) throw std::bad_alloc();
        return p;
    }
    // Map a huge page more than needed and trim both ends, so that the block
    // starts on a huge-page boundary and every 2 MiB of it can be one page.
    const std::size_t mapped = length + kHuge;
    void* raw = ::mmap(nullptr, mapped, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (raw == MAP_FAILED) throw std::bad_alloc();
    const auto base = reinterpret_cast<std::uintptr_t>(raw);
    const std::uintptr_t start = round_up(base, kHuge);
    if (start > base) ::munmap(raw, start - base);
    const std::uintptr_t end = start + length, mapped_end = base + mapped;
    if (mapped_end > end) ::munmap(reinterpret_cast<void*>(end), mapped_end - end);
    void* p = reinterpret_cast<void*>(start);
    ::madvise(p, length, MADV_HUGEPAGE);  // advice only: without THP the block is plain pages
    return p;
}

void free_zeroed(void* p, std::size_t bytes) noexcept {
    if (!p) return;
    if (bytes < kMapFrom) {
        std::free(p);
        return;
    }
    ::munmap(p, round_up(bytes, kPage));
}

}  // namespace raycaster::detail
