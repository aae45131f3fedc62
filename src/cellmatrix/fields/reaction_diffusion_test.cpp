// The reaction–diffusion field on its own: a lattice, a field and hand-written sources and
// rates, no cells (what the cells write is tested in coupling/cell_sources_test.cpp).
#include "cellmatrix/fields/reaction_diffusion.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/core/cpu_features.hpp"

namespace cellmatrix {
namespace {

// Thesis table 6.1.
constexpr double kD = 1.5e-12;     // m²/s
constexpr double kH = 2e-6;        // m
constexpr double kAlpha = 5e-4;    // per s
constexpr double kEpsilon = 5e-3;  // 1/s

ReactionDiffusionParams params(WallBoundary walls) {
  ReactionDiffusionParams p;
  p.diffusion = kD;
  p.spacing = kH;
  p.max_rate = kEpsilon;
  p.walls = walls;
  return p;
}

// A source column at x = 0 (no removal there) feeding a strip with removal rate ε elsewhere:
// the steady state is c(x) = c(1)·μ^(x−1) with μ + 1/μ = 2 + εh²/D, exact for the 5-point
// scheme. With no-flux walls the steady state is reached to e^(−εt) ≈ 1e-13 at t = 6000 s,
// so 1e-9 relative is the discrete profile's tolerance; production balances removal likewise.
TEST(ReactionDiffusion, SteadyStateOfHandWrittenSourcesIsTheDiscreteExponential) {
  const int w = 120, h = 3;
  const Lattice lattice(w, h, Boundary::kWall, Boundary::kWall, 1);
  SiteField<double> field(LatticeGeometry(lattice), 0.0);
  ReactionDiffusion rd(params(WallBoundary::kNoFlux), lattice, field);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(lattice.index(x, y));
      rd.source()[i] = x == 0 ? kAlpha : 0.0;
      rd.rate()[i] = x == 0 ? 0.0 : kEpsilon;
    }
  }
  rd.rates_changed();
  rd.advance(0.2, 30000);
  const double q = kEpsilon * kH * kH / kD;
  const double mu = (2.0 + q - std::sqrt((2.0 + q) * (2.0 + q) - 4.0)) / 2.0;
  const double c1 = field.at(1, 1);
  ASSERT_GT(c1, 0.0);
  for (int x = 1; x < 27; ++x) {
    for (int y = 0; y < h; ++y) EXPECT_NEAR(field.at(x, y), c1 * std::pow(mu, x - 1), 1e-9 * c1);
  }
  double removal = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 1; x < w; ++x) removal += kEpsilon * field.at(x, y);
  EXPECT_NEAR(removal / (kAlpha * h), 1.0, 1e-9);
  EXPECT_EQ(rd.ledger().lost, 0.0);
}

// Without sources, rates or walls (a torus) the mass stays to round-off and spreads out.
TEST(ReactionDiffusion, PeriodicFieldWithoutReactionsConservesMass) {
  const Lattice lattice(24, 18, Boundary::kPeriodic, Boundary::kPeriodic, 2);
  SiteField<double> field(LatticeGeometry(lattice), 0.0);
  for (int y = 0; y < 18; ++y)
    for (int x = 0; x < 24; ++x) field.at(x, y) = (x == 0 || y == 17) ? 1.0 + 0.1 * x : 0.0;
  ReactionDiffusion rd(params(WallBoundary::kSink), lattice, field);
  const double initial = rd.total();
  rd.advance(0.2, 2000);
  EXPECT_NEAR(rd.total(), initial, 1e-13 * initial);
  EXPECT_EQ(rd.ledger().secreted, 0.0);
  const std::vector<double> c = field.snapshot();
  const double mean = initial / static_cast<double>(c.size());
  for (const double v : c) EXPECT_NEAR(v, mean, 1e-3 * mean);
}

// rates_changed() refuses what the stability bound or the ledger cannot take.
TEST(ReactionDiffusion, RefusesRatesOutsideTheBoundAndSourcesThatAreNotFinite) {
  const Lattice lattice(6, 5, Boundary::kWall, Boundary::kWall, 1);
  SiteField<double> field(LatticeGeometry(lattice), 0.0);
  ReactionDiffusion rd(params(WallBoundary::kSink), lattice, field);
  const auto centre = static_cast<std::size_t>(lattice.index(3, 2));
  rd.rate()[centre] = 2 * kEpsilon;
  EXPECT_THROW(rd.rates_changed(), std::invalid_argument);
  rd.rate()[centre] = -1e-9;
  EXPECT_THROW(rd.rates_changed(), std::invalid_argument);
  rd.rate()[centre] = kEpsilon;
  rd.source()[centre] = std::nan("");
  EXPECT_THROW(rd.rates_changed(), std::invalid_argument);
  rd.source()[centre] = 1.0;
  rd.rates_changed();
  rd.advance(0.1, 1);
  EXPECT_DOUBLE_EQ(rd.ledger().secreted, 0.1);
  ReactionDiffusionParams bad = params(WallBoundary::kSink);
  bad.max_rate = -1.0;
  EXPECT_THROW(ReactionDiffusion(bad, lattice, field), std::invalid_argument);
}

// The AVX2 build of the forward-Euler loop (core/cpu_features.hpp) must give the baseline's
// bits: concentrations, halo and ledger, on a lattice whose width is not a multiple of the
// vector width, with sources and rates that vary from site to site, for every wall kind.
TEST(ReactionDiffusion, Avx2StepsAreBitIdenticalToBaseline) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU has no AVX2 (the baseline is the only build)";
  const int w = 37, h = 23;
  for (const auto& [boundary, walls] : {std::pair{Boundary::kWall, WallBoundary::kSink},
                                        std::pair{Boundary::kWall, WallBoundary::kNoFlux},
                                        std::pair{Boundary::kPeriodic, WallBoundary::kSink}}) {
    const Lattice lattice(w, h, boundary, Boundary::kWall, 2);
    std::vector<double> values[2];
    MassLedger ledgers[2];
    for (const bool avx2 : {false, true}) {
      SiteField<double> field(LatticeGeometry(lattice), 0.0);
      ReactionDiffusion rd(params(walls), lattice, field);
      rd.select_kernels(avx2 ? KernelChoice::avx2 : KernelChoice::baseline);
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const auto i = static_cast<std::size_t>(lattice.index(x, y));
          rd.source()[i] = kAlpha * std::sin(0.3 * x + 0.7 * y) * std::sin(0.3 * x + 0.7 * y);
          rd.rate()[i] = (x * 7 + y * 3) % 5 == 0 ? 0.0 : 0.5 * kEpsilon * (1.0 + std::cos(x * y));
          field[lattice.index(x, y)] = std::exp(-0.01 * (x - 18) * (x - 18) - 0.02 * y);
        }
      }
      rd.rates_changed();
      rd.advance(0.2, 301);
      const auto bytes = field.raw_bytes();
      values[avx2].resize(bytes.size() / sizeof(double));
      std::memcpy(values[avx2].data(), bytes.data(), bytes.size());
      ledgers[avx2] = rd.ledger();
    }
    EXPECT_EQ(std::memcmp(values[0].data(), values[1].data(), values[0].size() * sizeof(double)),
              0);
    EXPECT_EQ(std::memcmp(&ledgers[0], &ledgers[1], sizeof(MassLedger)), 0);
    EXPECT_GT(ledgers[0].decayed, 0.0);
  }
}

}  // namespace
}  // namespace cellmatrix
