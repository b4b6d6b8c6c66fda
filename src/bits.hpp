// Bit rows and matrices, shared by the obstacle map and the sweep's masks: the
// runs of set bits of a row, and the 64 x 64 transpose (the obstacle map's solid
// cells by columns, the sweep's column runs merged into rows).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

namespace raycaster::detail {

// Transposes a 64 x 64 bit matrix in place: bit c of word r swaps with bit r of
// word c (blocks of 32, 16, ..., 1 swapped across the diagonal in turn).
inline void transpose64(std::uint64_t a[64]) {
    std::uint64_t m = 0x00000000FFFFFFFFull;
    for (int j = 32; j != 0; j >>= 1, m ^= (m << j)) {
        for (int k = 0; k < 64; k = ((k | j) + 1) & ~j) {
            const std::uint64_t t = ((a[k] >> j) ^ a[k | j]) & m;
            a[k | j] ^= t;
            a[k] ^= t << j;
        }
    }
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
