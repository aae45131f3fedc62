#include "cellmatrix/core/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cellmatrix {
namespace {

TEST(Philox, SameKeyAndCounterGiveSameNumbers) {
  RandomStream a(42, 1, 7), b(42, 1, 7);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u32(), b.next_u32());
}

TEST(Philox, StreamsSeedsAndSubstreamsDiffer) {
  RandomStream base(42, 1, 7), other_seed(43, 1, 7), other_stream(42, 2, 7), other_sub(42, 1, 8);
  int same_seed = 0, same_stream = 0, same_sub = 0;
  for (int i = 0; i < 64; ++i) {
    const auto x = base.next_u32();
    same_seed += x == other_seed.next_u32();
    same_stream += x == other_stream.next_u32();
    same_sub += x == other_sub.next_u32();
  }
  EXPECT_LT(same_seed, 2);
  EXPECT_LT(same_stream, 2);
  EXPECT_LT(same_sub, 2);
}

// Known-answer test: Philox4x32-10 of counter 0 and key 0 (Random123 reference vector
// 6627e8d5 e169c58d bc57ac4c 9b00dbd8).
TEST(Philox, MatchesReferenceVector) {
  const auto out = philox4x32({0, 0, 0, 0}, {0, 0});
  EXPECT_EQ(out[0], 0x6627e8d5u);
  EXPECT_EQ(out[1], 0xe169c58du);
  EXPECT_EQ(out[2], 0xbc57ac4cu);
  EXPECT_EQ(out[3], 0x9b00dbd8u);
}

// Uniform moments: with n = 2e5 draws the standard error of the mean is 0.29/sqrt(n) ≈ 6.5e-4;
// a 5-sigma bound keeps the false-positive rate below 1e-6.
TEST(RandomStream, UniformHasCorrectMeanAndVariance) {
  RandomStream r(1, 1, 0);
  const int n = 200000;
  double sum = 0, sum2 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_NEAR(sum / n, 0.5, 5 * 0.2887 / std::sqrt(n));
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12, 5e-3);
}

// below(n) is unbiased: chi-square over 7 bins with 7e4 draws; the 1e-6 quantile of
// chi²(6) is about 39.
TEST(RandomStream, BelowIsUniform) {
  RandomStream r(2, 1, 0);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) ++counts[r.below(7)];
  double chi2 = 0;
  for (int c : counts) chi2 += (c - n / 7.0) * (c - n / 7.0) / (n / 7.0);
  EXPECT_LT(chi2, 39.0);
}

// Geometric(p) has mean (1 − p)/p; with p = 0.1 and 1e5 draws the standard error is
// sqrt(1−p)/p/sqrt(n) ≈ 0.03; allow 5 sigma.
TEST(RandomStream, GeometricHasCorrectMean) {
  RandomStream r(3, 1, 0);
  const int n = 100000;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += static_cast<double>(r.geometric(0.1));
  EXPECT_NEAR(sum / n, 9.0, 5 * std::sqrt(0.9) / 0.1 / std::sqrt(n));
  EXPECT_EQ(r.geometric(1.0), 0u);
}

// Kolmogorov–Smirnov test of the ziggurat exponential against 1 − e^(−x): with n = 2e5 the
// critical D at α = 1e-6 is about sqrt(−ln(α/2)/(2n)) ≈ 0.0086.
TEST(RandomStream, ExponentialMatchesItsDistribution) {
  RandomStream r(4, 1, 0);
  const int n = 200000;
  std::vector<double> x(n);
  double sum = 0;
  for (double& v : x) {
    v = r.exponential();
    ASSERT_GE(v, 0.0);
    sum += v;
  }
  std::sort(x.begin(), x.end());
  double d = 0;
  for (int i = 0; i < n; ++i) {
    const double cdf = 1 - std::exp(-x[i]);
    d = std::max({d, std::abs(cdf - static_cast<double>(i) / n),
                  std::abs(cdf - static_cast<double>(i + 1) / n)});
  }
  EXPECT_LT(d, 0.0086);
  EXPECT_NEAR(sum / n, 1.0, 5 / std::sqrt(n));  // sd of the mean = 1/sqrt(n)
  EXPECT_GT(x.back(), 7.7);  // the tail beyond the last layer is reached (P ≈ 1 − e^(−91))
}

// Geometric tail: P(X ≥ m) = (1 − p)^m, checked at a few m with binomial 5-sigma bounds.
TEST(RandomStream, GeometricTailProbabilities) {
  RandomStream r(5, 1, 0);
  const int n = 200000;
  const double p = 0.07;
  std::vector<std::uint64_t> draws(n);
  for (auto& d : draws) d = r.geometric(p);
  for (int m : {1, 5, 20, 60}) {
    const double expected = std::pow(1 - p, m);
    double count = 0;
    for (auto d : draws) count += d >= static_cast<std::uint64_t>(m);
    EXPECT_NEAR(count / n, expected, 5 * std::sqrt(expected * (1 - expected) / n)) << "m " << m;
  }
}

}  // namespace
}  // namespace cellmatrix
