// Bit rows and matrices, shared by the obstacle map and the sweep's masks: the
// runs of set bits of a row, and the 64 x 64 transpose (the obstacle map's solid
// cells by columns, the sweep's column runs merged into rows).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#ifdef __SSE2__
#include <emmintrin.h>
#endif

namespace raycaster::detail {

// Transposes a 64 x 64 bit matrix in place: bit c of word r swaps with bit r of
// word c. Six rounds, each swapping the off-diagonal blocks of 32, 16, ..., 1 bits
// across the diagonal: in round j, word k (bit j of k clear) trades its bits
// selected by ~m with the bits m of word k + j. With SSE2, two words a vector (the
// rounds of j >= 2 pair neighbouring words; round 1 gathers the even and odd ones).
inline void transpose64_scalar(std::uint64_t a[64]) {
    std::uint64_t m = 0x00000000FFFFFFFFull;
    for (int j = 32; j != 0; j >>= 1, m ^= (m << j)) {
        for (int k = 0; k < 64; k = ((k | j) + 1) & ~j) {
            const std::uint64_t t = ((a[k] >> j) ^ a[k | j]) & m;
            a[k | j] ^= t;
            a[k] ^= t << j;
        }
    }
}

#ifdef __SSE2__
namespace bits_detail {

// One round: t = ((lo >> j) ^ hi) & m; hi ^= t; lo ^= t << j.
inline void swap_blocks(__m128i& lo, __m128i& hi, int j, __m128i m) {
    const __m128i t = _mm_and_si128(_mm_xor_si128(_mm_srli_epi64(lo, j), hi), m);
    hi = _mm_xor_si128(hi, t);
    lo = _mm_xor_si128(lo, _mm_slli_epi64(t, j));
}

inline __m128i load(const std::uint64_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
inline void store(std::uint64_t* p, __m128i v) { _mm_storeu_si128(reinterpret_cast<__m128i*>(p), v); }

}  // namespace bits_detail
#endif

// The same with AVX-512F (bits.cpp), eight words a vector: where the CPU has it,
// transpose64 below takes this path (wide_transpose_available()). Only for CPUs
// that have it: elsewhere the instructions fault.
void transpose64_wide(std::uint64_t a[64]);
bool wide_transpose_available();

inline void transpose64_narrow(std::uint64_t a[64]) {
#ifdef __SSE2__
    using namespace bits_detail;
    std::uint64_t m = 0x00000000FFFFFFFFull;
    for (int j = 32; j >= 2; j >>= 1, m ^= (m << j)) {
        const __m128i mv = _mm_set1_epi64x(static_cast<long long>(m));
        for (int base = 0; base < 64; base += 2 * j) {
            for (int k = base; k < base + j; k += 2) {
                __m128i lo = load(a + k), hi = load(a + k + j);
                swap_blocks(lo, hi, j, mv);
                store(a + k, lo);
                store(a + k + j, hi);
            }
        }
    }
    const __m128i odd_bits = _mm_set1_epi64x(0x5555555555555555ll);
    for (int k = 0; k < 64; k += 4) {
        const __m128i x = load(a + k), y = load(a + k + 2);
        __m128i even = _mm_unpacklo_epi64(x, y), odd = _mm_unpackhi_epi64(x, y);  // a[k], a[k+2] / a[k+1], a[k+3]
        swap_blocks(even, odd, 1, odd_bits);
        store(a + k, _mm_unpacklo_epi64(even, odd));
        store(a + k + 2, _mm_unpackhi_epi64(even, odd));
    }
#else
    transpose64_scalar(a);
#endif
}

inline void transpose64(std::uint64_t a[64]) {
    if (wide_transpose_available()) {
        transpose64_wide(a);
    } else {
        transpose64_narrow(a);
    }
}

// Whether any bit within [lo, hi) of the bit row `words` is set (lo < hi), a word
// at a time.
inline bool any_set(const std::uint64_t* words, int lo, int hi) {
    const std::size_t first = static_cast<std::size_t>(lo) >> 6, last = static_cast<std::size_t>(hi - 1) >> 6;
    const std::uint64_t head = ~std::uint64_t{0} << (lo & 63);
    const std::uint64_t tail = ~std::uint64_t{0} >> (63 - ((hi - 1) & 63));
    if (first == last) return (words[first] & head & tail) != 0;
    if ((words[first] & head) != 0 || (words[last] & tail) != 0) return true;
    for (std::size_t w = first + 1; w < last; ++w) {
        if (words[w] != 0) return true;
    }
    return false;
}

// Calls fn(a, b) for each maximal run [a, b) of set bits within [lo, hi) of the
// bit row `words` (bit i is bit i & 63 of words[i >> 6]), left to right.
template <class Fn>
void for_each_set_run(const std::uint64_t* words, int lo, int hi, Fn&& fn) {
    int x = lo;
    while (x < hi) {
        // The next set bit at or after x.
        std::size_t w = static_cast<std::size_t>(x) >> 6;
        std::uint64_t bits = words[w] & (~std::uint64_t{0} << (x & 63));
        while (bits == 0) {
            if (static_cast<int>((++w) << 6) >= hi) return;
            bits = words[w];
        }
        const int start = static_cast<int>(w << 6) + __builtin_ctzll(bits);
        if (start >= hi) return;
        // The next clear bit after start.
        bits = ~words[w] & (~std::uint64_t{0} << (start & 63));
        while (bits == 0) {
            if (static_cast<int>((++w) << 6) >= hi) break;
            bits = ~words[w];
        }
        const int end = bits == 0 ? hi : std::min(hi, static_cast<int>(w << 6) + __builtin_ctzll(bits));
        fn(start, end);
        x = end;
    }
}

}  // namespace raycaster::detail
