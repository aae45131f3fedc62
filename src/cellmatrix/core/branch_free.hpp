#pragma once

// Selections without a branch, for hot loops whose conditions are unpredictable (whether a
// neighbour belongs to a cell): GCC turns x·(bool) into a branch, which mispredicts about half
// the time there (the adhesion ΔH); and for loops that should vectorize, where GCC threads
// `c ? a : b` into branches per case (portable_exp, the focal-adhesion sub-step).

#include <bit>
#include <cstdint>

namespace cellmatrix {

// value if keep, else +0.0. Added to a sum that started at +0.0, a masked term leaves the sum
// exactly as skipping it would (x + (+0.0) = x for every x but −0.0, which such a sum never
// is), so a masked loop gives the bits of the branching one.
inline double masked_unless(double value, bool keep) {
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(keep);
  return std::bit_cast<double>(std::bit_cast<std::uint64_t>(value) & mask);
}

// if_true where condition, else if_false, by bit operations: the same value as the ?: form.
inline double select_if(bool condition, double if_true, double if_false) {
  const std::uint64_t mask = std::uint64_t{0} - static_cast<std::uint64_t>(condition);
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(if_true) & mask) |
                               (std::bit_cast<std::uint64_t>(if_false) & ~mask));
}

}  // namespace cellmatrix
