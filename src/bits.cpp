// The 64 x 64 bit transpose with AVX-512F (bits.hpp), where the CPU has it.
#include "bits.hpp"

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace raycaster::detail {

#if defined(__x86_64__)
namespace {

// Bitwise "mask ? from : keep" (vpternlog's table for A ? B : C).
__attribute__((target("avx512f"))) inline __m512i select(__m512i mask, __m512i from, __m512i keep) {
    return _mm512_ternarylogic_epi64(mask, from, keep, 0xCA);
}

// Each lane shifted by j. (Here and for the lane permutations below, the
// zero-masking forms with every lane kept: GCC 12 warns, wrongly, that the plain
// ones read an uninitialised vector.)
template <unsigned j>
__attribute__((target("avx512f"))) inline __m512i shift_left(__m512i v) {
    return _mm512_maskz_slli_epi64(0xFF, v, j);
}
template <unsigned j>
__attribute__((target("avx512f"))) inline __m512i shift_right(__m512i v) {
    return _mm512_maskz_srli_epi64(0xFF, v, j);
}

// A round of transpose64's swaps (bits.hpp) between words k and k + j of the
// matrix, for the k with bit j clear: word k takes the bits m << j of
// word (k + j) << j, word k + j the bits m of word k >> j. Here the words k are
// in `lo`, the words k + j in `hi`, lane for lane.
// (j is a template argument: the shifts then take it as an immediate.)
template <unsigned j>
__attribute__((target("avx512f"))) inline void swap_across(__m512i& lo, __m512i& hi, std::uint64_t m) {
    const __m512i new_lo = select(_mm512_set1_epi64(static_cast<long long>(m << j)), shift_left<j>(hi), lo);
    hi = select(_mm512_set1_epi64(static_cast<long long>(m)), shift_right<j>(lo), hi);
    lo = new_lo;
}

// The same round for j = 4, 2 or 1, where both words of a pair lie in one
// vector: `partner` holds each lane's partner (lane i ^ j), `upper` the lanes
// with bit j set (the words k + j).
template <unsigned j>
__attribute__((target("avx512f"))) inline __m512i swap_within(__m512i v, __m512i partner, std::uint64_t m,
                                                              __mmask8 upper) {
    const __m512i from = _mm512_mask_blend_epi64(upper, shift_left<j>(partner), shift_right<j>(partner));
    const __m512i mask = _mm512_mask_blend_epi64(upper, _mm512_set1_epi64(static_cast<long long>(m << j)),
                                                 _mm512_set1_epi64(static_cast<long long>(m)));
    return select(mask, from, v);
}

}  // namespace

// Words 8i .. 8i + 7 in vector i: the rounds of 32, 16 and 8 words pair whole
// vectors; those of 4, 2 and 1 pair lanes of one vector, whose partners a lane
// permutation brings alongside.
__attribute__((target("avx512f"))) void transpose64_wide(std::uint64_t a[64]) {
    __m512i v[8];
    for (int i = 0; i < 8; ++i) v[i] = _mm512_loadu_si512(a + 8 * i);
    constexpr std::uint64_t m32 = 0x00000000FFFFFFFFull, m16 = 0x0000FFFF0000FFFFull, m8 = 0x00FF00FF00FF00FFull;
    for (int i = 0; i < 4; ++i) swap_across<32>(v[i], v[i + 4], m32);
    for (const int i : {0, 1, 4, 5}) swap_across<16>(v[i], v[i + 2], m16);
    for (const int i : {0, 2, 4, 6}) swap_across<8>(v[i], v[i + 1], m8);
    for (int i = 0; i < 8; ++i) {
        // Lanes 0-3 with 4-7, then within each half 0-1 with 2-3, then neighbours.
        v[i] = swap_within<4>(v[i], _mm512_maskz_shuffle_i64x2(0xFF, v[i], v[i], 0x4E), 0x0F0F0F0F0F0F0F0Full, 0xF0);
        v[i] = swap_within<2>(v[i], _mm512_maskz_permutex_epi64(0xFF, v[i], 0x4E), 0x3333333333333333ull, 0xCC);
        v[i] = swap_within<1>(v[i], _mm512_maskz_permutex_epi64(0xFF, v[i], 0xB1), 0x5555555555555555ull, 0xAA);
    }
    for (int i = 0; i < 8; ++i) _mm512_storeu_si512(a + 8 * i, v[i]);
}

bool wide_transpose_available() {
    static const bool yes = __builtin_cpu_supports("avx512f");
    return yes;
}

#else

void transpose64_wide(std::uint64_t a[64]) { transpose64_narrow(a); }
bool wide_transpose_available() { return false; }

#endif

}  // namespace raycaster::detail
