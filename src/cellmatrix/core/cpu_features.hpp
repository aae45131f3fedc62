#pragma once

// Kernels built twice, for the baseline x86-64 and for AVX2, and chosen at run time. Only the
// vector width differs: AVX2 without FMA (GCC's target("avx2") does not enable it, and ISO
// C++ mode keeps -ffp-contract=off) does the same operations on more elements at once, so both
// builds give the same bits.

// The AVX2 build of a kernel needs GCC or Clang on x86-64.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define CELLMATRIX_X86_AVX2 1
#else
#define CELLMATRIX_X86_AVX2 0
#endif

namespace cellmatrix {

// Whether this CPU runs the AVX2 builds (false where they are not built).
inline bool cpu_has_avx2() {
#if CELLMATRIX_X86_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

}  // namespace cellmatrix
