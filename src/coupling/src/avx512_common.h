#pragma once
// What the coupling module's AVX-512F kernels (modal_kernels.cpp, horner_kernels.cpp) share:
// their target attribute, the sum of a register's lanes in one fixed order, and the mask of
// a last, partial block of eight modes.
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define VBI_X86_DISPATCH 1
#define VBI_AVX512 gnu::target("avx512f,avx2,fma")

namespace vbi::coupling::kernels {

// Through memory: GCC 12's _mm512_reduce_add_pd and _mm512_extractf64x4_pd warn
// (-Wuninitialized on their _mm256_undefined_pd) inside a target function.
[[VBI_AVX512]] inline double hsum512(__m512d x) {
  alignas(64) double t[8];
  _mm512_store_pd(t, x);
  return ((t[0] + t[4]) + (t[1] + t[5])) + ((t[2] + t[6]) + (t[3] + t[7]));
}

/// The lanes of the 8-mode block at m that hold one of the n modes.
[[VBI_AVX512]] inline __mmask8 lanes_below(int m, int n) {
  return m + 8 <= n ? static_cast<__mmask8>(0xFF) : static_cast<__mmask8>((1u << (n - m)) - 1u);
}

}  // namespace vbi::coupling::kernels
#endif
