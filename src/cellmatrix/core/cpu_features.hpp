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

#include <stdexcept>
#include <string>

namespace cellmatrix {

// Whether this CPU runs the AVX2 builds (false where they are not built).
inline bool cpu_has_avx2() {
#if CELLMATRIX_X86_AVX2
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

// Which build of a twice-built kernel runs: automatic is AVX2 where the CPU has it; tests ask
// for one build or the other.
enum class KernelChoice { automatic, baseline, avx2 };

// Whether `choice` runs the AVX2 build. Asking for AVX2 where it is not available throws
// std::logic_error naming `what` (the kernels' owner).
inline bool use_avx2_kernels(KernelChoice choice, const char* what) {
  if (choice == KernelChoice::avx2 && !cpu_has_avx2()) {
    throw std::logic_error(std::string(what) +
                           ": AVX2 kernels asked for on a CPU or build without them");
  }
  return choice == KernelChoice::avx2 || (choice == KernelChoice::automatic && cpu_has_avx2());
}

}  // namespace cellmatrix
