// A chemical field driven by the cells (eq. 6.10): CellSources writing the sources and rates of
// a CPM configuration into a ReactionDiffusion, as the field phase does.
#include "cellmatrix/coupling/cell_sources.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

// Thesis table 6.1.
constexpr double kD = 1.5e-12;     // m²/s
constexpr double kH = 2e-6;        // m
constexpr double kAlpha = 5e-4;    // per s
constexpr double kEpsilon = 5e-3;  // 1/s

CpmState make_state(int w, int h, Boundary bx, Boundary by, int halo = 1) {
  std::vector<CellKind> kinds{{"medium", 0.0}, {"secreting", 50.0}, {"other", 50.0}};
  Lattice lattice(w, h, bx, by, halo);
  CellRegistry cells(kinds, bx == Boundary::kPeriodic ? w : 0, by == Boundary::kPeriodic ? h : 0);
  return CpmState(std::move(lattice), std::move(cells), Neighbourhood::of_order(1));
}

void paint(CpmState& state, CellId id, int x0, int y0, int x1, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) state.copy_site(state.lattice().index(x, y), id);
}

struct FieldParams {
  ReactionDiffusionParams rd;
  CellSourceParams cells;
};

FieldParams thesis_params() {
  FieldParams p;
  p.rd.diffusion = kD;
  p.rd.spacing = kH;
  p.cells.secretion = {0.0, kAlpha, 0.0};
  p.cells.decay = kEpsilon;
  p.cells.decay_region = DecayRegion::kMedium;
  p.rd.walls = WallBoundary::kSink;
  return p;
}

// The field phase's pairing: the cells' sources and rates, then the reaction–diffusion steps.
class CellField {
 public:
  CellField(const FieldParams& p, const Lattice& lattice, SiteField<double>& field)
      : sources_(p.cells), rd_(with_max_rate(p.rd, sources_), lattice, field) {}
  void advance(double dt, int steps, const CpmState& state) {
    sources_.update(state, rd_);
    rd_.advance(dt, steps);
  }
  const MassLedger& ledger() const { return rd_.ledger(); }
  double total() const { return rd_.total(); }
  int substeps_for(double dt) const { return rd_.substeps_for(dt); }
  double stable_dt() const { return rd_.stable_dt(); }
  int last_cg_iterations() const { return rd_.last_cg_iterations(); }

 private:
  static ReactionDiffusionParams with_max_rate(ReactionDiffusionParams p, const CellSources& s) {
    p.max_rate = s.max_rate();
    return p;
  }
  CellSources sources_;
  ReactionDiffusion rd_;
};

// secreted − decayed − lost − defect against the change of the total.
double balance_error(const CellField& rd, double initial) {
  const MassLedger& m = rd.ledger();
  return (rd.total() - initial) - (m.secreted - m.decayed - m.lost - m.solver_defect);
}

double max_abs_diff(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// A secreting column at x = 0 feeding a decaying medium (eq. 6.10 on a strip, no-flux
// walls): at steady state the medium profile is c(x) = c(1)·μ^(x−1) with μ + 1/μ = 2 + εh²/D
// (exact for the 5-point scheme), which tends to exp(−x/√(D/ε)) as h → 0. With h/λ = 0.23
// the discrete decay length differs from λ by (h/λ)²/24 ≈ 0.2 %, so over x ≤ 3λ the
// continuum profile must hold to ≈ 0.7 %: a 1.5 % tolerance. The discrete profile must hold
// to the steady-state convergence error (e^(−εt) with t = 6000 s: ≈ 1e-13) — 1e-9 relative.
TEST(CellDrivenField, SteadyStateIsTheExponentialProfile) {
  const int w = 120, h = 3;
  CpmState state = make_state(w, h, Boundary::kWall, Boundary::kWall);
  const CellId source = state.add_cell(1);
  paint(state, source, 0, 0, 1, h);
  SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
  FieldParams p = thesis_params();
  p.rd.walls = WallBoundary::kNoFlux;
  CellField rd(p, state.lattice(), field);
  rd.advance(0.2, 30000, state);

  const double lambda = std::sqrt(kD / kEpsilon) / kH;  // decay length in sites (8.66)
  const double q = kEpsilon * kH * kH / kD;
  const double mu = (2.0 + q - std::sqrt((2.0 + q) * (2.0 + q) - 4.0)) / 2.0;
  const double c1 = field.at(1, 1);
  ASSERT_GT(c1, 0.0);
  for (int x = 1; x <= 1 + static_cast<int>(3 * lambda); ++x) {
    const double discrete = c1 * std::pow(mu, x - 1);
    const double continuum = c1 * std::exp(-(x - 1) / lambda);
    for (int y = 0; y < h; ++y) {
      EXPECT_NEAR(field.at(x, y), discrete, 1e-9 * c1) << "x = " << x;
      EXPECT_NEAR(field.at(x, y) / continuum, 1.0, 0.015) << "x = " << x;
    }
  }
  // Steady state: what the column secretes, the medium destroys (no-flux walls lose nothing).
  EXPECT_EQ(rd.ledger().lost, 0.0);
  const double secretion_rate = kAlpha * h;
  double decay_rate = 0.0;
  for (int y = 0; y < h; ++y)
    for (int x = 1; x < w; ++x) decay_rate += kEpsilon * field.at(x, y);
  EXPECT_NEAR(decay_rate / secretion_rate, 1.0, 1e-9);
}

// Mass balance to round-off: every term is summed in the same order as the update, so the
// mismatch is a few ulps of the amounts moved (1e-12 relative leaves room for ~1e4 steps).
TEST(CellDrivenField, ExplicitMassBalanceToRoundOff) {
  for (const Boundary by : {Boundary::kWall, Boundary::kPeriodic}) {
    testing::TestLatticeOptions o;
    o.width = 40;
    o.height = 30;
    o.boundary_y = by;
    o.halo = 2;
    o.cells = 10;
    CpmState state = testing::make_random_state(o, 7);
    SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
    FieldParams p = thesis_params();
    p.cells.uptake = {0.0, 0.0, 2e-2};
    CellField rd(p, state.lattice(), field);
    rd.advance(0.2, 3000, state);
    const MassLedger& m = rd.ledger();
    EXPECT_GT(m.secreted, 0.0);
    EXPECT_GT(m.decayed, 0.0);
    EXPECT_GT(m.lost, 0.0);
    EXPECT_EQ(m.solver_defect, 0.0);
    EXPECT_LE(std::abs(balance_error(rd, 0.0)), 1e-12 * m.secreted);
  }
}

// Backward Euler: the balance holds to round-off once the solver's residual is booked; the
// residual itself is bounded by the CG tolerance.
TEST(CellDrivenField, ImplicitMassBalanceToRoundOff) {
  testing::TestLatticeOptions o;
  o.width = 40;
  o.height = 30;
  o.halo = 2;
  o.cells = 10;
  CpmState state = testing::make_random_state(o, 11);
  SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
  FieldParams p = thesis_params();
  p.rd.scheme = TimeScheme::kImplicit;
  p.cells.uptake = {0.0, 0.0, 2e-2};
  CellField rd(p, state.lattice(), field);
  rd.advance(20.0, 50, state);  // 66× the explicit limit
  const MassLedger& m = rd.ledger();
  EXPECT_GT(rd.last_cg_iterations(), 0);
  EXPECT_LE(std::abs(balance_error(rd, 0.0)), 1e-12 * m.secreted);
  EXPECT_LE(std::abs(m.solver_defect), 1e-9 * m.secreted);
}

TEST(CellDrivenField, StabilityGuardRefusesOrSubsteps) {
  testing::TestLatticeOptions o;
  o.width = 30;
  o.height = 25;
  o.halo = 2;
  CpmState state = testing::make_random_state(o, 3);
  const LatticeGeometry g(state.lattice());
  FieldParams p = thesis_params();
  // 4D/h² + ε = 1.505 /s: dt = 0.2 s is stable, dt = 2 s needs ceil(3.01) = 4 sub-steps.
  {
    SiteField<double> field(g, 0.0);
    CellField rd(p, state.lattice(), field);
    EXPECT_EQ(rd.substeps_for(0.2), 1);
    EXPECT_EQ(rd.substeps_for(2.0), 4);
    EXPECT_NEAR(rd.stable_dt(), 1.0 / 1.505, 1e-15);
    try {
      rd.advance(2.0, 1, state);
      FAIL() << "unstable dt accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("stability limit"), std::string::npos) << e.what();
    }
    EXPECT_EQ(rd.total(), 0.0);  // refused before touching the field
  }
  SiteField<double> by_hand(g, 0.0);
  SiteField<double> automatic(g, 0.0);
  CellField hand(p, state.lattice(), by_hand);
  p.rd.on_unstable = UnstablePolicy::kSubstep;
  CellField sub(p, state.lattice(), automatic);
  sub.advance(2.0, 7, state);
  for (int n = 0; n < 7; ++n) hand.advance(2.0 / 4, 4, state);
  EXPECT_EQ(automatic.snapshot(), by_hand.snapshot());  // bit for bit
  EXPECT_EQ(sub.ledger().secreted, hand.ledger().secreted);
  EXPECT_EQ(sub.ledger().decayed, hand.ledger().decayed);
  EXPECT_EQ(sub.ledger().lost, hand.ledger().lost);
}

// Forward and backward Euler are both first order: their difference is O(dt), so halving dt
// must roughly halve it, and at dt = 0.01 s it is far below the field's scale.
TEST(CellDrivenField, ExplicitAndImplicitAgreeForSmallDt) {
  testing::TestLatticeOptions o;
  o.width = 32;
  o.height = 32;
  o.halo = 2;
  o.cells = 8;
  CpmState state = testing::make_random_state(o, 5);
  const LatticeGeometry g(state.lattice());
  auto difference = [&](double dt) {
    FieldParams p = thesis_params();
    p.cells.secretion = {0.0, 1.0, 0.0};
    SiteField<double> fe(g, 0.0), be(g, 0.0);
    CellField explicit_rd(p, state.lattice(), fe);
    p.rd.scheme = TimeScheme::kImplicit;
    CellField implicit_rd(p, state.lattice(), be);
    const int steps = static_cast<int>(std::lround(20.0 / dt));
    explicit_rd.advance(dt, steps, state);
    implicit_rd.advance(dt, steps, state);
    const std::vector<double> a = fe.snapshot(), b = be.snapshot();
    return max_abs_diff(a, b) / *std::max_element(a.begin(), a.end());
  };
  const double d1 = difference(0.02);
  const double d2 = difference(0.01);
  EXPECT_LT(d2, 1e-3);
  EXPECT_NEAR(d2 / d1, 0.5, 0.05);
}

TEST(CellDrivenField, PeriodicBoundaryConservesMassWithoutDecay) {
  CpmState state = make_state(24, 18, Boundary::kPeriodic, Boundary::kPeriodic, 2);
  SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
  for (int y = 0; y < 18; ++y)
    for (int x = 0; x < 24; ++x) field.at(x, y) = (x == 0 || y == 17) ? 1.0 + 0.1 * x : 0.0;
  FieldParams p = thesis_params();
  p.cells.decay = 0.0;
  CellField rd(p, state.lattice(), field);
  const double initial = rd.total();
  rd.advance(0.2, 2000, state);
  EXPECT_NEAR(rd.total(), initial, 1e-13 * initial);
  EXPECT_EQ(rd.ledger().lost, 0.0);
  EXPECT_EQ(rd.ledger().decayed, 0.0);
  // Mass spread around the torus: the field is nearly uniform.
  const std::vector<double> c = field.snapshot();
  const double mean = initial / c.size();
  for (const double v : c) EXPECT_NEAR(v, mean, 1e-3 * mean);
}

// With D = 0 one step isolates the reaction terms site by site.
TEST(CellDrivenField, SecretionOnlyOnConfiguredKindDecayOnlyInRegion) {
  CpmState state = make_state(12, 10, Boundary::kWall, Boundary::kWall);
  paint(state, state.add_cell(1), 1, 1, 5, 5);
  paint(state, state.add_cell(2), 6, 4, 10, 9);
  const Lattice& lattice = state.lattice();
  auto kind_at = [&](int x, int y) {
    return state.cells().kind(state.cell_at(lattice.index(x, y)));
  };
  FieldParams p = thesis_params();
  p.rd.diffusion = 0.0;
  p.cells.decay = 0.0;
  {
    SiteField<double> field(LatticeGeometry(lattice), 0.0);
    CellField rd(p, lattice, field);
    rd.advance(0.5, 1, state);
    for (int y = 0; y < 10; ++y)
      for (int x = 0; x < 12; ++x)
        EXPECT_EQ(field.at(x, y), kind_at(x, y) == 1 ? 0.5 * kAlpha : 0.0) << x << "," << y;
  }
  p.cells.secretion.clear();
  p.cells.decay = 0.1;
  for (const DecayRegion region :
       {DecayRegion::kMedium, DecayRegion::kCells, DecayRegion::kEverywhere}) {
    p.cells.decay_region = region;
    SiteField<double> field(LatticeGeometry(lattice), 1.0);
    CellField rd(p, lattice, field);
    rd.advance(0.5, 1, state);
    for (int y = 0; y < 10; ++y) {
      for (int x = 0; x < 12; ++x) {
        const bool cell = kind_at(x, y) != kMediumKind;
        const bool decays =
            region == DecayRegion::kEverywhere || (region == DecayRegion::kCells ? cell : !cell);
        EXPECT_EQ(field.at(x, y), decays ? 1.0 - 0.05 : 1.0) << x << "," << y;
      }
    }
  }
}

TEST(CellDrivenField, SourcesFollowTheCpmState) {
  CpmState state = make_state(8, 8, Boundary::kWall, Boundary::kWall);
  const CellId cell = state.add_cell(1);
  paint(state, cell, 2, 2, 3, 3);
  FieldParams p = thesis_params();
  p.rd.diffusion = 0.0;
  p.cells.decay = 0.0;
  SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
  CellField rd(p, state.lattice(), field);
  rd.advance(1.0, 1, state);
  state.copy_site(state.lattice().index(5, 5), cell);  // the cell gains a site
  rd.advance(1.0, 1, state);
  EXPECT_EQ(field.at(2, 2), 2 * kAlpha);
  EXPECT_EQ(field.at(5, 5), kAlpha);
}

TEST(CellDrivenField, RejectsInvalidParameters) {
  CpmState state = make_state(8, 8, Boundary::kWall, Boundary::kWall);
  SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
  FieldParams p = thesis_params();
  p.cells.secretion = {1.0, 1.0};
  EXPECT_THROW(CellField(p, state.lattice(), field), std::invalid_argument);
  p = thesis_params();
  p.rd.spacing = 0.0;
  EXPECT_THROW(CellField(p, state.lattice(), field), std::invalid_argument);
  p = thesis_params();
  p.cells.uptake = {0.0, -1.0};
  EXPECT_THROW(CellField(p, state.lattice(), field), std::invalid_argument);
  CellField rd(thesis_params(), state.lattice(), field);
  EXPECT_THROW(rd.advance(0.0, 1, state), std::invalid_argument);
}

// The branching set-up of ch. 6 at full size (450 × 450, cells filling a disc of radius 126
// sites, 15 steps of 0.2 s per MCS) keeps its mass balance to round-off. (Its speed is measured
// in bench/micro_bench.cpp, not here.)
TEST(CellDrivenField, BranchingSetUpBalancesMass) {
  const int n = 450;
  CpmState state = make_state(n, n, Boundary::kWall, Boundary::kWall, 2);
  for (int by = 0; by < n; by += 7) {
    for (int bx = 0; bx < n; bx += 7) {
      const double dx = bx + 3 - n / 2.0, dy = by + 3 - n / 2.0;
      if (dx * dx + dy * dy > 126.0 * 126.0) continue;
      paint(state, state.add_cell(1), bx, by, std::min(bx + 7, n), std::min(by + 7, n));
    }
  }
  SiteField<double> field(LatticeGeometry(state.lattice()), 0.0);
  CellField rd(thesis_params(), state.lattice(), field);
  for (int mcs = 0; mcs < 3; ++mcs) rd.advance(0.2, 15, state);
  EXPECT_GT(rd.ledger().secreted, 0.0);
  EXPECT_LE(std::abs(balance_error(rd, 0.0)), 1e-12 * rd.ledger().secreted);
}

}  // namespace
}  // namespace cellmatrix
