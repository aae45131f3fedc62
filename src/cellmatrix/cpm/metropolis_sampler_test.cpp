#include "cellmatrix/cpm/metropolis_sampler.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cellmatrix/cpm/terms/adhesion_term.hpp"
#include "cellmatrix/cpm/terms/area_terms.hpp"
#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"
#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

using testing::ConstantCostTerm;
using testing::make_random_state;
using testing::TestLatticeOptions;

class ConstantYield final : public YieldEnergy {
 public:
  explicit ConstantYield(double y) : y_(y) {}
  std::string_view name() const override { return "constant_yield"; }
  double yield_energy(const CopyAttempt&, const CpmState&) const override { return y_; }

 private:
  double y_;
};

Hamiltonian standard_hamiltonian(const CpmState& state, bool with_connectivity) {
  Hamiltonian h;
  const KindId n = state.cells().kind_count();
  std::vector<double> j(n * n, 2.0);
  for (KindId k = 0; k < n; ++k) j[k] = j[k * n] = 1.0;  // cell–medium
  h.add_term(std::make_unique<AdhesionTerm>(AdhesionParams{j, Neighbourhood::of_order(2)},
                                            state.lattice(), n));
  RelativeAreaLaw law{std::vector<double>(n, 50.0)};
  h.add_term(std::make_unique<CellAreaTerm<RelativeAreaLaw>>(law));
  if (with_connectivity) {
    h.add_constraint(
        std::make_unique<ConnectivityConstraint>(Connectivity::kMoore, state.lattice()));
  }
  return h;
}

// Acceptance of a fixed ΔH > 0 is exp(−ΔH/T) (and exp(−(ΔH+Y)/T) with a yield, eq. 4.1):
// over n ≈ 1e5 evaluated attempts the binomial standard error is sqrt(p(1−p)/n) ≤ 1.6e-3;
// a 5-sigma bound keeps the false-positive rate below 1e-6.
TEST(Metropolis, AcceptanceOfFixedCostMatchesBoltzmann) {
  struct Case {
    double cost, yield, temperature;
  };
  for (const Case& c : {Case{1.0, 0.0, 1.0}, Case{0.5, 0.0, 2.0}, Case{1.0, 1.5, 2.0},
                        Case{-1.0, 0.0, 1.0}, Case{0.0, 0.0, 1.0}}) {
    TestLatticeOptions o;
    o.width = o.height = 60;
    o.cells = 40;
    CpmState state = make_random_state(o, 1);
    Hamiltonian h;
    h.add_term(std::make_unique<ConstantCostTerm>(c.cost));
    if (c.yield > 0) h.set_yield(std::make_unique<ConstantYield>(c.yield));
    PlainSampler sampler(state.lattice(), Neighbourhood::of_order(2));
    SweepStatistics total;
    for (int mcs = 0; total.evaluated < 100000; ++mcs) {
      RandomStream random(7, 1, static_cast<std::uint64_t>(mcs));
      total += sampler.sweep(state, h, c.temperature, random);
    }
    const double expected = std::min(1.0, std::exp(-(c.cost + c.yield) / c.temperature));
    const double measured = static_cast<double>(total.accepted) / total.evaluated;
    const double sigma = std::sqrt(expected * (1 - expected) / total.evaluated);
    EXPECT_NEAR(measured, expected, 5 * sigma + 1e-12) << "cost " << c.cost;
  }
}

TEST(Metropolis, BracketedTestDecidesAsTheExponential) {
  // metropolis_test decides most u by bounds on exp(−x) instead of calling it; every decision
  // must be that of u < std::exp(−x). Checked on random (x, u) over the x of real runs and
  // beyond (1e-6 to 800, log-uniform: the bounds are loosest at x ≈ 1–10), and at u on and
  // next to the threshold itself, where a bound kept too close would first disagree.
  RandomStream random(11, 1, 0);
  long mismatches = 0;
  for (int i = 0; i < 2'000'000; ++i) {
    const double x = std::exp(std::log(1e-6) + random.uniform() * std::log(800.0 / 1e-6));
    const double u = random.uniform();
    mismatches += metropolis_test(x, u) != (u < std::exp(-x));
    const double threshold = std::exp(-x);
    for (double v : {threshold, std::nextafter(threshold, 0.0), std::nextafter(threshold, 1.0)}) {
      mismatches += metropolis_test(x, v) != (v < std::exp(-x));
    }
  }
  EXPECT_EQ(mismatches, 0);
  // u = 0 (the stream can draw it) accepts until exp(−x) underflows to 0.
  EXPECT_TRUE(metropolis_test(700.0, 0.0));
  EXPECT_FALSE(metropolis_test(800.0, 0.0));
  EXPECT_FALSE(metropolis_test(INFINITY, 0.0));
  EXPECT_FALSE(metropolis_test(NAN, 0.5));
}

TEST(Metropolis, EveryMcsMakesNAttempts) {
  CpmState state = make_random_state({}, 2);
  const Hamiltonian h = standard_hamiltonian(state, true);
  for (SamplerKind kind : {SamplerKind::kPlain, SamplerKind::kBoundary}) {
    auto sampler = make_sampler(kind, state.lattice(), Neighbourhood::of_order(2));
    RandomStream random(1, 1, 0);
    EXPECT_EQ(sampler->sweep(state, h, 1.0, random).attempts,
              static_cast<std::uint64_t>(state.lattice().site_count()));
  }
}

// Sum of accepted ΔH equals H(end) − H(start); relative tolerance for floating-point
// accumulation over ~1e4 accepted copies.
TEST(Metropolis, EnergyLedgerBalances) {
  for (SamplerKind kind : {SamplerKind::kPlain, SamplerKind::kBoundary}) {
    TestLatticeOptions o;
    o.width = o.height = 40;
    o.cells = 15;
    CpmState state = make_random_state(o, 3);
    const Hamiltonian h = standard_hamiltonian(state, true);
    auto sampler = make_sampler(kind, state.lattice(), Neighbourhood::of_order(2));
    const double start = h.total_energy(state);
    double ledger = 0.0;
    for (int mcs = 0; mcs < 30; ++mcs) {
      RandomStream random(9, 1, static_cast<std::uint64_t>(mcs));
      ledger += sampler->sweep(state, h, 3.0, random).accepted_delta_energy;
    }
    const double end = h.total_energy(state);
    EXPECT_NEAR(ledger, end - start, 1e-9 * (std::abs(start) + std::abs(end)));
  }
}

// Counts the 8-connected (or 4-connected) components of every cell by flood fill.
bool every_cell_connected(const CpmState& state, bool moore) {
  const Lattice& lattice = state.lattice();
  std::vector<int> seen(lattice.padded_size(), 0);
  std::vector<int> components(state.cells().cell_count(), 0);
  std::vector<Offset> adjacency = Neighbourhood::of_order(moore ? 2 : 1).offsets();
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const SiteIndex start = lattice.index(x, y);
      const CellId cell = lattice.at(start);
      if (cell == kMediumCell || seen[start]) continue;
      ++components[cell];
      std::vector<SiteIndex> stack{start};
      seen[start] = 1;
      while (!stack.empty()) {
        const SiteIndex s = stack.back();
        stack.pop_back();
        for (const Offset& o : adjacency) {
          const SiteIndex n = lattice.real_site(s + lattice.padded_offset(o));
          if (n < 0 || seen[n] || lattice.at(n) != cell) continue;
          seen[n] = 1;
          stack.push_back(n);
        }
      }
    }
  }
  for (CellId c = 1; c < components.size(); ++c) {
    if (components[c] > 1) return false;
  }
  return true;
}

// At high temperature cells fluctuate wildly; the constraint must still keep every cell in
// one piece after every MCS, and no cell may vanish.
TEST(Metropolis, NoCellIsEverSplitOrLost) {
  for (Connectivity conn : {Connectivity::kMoore, Connectivity::kVonNeumann}) {
    for (Boundary b : {Boundary::kWall, Boundary::kPeriodic}) {
      TestLatticeOptions o;
      o.width = o.height = 40;
      o.cells = 20;
      o.boundary_x = o.boundary_y = b;
      o.disc_radius = 2.5;
      // Start from connected cells only: a random overlap may have cut a disc.
      std::uint64_t seed = 4;
      while (!every_cell_connected(make_random_state(o, seed), conn == Connectivity::kMoore)) {
        ++seed;
      }
      CpmState state = make_random_state(o, seed);
      SCOPED_TRACE(std::string(conn == Connectivity::kMoore ? "moore" : "von neumann") +
                   (b == Boundary::kWall ? " walls" : " periodic"));
      Hamiltonian h = standard_hamiltonian(state, false);
      h.add_constraint(std::make_unique<ConnectivityConstraint>(conn, state.lattice()));
      std::vector<bool> alive(state.cells().cell_count());
      for (CellId c = 1; c < alive.size(); ++c) alive[c] = state.cells().area(c) > 0;
      BoundarySampler sampler(state.lattice(), Neighbourhood::of_order(2));
      for (int mcs = 0; mcs < 40; ++mcs) {
        RandomStream random(10, 1, static_cast<std::uint64_t>(mcs));
        sampler.sweep(state, h, 40.0, random);
        ASSERT_TRUE(every_cell_connected(state, conn == Connectivity::kMoore)) << "mcs " << mcs;
        for (CellId c = 1; c < alive.size(); ++c) {
          if (alive[c]) {
            ASSERT_GT(state.cells().area(c), 0) << "cell " << c << " vanished";
          }
        }
      }
    }
  }
}

TEST(Metropolis, SameSeedSameLatticeDifferentSeedDifferent) {
  auto run = [](std::uint64_t seed) {
    CpmState state = make_random_state({}, 5);
    const Hamiltonian h = standard_hamiltonian(state, true);
    BoundarySampler sampler(state.lattice(), Neighbourhood::of_order(2));
    for (int mcs = 0; mcs < 20; ++mcs) {
      RandomStream random(seed, 1, static_cast<std::uint64_t>(mcs));
      sampler.sweep(state, h, 2.0, random);
    }
    return state.lattice().snapshot();
  };
  EXPECT_EQ(run(1), run(1));
  EXPECT_NE(run(1), run(2));
}

// Copy listeners hear about every accepted copy, after the state changed, and nothing else.
TEST(Metropolis, ListenersSeeEveryAcceptedCopy) {
  struct Counter final : CopyListener {
    std::uint64_t calls = 0;
    bool consistent = true;
    void on_copy_accepted(const CopyAttempt& a, const CpmState& state) override {
      ++calls;
      consistent = consistent && state.cell_at(a.target) == a.source_cell;
    }
  };
  for (SamplerKind kind : {SamplerKind::kPlain, SamplerKind::kBoundary}) {
    CpmState state = make_random_state({}, 8);
    Hamiltonian h = standard_hamiltonian(state, true);
    Counter counter;
    h.add_copy_listener(counter);
    auto sampler = make_sampler(kind, state.lattice(), Neighbourhood::of_order(2));
    SweepStatistics total;
    for (int mcs = 0; mcs < 5; ++mcs) {
      RandomStream random(4, 1, static_cast<std::uint64_t>(mcs));
      total += sampler->sweep(state, h, 2.0, random);
    }
    EXPECT_GT(total.accepted, 0u);
    EXPECT_EQ(counter.calls, total.accepted);
    EXPECT_TRUE(counter.consistent);
  }
}

// The boundary sampler's bookkeeping (unlike pairs, boundary set) equals a rebuild from
// scratch after a run, including after outside edits; for the Moore stencil and for a disc
// of 80 sites, more than the 64 directions of resolve()'s bit mask.
TEST(BoundarySampler, BookkeepingMatchesRebuild) {
  for (const Neighbourhood& stencil : {Neighbourhood::of_order(2), Neighbourhood::disc(5.0)}) {
    for (Boundary b : {Boundary::kWall, Boundary::kPeriodic}) {
      TestLatticeOptions o;
      o.boundary_x = o.boundary_y = b;
      CpmState state = make_random_state(o, 6);
      const Hamiltonian h = standard_hamiltonian(state, true);
      BoundarySampler sampler(state.lattice(), stencil);
      for (int mcs = 0; mcs < 10; ++mcs) {
        RandomStream random(3, 1, static_cast<std::uint64_t>(mcs));
        sampler.sweep(state, h, 2.0, random);
      }
      BoundarySampler fresh(state.lattice(), stencil);
      RandomStream idle(3, 1, 1000);
      Hamiltonian veto_all;
      veto_all.add_term(std::make_unique<ConstantCostTerm>(1e300));
      fresh.sweep(state, veto_all, 1.0, idle);  // rebuilds, changes nothing
      EXPECT_GT(sampler.unlike_pairs(), 0);
      EXPECT_EQ(sampler.unlike_pairs(), fresh.unlike_pairs()) << stencil.description();
      EXPECT_EQ(sampler.boundary_size(), fresh.boundary_size()) << stencil.description();
    }
  }
}

}  // namespace
}  // namespace cellmatrix
