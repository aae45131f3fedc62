// Counter-based random streams.
//
// Every random number in cellmatrix is a pure function of (seed, stream id, substream,
// position), so a result never depends on the thread count, on which observers are on, or on
// how many numbers another component drew. The 256-bit state of a stream is the output of
// the counter-based Philox4x32-10 bijection (Salmon et al., SC'11) keyed by the seed, applied
// to (stream id, substream); the stream itself is then walked by xoshiro256++ (Blackman &
// Vigna, 2021), which costs a few instructions per number where Philox costs ~30 — the
// Metropolis sampler draws several numbers per copy attempt. Stream ids live in
// stream_ids.hpp; the substream is usually the MCS.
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

  // xoshiro256++; the upper bits are the strongest, so 32-bit draws take those.
  std::uint64_t next_u64() {
    const std::uint64_t result = rotate_left(state_[0] + state_[3], 23) + state_[0];
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotate_left(state_[3], 45);
    return result;
  }
  std::uint32_t next_u32() { return static_cast<std::uint32_t>(next_u64() >> 32); }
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
  // Uniform integer in [0, n), n > 0, for 64-bit ranges.
  std::uint64_t below_u64(std::uint64_t n) {
    if (n <= 0xFFFFFFFFull) return below(static_cast<std::uint32_t>(n));
    return below_wide(n);
  }
  // Standard exponential variate (rate 1): the ziggurat method of Marsaglia & Tsang (J. Stat.
  // Softw. 5(8), 2000) with 256 layers; exact in distribution. The layer index and the
  // coordinate come from separate bits of one 64-bit draw (avoiding the index/value
  // correlation of the original single-word version).
  double exponential();
  // Number of failures before the first success of Bernoulli(p) trials, 0 < p ≤ 1.
  std::uint64_t geometric(double p) { return p >= 1.0 ? 0 : geometric_with_log(std::log1p(-p)); }
  // The same, given log_not_success = ln(1 − p) < 0 (callers cache it while p is fixed):
  // floor(E / −ln(1 − p)) with E exponential, since P(floor(E/λ) ≥ m) = e^(−mλ) = (1 − p)^m.
  std::uint64_t geometric_with_log(double log_not_success);

 private:
  static std::uint64_t rotate_left(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t below_wide(std::uint64_t n);
  double exponential_slow(std::uint32_t coordinate, unsigned layer);

  std::array<std::uint64_t, 4> state_{};
};

}  // namespace cellmatrix
