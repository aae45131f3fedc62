#include "cellmatrix/core/random.hpp"

#include <limits>

namespace cellmatrix {
namespace {

constexpr std::uint32_t kMultiplier0 = 0xD2511F53u;
constexpr std::uint32_t kMultiplier1 = 0xCD9E8D57u;
constexpr std::uint32_t kWeyl0 = 0x9E3779B9u;  // golden ratio
constexpr std::uint32_t kWeyl1 = 0xBB67AE85u;  // sqrt(3) - 1

void mul_hi_lo(std::uint32_t a, std::uint32_t b, std::uint32_t& high, std::uint32_t& low) {
  const std::uint64_t product = static_cast<std::uint64_t>(a) * b;
  high = static_cast<std::uint32_t>(product >> 32);
  low = static_cast<std::uint32_t>(product);
}

}  // namespace

std::array<std::uint32_t, 4> philox4x32(std::array<std::uint32_t, 4> counter,
                                        std::array<std::uint32_t, 2> key) {
  for (int round = 0; round < 10; ++round) {
    std::uint32_t high0, low0, high1, low1;
    mul_hi_lo(kMultiplier0, counter[0], high0, low0);
    mul_hi_lo(kMultiplier1, counter[2], high1, low1);
    counter = {high1 ^ counter[1] ^ key[0], low1, high0 ^ counter[3] ^ key[1], low0};
    key[0] += kWeyl0;
    key[1] += kWeyl1;
  }
  return counter;
}

RandomStream::RandomStream(std::uint64_t seed, std::uint32_t stream, std::uint64_t substream) {
  const std::array<std::uint32_t, 2> key{static_cast<std::uint32_t>(seed),
                                         static_cast<std::uint32_t>(seed >> 32)};
  for (std::uint32_t block = 0; block < 2; ++block) {
    const auto words = philox4x32({block, stream, static_cast<std::uint32_t>(substream),
                                   static_cast<std::uint32_t>(substream >> 32)},
                                  key);
    state_[2 * block] = (static_cast<std::uint64_t>(words[0]) << 32) | words[1];
    state_[2 * block + 1] = (static_cast<std::uint64_t>(words[2]) << 32) | words[3];
  }
  if ((state_[0] | state_[1] | state_[2] | state_[3]) == 0) state_[0] = 1;  // never all-zero
}

namespace {

// Ziggurat tables for the exponential distribution, 256 layers (Marsaglia & Tsang 2000):
// layer i covers x < x_i; a draw j (32 bit) lands inside the layer's rectangle under the
// density iff j < k_i, and then x = j·w_i.
struct ExponentialZiggurat {
  static constexpr double kTailStart = 7.69711747013104972;
  static constexpr double kLayerArea = 3.949659822581572e-3;
  std::array<std::uint32_t, 256> k{};
  std::array<double, 256> w{};
  std::array<double, 256> f{};

  ExponentialZiggurat() {
    constexpr double m = 4294967296.0;  // 2³²
    double d = kTailStart, t = kTailStart;
    const double q = kLayerArea / std::exp(-d);
    k[0] = static_cast<std::uint32_t>((d / q) * m);
    k[1] = 0;
    w[0] = q / m;
    w[255] = d / m;
    f[0] = 1.0;
    f[255] = std::exp(-d);
    for (int i = 254; i >= 1; --i) {
      d = -std::log(kLayerArea / d + std::exp(-d));
      k[i + 1] = static_cast<std::uint32_t>((d / t) * m);
      t = d;
      f[i] = std::exp(-d);
      w[i] = d / m;
    }
  }
};

const ExponentialZiggurat& ziggurat() {
  static const ExponentialZiggurat tables;
  return tables;
}

}  // namespace

double RandomStream::exponential() {
  const ExponentialZiggurat& z = ziggurat();
  const std::uint64_t bits = next_u64();
  const auto layer = static_cast<unsigned>(bits & 0xFF);
  const auto coordinate = static_cast<std::uint32_t>(bits >> 32);
  if (coordinate < z.k[layer]) return coordinate * z.w[layer];  // ~98.9 % of draws
  return exponential_slow(coordinate, layer);
}

double RandomStream::exponential_slow(std::uint32_t coordinate, unsigned layer) {
  const ExponentialZiggurat& z = ziggurat();
  for (;;) {
    if (layer == 0) return ExponentialZiggurat::kTailStart - std::log(uniform_open_zero());
    const double x = coordinate * z.w[layer];
    if (z.f[layer] + uniform() * (z.f[layer - 1] - z.f[layer]) < std::exp(-x)) return x;
    const std::uint64_t bits = next_u64();
    layer = static_cast<unsigned>(bits & 0xFF);
    coordinate = static_cast<std::uint32_t>(bits >> 32);
    if (coordinate < z.k[layer]) return coordinate * z.w[layer];
  }
}

std::uint64_t RandomStream::geometric_with_log(double log_not_success) {
  constexpr auto kCap = std::numeric_limits<std::uint64_t>::max() / 2;
  const double draws = std::floor(exponential() / -log_not_success);
  if (!(draws < static_cast<double>(kCap))) return kCap;  // also catches p → 0 (NaN/inf)
  return static_cast<std::uint64_t>(draws);
}

std::uint64_t RandomStream::below_wide(std::uint64_t n) {
  // Rejection from the largest multiple of n below 2⁶⁴.
  const std::uint64_t limit =
      std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % n;
  std::uint64_t x;
  do {
    x = next_u64();
  } while (x >= limit);
  return x % n;
}

}  // namespace cellmatrix
