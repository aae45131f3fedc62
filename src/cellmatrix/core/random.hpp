// Counter-based random numbers (Philox4x32-10, Salmon et al., SC'11).
//
// Every random number in cellmatrix is a pure function of (seed, stream id, counter), so a
// result never depends on the thread count, on which observers are on, or on how many numbers
// another component drew. Streams are keyed by the ids in stream_ids.hpp plus a
// per-use counter (usually the MCS), and a RandomStream then walks its own block counter.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

namespace cellmatrix {

// The Philox4x32 bijection with 10 rounds: counter (4×32 bit) × key (2×32 bit) → 4×32 bit.
std::array<std::uint32_t, 4> philox4x32(std::array<std::uint32_t, 4> counter,
                                        std::array<std::uint32_t, 2> key);

class RandomStream {
 public:
  // seed: the scenario seed; stream: a StreamId; substream: e.g. the MCS number.
  RandomStream(std::uint64_t seed, std::uint32_t stream, std::uint64_t substream);

  std::uint32_t next_u32() {
    if (used_ == 4) refill();
    return buffer_[used_++];
  }
  std::uint64_t next_u64() {
    const std::uint64_t high = next_u32();
    return (high << 32) | next_u32();
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in (0, 1]: safe to take the logarithm of.
  double uniform_open_zero() { return (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53; }
  // Uniform integer in [0, n), n > 0, without modulo bias (Lemire's multiply-shift method).
  std::uint32_t below(std::uint32_t n) {
    std::uint64_t product = static_cast<std::uint64_t>(next_u32()) * n;
    auto low = static_cast<std::uint32_t>(product);
    if (low < n) {
      const std::uint32_t threshold = static_cast<std::uint32_t>(-n) % n;
      while (low < threshold) {
        product = static_cast<std::uint64_t>(next_u32()) * n;
        low = static_cast<std::uint32_t>(product);
      }
    }
    return static_cast<std::uint32_t>(product >> 32);
  }
  // Number of failures before the first success of Bernoulli(p) trials, 0 < p ≤ 1.
  std::uint64_t geometric(double p);

 private:
  void refill();

  std::array<std::uint32_t, 2> key_;
  std::array<std::uint32_t, 4> counter_;
  std::array<std::uint32_t, 4> buffer_{};
  int used_ = 4;
};

}  // namespace cellmatrix
