#include "cellmatrix/core/portable_exp.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/core/random.hpp"

namespace cellmatrix {
namespace {

// |a − exact| in units of the last place of the double nearest the exact value.
double ulp_error(double a, long double exact) {
  const double nearest = static_cast<double>(exact);
  const double ulp = std::nextafter(nearest, std::numeric_limits<double>::infinity()) - nearest;
  return static_cast<double>(std::fabs(static_cast<long double>(a) - exact) / ulp);
}

std::vector<double> uniform_points(double low, double high, int count, std::uint64_t seed) {
  RandomStream random(seed, 1, 0);
  std::vector<double> x(static_cast<std::size_t>(count));
  for (double& v : x) v = low + (high - low) * random.uniform();
  return x;
}

// Against x87 long double's expl (64-bit mantissa: its own error, ≈ 2⁻¹¹ ulp of a double, is
// far below the bound). The bound 1 ulp is that of the documented claim; over 2e6 points of
// the model's and the whole normal range the largest error measured was 0.96 ulp.
TEST(PortableExp, WithinOneUlpOverTheNormalRange) {
  double worst = 0.0;
  for (double x : uniform_points(-708.0, 709.7, 200000, 11)) {
    worst = std::max(worst, ulp_error(portable_exp(x), std::exp(static_cast<long double>(x))));
  }
  for (double x : uniform_points(-1.0, 1.0, 200000, 12)) {
    worst = std::max(worst, ulp_error(portable_exp(x), std::exp(static_cast<long double>(x))));
  }
  EXPECT_LT(worst, 1.0);
}

// Subnormal results are rounded twice (exp(r), then the scaling), so the error is bounded by
// one ulp of the subnormal spacing plus half of it.
TEST(PortableExp, SubnormalResultsWithinOneAndAHalfUlp) {
  for (double x : uniform_points(-745.0, -708.5, 20000, 13)) {
    const long double exact = std::exp(static_cast<long double>(x));
    const double spacing = std::numeric_limits<double>::denorm_min();
    EXPECT_LE(std::fabs(static_cast<long double>(portable_exp(x)) - exact), 1.5L * spacing) << x;
  }
}

// The FA model's exponents (Φ/N − φ_s, a few tens at most): the values agree with std::exp to
// a relative 2.3e-16 (≈ 1 ulp: both are within about half an ulp of the exact value).
TEST(PortableExp, AgreesWithStdExpOnModelExponents) {
  for (double x : uniform_points(-10.0, 40.0, 100000, 14)) {
    const double a = portable_exp(x);
    const double b = std::exp(x);
    EXPECT_LE(std::fabs(a - b), 2.3e-16 * b) << x;
  }
}

TEST(PortableExp, ExactAndSpecialValues) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(portable_exp(0.0), 1.0);
  EXPECT_EQ(portable_exp(-0.0), 1.0);
  EXPECT_EQ(portable_exp(std::log(2.0)), 2.0);
  EXPECT_EQ(portable_exp(-inf), 0.0);
  EXPECT_EQ(portable_exp(-800.0), 0.0);
  EXPECT_EQ(portable_exp(inf), inf);
  EXPECT_EQ(portable_exp(710.0), inf);
  EXPECT_TRUE(std::isnan(portable_exp(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isfinite(portable_exp(709.78)));
  EXPECT_GT(portable_exp(-745.0), 0.0);  // the smallest subnormal, not 0
}

// The same loop built for AVX2 (vectorized 4 wide), for the baseline (which GCC 12 may leave
// scalar) and with vectorization switched off gives the same bits: what lets a kernel call it
// in both builds.
__attribute__((optimize("no-tree-vectorize"))) void exp_unvectorized(std::vector<double>& x) {
  for (double& v : x) v = portable_exp(v);
}
void exp_baseline(std::vector<double>& x) {
  for (double& v : x) v = portable_exp(v);
}
#if CELLMATRIX_X86_AVX2
__attribute__((target("avx2"))) void exp_avx2(std::vector<double>& x) {
  for (double& v : x) v = portable_exp(v);
}
#endif

TEST(PortableExp, SameBitsScalarAndVectorized) {
  const std::vector<double> points = uniform_points(-760.0, 720.0, 4099, 15);
  std::vector<double> scalar = points, baseline = points;
  exp_unvectorized(scalar);
  exp_baseline(baseline);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(scalar[i]), std::bit_cast<std::uint64_t>(baseline[i]))
        << points[i];
  }
#if CELLMATRIX_X86_AVX2
  if (!cpu_has_avx2()) return;  // a CPU without AVX2 runs the baseline build only
  std::vector<double> avx2 = points;
  exp_avx2(avx2);
  for (std::size_t i = 0; i < points.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(scalar[i]), std::bit_cast<std::uint64_t>(avx2[i]))
        << points[i];
  }
#endif
}

}  // namespace
}  // namespace cellmatrix
