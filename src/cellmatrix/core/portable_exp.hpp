#pragma once

// exp(x) from IEEE additions, multiplications and bit operations only: no libm call, no
// branch, no fused multiply-add. The same bits wherever it runs, one element at a time or in
// vector registers of any width, so a loop calling it can vectorize without changing its
// results (GCC 12 does so in the AVX2 builds of core/cpu_features.hpp and leaves the x86-64
// baseline's scalar); std::exp is a call the compiler cannot vectorize. Accuracy: within 1 ulp
// of the exact value for normal results and 1.5 subnormal spacings below them (tests:
// PortableExp.*, against long double), like glibc's exp, but a value can differ from
// std::exp's in the last bit.

#include <bit>
#include <cstdint>

#include "cellmatrix/core/branch_free.hpp"

namespace cellmatrix {

inline double portable_exp(double x) {
  // Clamped to [−746, 710], beyond which exp(x) rounds to 0 or overflows anyway: the scaling
  // below then gives 0 and ∞ by itself, and NaN passes both tests and propagates. The clamps
  // select with bit masks: written as ?:, GCC threads the loop into branches per case, which
  // it can no longer vectorize.
  const double z = select_if(x > 710.0, 710.0, select_if(x < -746.0, -746.0, x));

  // z = k·ln 2 + r, |r| ≤ ln 2 / 2 (Cody–Waite: k·ln2_hi is exact, its 32 low bits are 0).
  // Adding 1.5·2⁵² rounds z/ln 2 to the nearest integer k, left in the low bits.
  constexpr double kLog2e = 1.4426950408889634;
  constexpr double kRoundingShift = 6755399441055744.0;  // 1.5 · 2⁵²
  constexpr double kLn2Hi = 6.93147180369123816490e-01;
  constexpr double kLn2Lo = 1.90821492927058770002e-10;
  const double shifted = z * kLog2e + kRoundingShift;
  const double k = shifted - kRoundingShift;
  const double r = (z - k * kLn2Hi) - k * kLn2Lo;

  // exp(r) by its Taylor series to r¹³ (the remainder r¹⁴/14! < 5e-18 at |r| = ln 2 / 2),
  // as 1 + (r + r·(r/2 + r²/6 + …)) so that the last addition rounds once.
  double p = 1.0 / 6227020800.0;  // 1/13!
  p = p * r + 1.0 / 479001600.0;
  p = p * r + 1.0 / 39916800.0;
  p = p * r + 1.0 / 3628800.0;
  p = p * r + 1.0 / 362880.0;
  p = p * r + 1.0 / 40320.0;
  p = p * r + 1.0 / 5040.0;
  p = p * r + 1.0 / 720.0;
  p = p * r + 1.0 / 120.0;
  p = p * r + 1.0 / 24.0;
  p = p * r + 1.0 / 6.0;
  p = p * r + 0.5;
  const double exp_r = 1.0 + (r + r * (p * r));

  // 2^k = 2^k₁ · 2^k₂ with k₁ = ⌊k/2⌋ (k ∈ [−1076, 1024]): both factors are normal numbers,
  // and a result below the normal range is rounded by the last multiplication. Unsigned
  // (modular) arithmetic throughout; the offset 1100 makes the halving a logical shift, which
  // SSE2 and AVX2 have for 64-bit lanes.
  const std::uint64_t k_bits =
      std::bit_cast<std::uint64_t>(shifted) - std::bit_cast<std::uint64_t>(kRoundingShift);
  const std::uint64_t k1 = ((k_bits + 1100) >> 1) - 550;
  const std::uint64_t k2 = k_bits - k1;
  const double scale1 = std::bit_cast<double>((k1 + 1023) << 52);
  const double scale2 = std::bit_cast<double>((k2 + 1023) << 52);
  return (exp_r * scale1) * scale2;
}

}  // namespace cellmatrix
