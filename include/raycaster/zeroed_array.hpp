// ZeroedArray: an owning array of trivially copyable values that starts as all
// zero bytes, for images, accumulators and obstacle masks.
//
// Why not std::vector: value-initialising a vector of 3-byte Colors is a loop of
// stores over every pixel, and at 8192 x 8192 that loop and the page faults it
// takes were a third of the whole process (issue 13). A large ZeroedArray comes
// straight from the kernel's zero pages (mmap), so a page costs something only
// when it is first written: a render pays for the pixels its lights reach, and the
// rest of the image stays black without anyone writing it. Blocks of 64 KiB
// and more are whole transparent huge pages (madvise): on this project's VM a
// first write to a 4 KiB page costs 11 us and to a 2 MiB one 180 us, so a
// buffer written whole (a decoded scene, the encoder's rows) takes one fault per
// 2 MiB instead of 512. The price is residency: a touched huge page is 2 MiB
// resident, however little of it is used (the benchmark's peaks stay within
// their targets, docs/benchmark.md). Blocks under 64 KiB come from calloc, from
// 4 KiB up in lengths of whole 4 KiB pages ("page blocks"). Freed, huge blocks of
// up to 8 MiB are kept for any thread (32 MiB in all), and page blocks by the
// thread that allocated them, for its own next ones (64 a thread, until it ends),
// or for any thread when another freed them (zeroed_array.cpp: glibc would give a
// worker's freed pages back to the kernel, and the next render would fault them
// in again). A reused block is cleared with a memset over its new owner's bytes,
// so there the cost is per byte, not per page touched.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <new>
#include <span>
#include <type_traits>
#include <utility>

namespace raycaster::detail {

// `bytes` zero bytes (never null; throws std::bad_alloc), aligned as malloc's
// are, and their release (p from allocate_zeroed(bytes), or null).
void* allocate_zeroed(std::size_t bytes);
void free_zeroed(void* p, std::size_t bytes) noexcept;
// The same blocks for callers that write before they read (the PNG encoder's
// buffers): a reused block is not cleared. Freed with free_zeroed.
void* allocate_uninitialized(std::size_t bytes);
// For tests: how many freed page blocks (4 KiB to 64 KiB) the calling thread keeps
// for its own next allocations.
std::size_t page_blocks_kept_by_this_thread();

// T must be trivially copyable, and all-zero bytes must be the value a cell starts
// with (black for Color, nothing accumulated for the kernels' cells).
template <class T>
class ZeroedArray {
    static_assert(std::is_trivially_copyable_v<T>);

public:
    ZeroedArray() = default;
    explicit ZeroedArray(std::size_t size)
        : data_(size == 0 ? nullptr : static_cast<T*>(allocate_zeroed(bytes_for(size)))), size_(size) {}
    ZeroedArray(const ZeroedArray& other) : ZeroedArray(other.size_) {
        if (size_ != 0) std::memcpy(data_, other.data_, size_ * sizeof(T));
    }
    ZeroedArray(ZeroedArray&& other) noexcept
        : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}
    ZeroedArray& operator=(ZeroedArray other) noexcept {
        std::swap(data_, other.data_);
        std::swap(size_, other.size_);
        return *this;
    }
    ~ZeroedArray() { free_zeroed(data_, size_ * sizeof(T)); }

    std::size_t size() const { return size_; }
    bool empty() const { return size_ == 0; }
    T* data() { return data_; }
    const T* data() const { return data_; }
    T& operator[](std::size_t i) { return data_[i]; }
    const T& operator[](std::size_t i) const { return data_[i]; }
    std::span<T> span() { return {data_, size_}; }
    std::span<const T> span() const { return {data_, size_}; }

private:
    static std::size_t bytes_for(std::size_t size) {
        if (size > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
        return size * sizeof(T);
    }

    T* data_ = nullptr;
    std::size_t size_ = 0;
};

}  // namespace raycaster::detail
