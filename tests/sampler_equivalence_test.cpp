// Statistical proof that the fast BoundarySampler gives the same dynamics in distribution as
// the literal PlainSampler (issue 2: "any faster sampling scheme must give the same dynamics
// in distribution").
//
// From one fixed initial configuration, R independent replicates (seeds 1..R) run M MCS with
// each sampler. For several observables (total energy, number of accepted copies, area and
// centroid of one cell) the two samples are compared with
//   * Welch's z for the means: |z| < 4.5 (two-sided false-positive rate 7e-6 per statistic),
//   * the two-sample Kolmogorov–Smirnov distance: D < 2.23·sqrt(2/R), the α = 1e-4 critical
//     value (c(α) = sqrt(−ln(α/2)/2)).
// With ~4 observables × 2 tests × 3 configurations the suite-wide false-positive rate stays
// below 1e-3. A power check shows the same test does detect a real difference (a 20 % change
// of temperature), so passing means something.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

#include "cellmatrix/cpm/metropolis_sampler.hpp"
#include "cellmatrix/cpm/terms/adhesion_term.hpp"
#include "cellmatrix/cpm/terms/area_terms.hpp"
#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"
#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

struct Config {
  Boundary boundary = Boundary::kWall;
  int copy_order = 2;
  double temperature = 2.0;
};

struct Observables {
  std::vector<double> energy, accepted, area, centroid_x;
};

Hamiltonian make_hamiltonian(const CpmState& state) {
  Hamiltonian h;
  const KindId n = state.cells().kind_count();
  std::vector<double> j(n * n, 2.5);
  for (KindId k = 0; k < n; ++k) j[k] = j[k * n] = 1.25;
  h.add_term(std::make_unique<AdhesionTerm>(AdhesionParams{j, Neighbourhood::of_order(2)},
                                            state.lattice(), n));
  h.add_term(std::make_unique<CellAreaTerm<RelativeAreaLaw>>(
      RelativeAreaLaw{std::vector<double>(n, 50.0)}));
  h.add_constraint(std::make_unique<ConnectivityConstraint>(Connectivity::kMoore, state.lattice()));
  return h;
}

Observables sample(SamplerKind kind, const Config& config, int replicates, int mcs) {
  testing::TestLatticeOptions o;
  o.width = o.height = 30;
  o.cells = 8;
  o.kinds = 1;
  o.boundary_x = o.boundary_y = config.boundary;
  const CpmState initial = testing::make_random_state(o, 12345);
  Observables out;
  for (int r = 1; r <= replicates; ++r) {
    CpmState state = initial;
    const Hamiltonian h = make_hamiltonian(state);
    auto sampler = make_sampler(kind, state.lattice(), Neighbourhood::of_order(config.copy_order));
    double accepted = 0;
    for (int m = 0; m < mcs; ++m) {
      RandomStream random(static_cast<std::uint64_t>(r), 1, static_cast<std::uint64_t>(m));
      accepted +=
          static_cast<double>(sampler->sweep(state, h, config.temperature, random).accepted);
    }
    out.energy.push_back(h.total_energy(state));
    out.accepted.push_back(accepted);
    out.area.push_back(static_cast<double>(state.cells().area(1)));
    out.centroid_x.push_back(state.cells().shape(1).centroid_x);
  }
  return out;
}

double welch_z(const std::vector<double>& a, const std::vector<double>& b) {
  auto mean_var = [](const std::vector<double>& v) {
    double m = 0, s = 0;
    for (double x : v) m += x;
    m /= static_cast<double>(v.size());
    for (double x : v) s += (x - m) * (x - m);
    return std::pair{m, s / static_cast<double>(v.size() - 1)};
  };
  const auto [ma, va] = mean_var(a);
  const auto [mb, vb] = mean_var(b);
  const double se = std::sqrt(va / a.size() + vb / b.size());
  return se > 0 ? (ma - mb) / se : (ma == mb ? 0.0 : INFINITY);
}

double ks_distance(std::vector<double> a, std::vector<double> b) {
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::size_t i = 0, j = 0;
  double d = 0;
  while (i < a.size() && j < b.size()) {
    const double x = std::min(a[i], b[j]);
    while (i < a.size() && a[i] <= x) ++i;
    while (j < b.size() && b[j] <= x) ++j;
    d = std::max(d,
                 std::abs(static_cast<double>(i) / a.size() - static_cast<double>(j) / b.size()));
  }
  return d;
}

constexpr int kReplicates = 400;
constexpr int kMcs = 5;
constexpr double kZLimit = 4.5;

void expect_same_distribution(const Observables& a, const Observables& b) {
  const double ks_limit = 2.23 * std::sqrt(2.0 / kReplicates);
  const std::vector<
      std::pair<const char*, std::function<const std::vector<double>&(const Observables&)>>>
      observables = {{"energy", [](const Observables& o) -> const auto& {return o.energy;
}
}  // namespace
, {"accepted", [](const Observables& o) -> const auto& {return o.accepted;
}  // namespace cellmatrix
}
, {"area", [](const Observables& o) -> const auto& {return o.area;
}
}
, {
  "centroid_x", [](const Observables& o) -> const auto& {
    return o.centroid_x;
  }
}
}
;
for (const auto& [name, get] : observables) {
  EXPECT_LT(std::abs(welch_z(get(a), get(b))), kZLimit) << name;
  EXPECT_LT(ks_distance(get(a), get(b)), ks_limit) << name;
}
}

TEST(SamplerEquivalence, MooreCopiesWithWalls) {
  const Config config;
  expect_same_distribution(sample(SamplerKind::kPlain, config, kReplicates, kMcs),
                           sample(SamplerKind::kBoundary, config, kReplicates, kMcs));
}

TEST(SamplerEquivalence, PeriodicBoundaries) {
  Config config;
  config.boundary = Boundary::kPeriodic;
  expect_same_distribution(sample(SamplerKind::kPlain, config, kReplicates, kMcs),
                           sample(SamplerKind::kBoundary, config, kReplicates, kMcs));
}

TEST(SamplerEquivalence, VonNeumannCopiesAtHighTemperature) {
  Config config;
  config.copy_order = 1;
  config.temperature = 8.0;
  expect_same_distribution(sample(SamplerKind::kPlain, config, kReplicates, kMcs),
                           sample(SamplerKind::kBoundary, config, kReplicates, kMcs));
}

// Power: the same statistics must flag a sampler whose dynamics differ by a 20 % change of T.
TEST(SamplerEquivalence, DetectsADifferentTemperature) {
  Config hotter;
  hotter.temperature = 2.4;
  const Observables a = sample(SamplerKind::kPlain, Config{}, kReplicates, kMcs);
  const Observables b = sample(SamplerKind::kBoundary, hotter, kReplicates, kMcs);
  EXPECT_GT(std::abs(welch_z(a.accepted, b.accepted)), kZLimit);
}

}  // namespace
}  // namespace cellmatrix
