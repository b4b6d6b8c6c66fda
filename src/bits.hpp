// Bit matrices: the 64 x 64 transpose that the obstacle map (its solid cells by
// columns) and the sweep (its column runs merged into rows) share.
#pragma once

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

}  // namespace raycaster::detail
