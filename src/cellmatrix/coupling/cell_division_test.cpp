// Growth and division (cell_division.hpp): the split geometry, its refusals, the phase's growth
// rule and a scenario that proliferates.
#include "cellmatrix/coupling/cell_division.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/testing.hpp"

namespace cellmatrix {
namespace {

CpmState make_state(int w, int h, Boundary bx = Boundary::kWall, Boundary by = Boundary::kWall) {
  std::vector<CellKind> kinds{{"medium", 0.0}, {"cell", 50.0}};
  Lattice lattice(w, h, bx, by, 1);
  CellRegistry cells(kinds, bx == Boundary::kPeriodic ? w : 0, by == Boundary::kPeriodic ? h : 0);
  return CpmState(std::move(lattice), std::move(cells), Neighbourhood::of_order(1));
}

// Paints the sites (x, y) with x0 ≤ x < x1, y0 ≤ y < y1 (x wrapped on a periodic lattice).
void paint(CpmState& state, CellId id, int x0, int y0, int x1, int y1) {
  for (int y = y0; y < y1; ++y) {
    for (int x = x0; x < x1; ++x) {
      state.copy_site(
          state.lattice().index((x + state.lattice().width()) % state.lattice().width(), y), id);
    }
  }
}

std::vector<SiteIndex> sites_of(const CpmState& state, CellId cell) {
  std::vector<SiteIndex> sites;
  for (std::int64_t n = 0; n < state.lattice().site_count(); ++n) {
    const SiteIndex s = state.lattice().index_of_nth(n);
    if (state.cell_at(s) == cell) sites.push_back(s);
  }
  return sites;
}

// A 20 × 6 cell (long axis x) splits into its left and right 10 × 6 halves; geometry stays
// exact (equal to a recount), the kind is kept and the target area is halved.
TEST(CellDivision, SplitsAcrossTheLongAxis) {
  for (const bool vertical : {false, true}) {
    CpmState state = make_state(40, 40);
    const CellId mother = state.add_cell(1);
    if (vertical) {
      paint(state, mother, 17, 10, 23, 30);
    } else {
      paint(state, mother, 10, 17, 30, 23);
    }
    state.cells().set_target_area(mother, 120.0);
    const CellId daughter = divide_cell(state, mother, sites_of(state, mother), true);
    ASSERT_NE(daughter, kMediumCell);
    EXPECT_EQ(state.cells().kind(daughter), 1);
    EXPECT_EQ(state.cells().area(mother), 60);
    EXPECT_EQ(state.cells().area(daughter), 60);
    EXPECT_DOUBLE_EQ(state.cells().target_area(mother), 60.0);
    EXPECT_DOUBLE_EQ(state.cells().target_area(daughter), 60.0);
    const CellShape a = state.cells().shape(mother), b = state.cells().shape(daughter);
    // The halves sit side by side along the old long axis, 10 sites apart.
    EXPECT_NEAR(
        vertical ? std::abs(a.centroid_y - b.centroid_y) : std::abs(a.centroid_x - b.centroid_x),
        10.0, 1e-12);
    EXPECT_NEAR(vertical ? a.centroid_x - b.centroid_x : a.centroid_y - b.centroid_y, 0.0, 1e-12);
    const std::vector<CellMoments> recount =
        count_moments(state.lattice(), state.cells(), Neighbourhood::of_order(1));
    EXPECT_EQ(recount[mother], state.cells().moments(mother));
    EXPECT_EQ(recount[daughter], state.cells().moments(daughter));
  }
}

// On a periodic axis a cell across the seam splits into two halves of equal area, each one
// contiguous across or beside the seam (the nearest image of the centroid decides the side).
TEST(CellDivision, SplitsACellAcrossAPeriodicSeam) {
  CpmState state = make_state(30, 20, Boundary::kPeriodic, Boundary::kWall);
  const CellId mother = state.add_cell(1);
  paint(state, mother, -8, 8, 8, 12);  // x = 22..29 and 0..7: 16 × 4 across the seam
  const CellId daughter = divide_cell(state, mother, sites_of(state, mother), true);
  ASSERT_NE(daughter, kMediumCell);
  EXPECT_EQ(state.cells().area(mother), 32);
  EXPECT_EQ(state.cells().area(daughter), 32);
  // One half is x = 22..29, the other 0..7: neither straddles the seam.
  for (const CellId c : {mother, daughter}) {
    const std::vector<SiteIndex> sites = sites_of(state, c);
    const bool left = state.lattice().x_of(sites.front()) >= 22;
    for (const SiteIndex s : sites) EXPECT_EQ(state.lattice().x_of(s) >= 22, left);
  }
}

// A U-shaped cell whose long axis cuts both arms would leave a half in two pieces: the split
// is refused and nothing changes.
TEST(CellDivision, RefusesASplitThatDisconnectsAHalf) {
  CpmState state = make_state(50, 50);
  const CellId mother = state.add_cell(1);
  paint(state, mother, 10, 10, 16, 12);  // a short base along x
  paint(state, mother, 10, 12, 12, 42);  // two long, close arms along y: the long axis is y,
  paint(state, mother, 14, 12, 16, 42);  // and the cut across it leaves the two arm tips
  const std::vector<CellId> before = state.lattice().snapshot();
  const CellMoments moments = state.cells().moments(mother);
  EXPECT_EQ(divide_cell(state, mother, sites_of(state, mother), true), kMediumCell);
  EXPECT_EQ(state.lattice().snapshot(), before);
  EXPECT_EQ(state.cells().moments(mother), moments);
  EXPECT_EQ(state.cells().cell_count(), 2);
}

// Halves that touch only diagonally are connected for 8-connectivity, not for 4.
TEST(CellDivision, ConnectivityOfTheHalvesFollowsTheConstraint) {
  // A staircase along the diagonal: each site touches the next at a corner only.
  const auto staircase = [] {
    CpmState state = make_state(30, 30);
    const CellId mother = state.add_cell(1);
    for (int k = 0; k < 16; ++k) paint(state, mother, 5 + k, 5 + k, 6 + k, 6 + k);
    return state;
  };
  CpmState moore = staircase();
  EXPECT_NE(divide_cell(moore, 1, sites_of(moore, 1), true), kMediumCell);
  CpmState von_neumann = staircase();
  EXPECT_EQ(divide_cell(von_neumann, 1, sites_of(von_neumann, 1), false), kMediumCell);
}

SimulationContext context_of(CpmState& state, const Hamiltonian& h, FieldRegistry& fields,
                             std::int64_t mcs) {
  return {state, h, fields, 1, mcs};
}

// The target area grows by g per MCS up to A_div; a cell of area ≥ A_div divides (the
// daughters then grow from half the target), and a cell born in an MCS waits for the next.
TEST(ProliferationPhase, GrowsTheTargetAndDividesAtTheDivisionArea) {
  CpmState state = make_state(40, 40);
  const CellId mother = state.add_cell(1);
  paint(state, mother, 10, 17, 30, 22);  // 100 sites
  state.cells().set_target_area(mother, 90.0);
  ProliferationPhase phase({{0.0, 4.0}, {0.0, 100.0}, true});
  Hamiltonian hamiltonian;
  FieldRegistry fields;
  SimulationContext context = context_of(state, hamiltonian, fields, 0);
  phase.apply(context);  // 90 → 94, then the area (100) divides it: 47 each
  EXPECT_EQ(phase.divisions(), 1);
  ASSERT_EQ(state.cells().cell_count(), 3);
  EXPECT_DOUBLE_EQ(state.cells().target_area(mother), 47.0);
  EXPECT_DOUBLE_EQ(state.cells().target_area(2), 47.0);
  phase.apply(context);  // both grow: 51; 50 sites each, below 100
  EXPECT_DOUBLE_EQ(state.cells().target_area(mother), 51.0);
  EXPECT_DOUBLE_EQ(state.cells().target_area(2), 51.0);
  for (int k = 0; k < 30; ++k) phase.apply(context);
  EXPECT_DOUBLE_EQ(state.cells().target_area(mother), 100.0);  // capped at A_div
  EXPECT_EQ(phase.divisions(), 1);                             // no sampler: the areas never grew
}

// A kind with division_area 0 never divides, whatever its area; growth 0 keeps the target.
TEST(ProliferationPhase, AKindWithoutDivisionAreaNeverDivides) {
  CpmState state = make_state(40, 40);
  const CellId c = state.add_cell(1);
  paint(state, c, 5, 5, 35, 35);
  ProliferationPhase phase({{0.0, 0.0}, {0.0, 0.0}, true});
  Hamiltonian hamiltonian;
  FieldRegistry fields;
  SimulationContext context = context_of(state, hamiltonian, fields, 0);
  phase.apply(context);
  EXPECT_EQ(state.cells().cell_count(), 2);
  EXPECT_DOUBLE_EQ(state.cells().target_area(c), 50.0);
}

const char* kGrowing = R"(
[simulation]
seed = 4
[lattice]
width = 80
height = 80
[cpm]
temperature = 10
[[kinds]]
name = "cell"
target_area = 40
[energy.adhesion]
J = { "cell:medium" = 8, "cell:cell" = 8 }
[energy.area]
type = "area_absolute"
lambda = 2
[proliferation]
growth_rate = 0.5
division_area = 80
[[init]]
type = "disc"
kind = "cell"
area = 40
center = [40, 40]
)";

// Free growth from one cell: the target rises by g = 0.5 sites/MCS from A_div/2 = 40 to
// A_div = 80, so a cell cycle takes at least 80 MCS, plus the lag of the area behind its target
// (λ = 2, T = 10): 400 MCS allow at most 5 doublings (32 cells); seeds 1–5 give 16–17 cells (a
// cycle of ≈ 95 MCS). Bounds 9–32: fewer than 4 doublings would be a cycle over 130 MCS (a
// lag or postponed splits the rule does not have). Every division counts one new cell.
TEST(Proliferation, AScenarioGrowsByDivision) {
  Simulation sim = build_simulation(load_scenario_text(kGrowing, "growing.toml", "."));
  const std::vector<std::string> phases = sim.phase_names();
  EXPECT_EQ(phases.back(), "proliferation");
  sim.run(400);
  const CellId cells = sim.state().cells().cell_count() - 1;
  EXPECT_GE(cells, 9);
  EXPECT_LE(cells, 32);
  const auto* phase = sim.phase<ProliferationPhase>();
  ASSERT_NE(phase, nullptr);
  EXPECT_EQ(phase->divisions(), cells - 1);
  std::int64_t area = 0;
  for (CellId c = 1; c <= cells; ++c) area += sim.state().cells().area(c);
  EXPECT_GT(area, 40 * cells);  // each cell at least half grown on average
}

TEST(Proliferation, RefusedWithFocalAdhesionsAndForAnUnknownKind) {
  const std::string fa = std::string(CELLMATRIX_SOURCE_DIR) + "/scenarios/ch4/m2_elongation.toml";
  Scenario with_adhesions =
      load_scenario(fa, ScenarioOptions{{"proliferation.growth_rate=1"}, {}, {}});
  const std::string error = build_error(with_adhesions);
  EXPECT_NE(error.find("cannot be combined with [adhesions]"), std::string::npos) << error;
  std::string unknown = kGrowing;
  unknown.replace(unknown.find("growth_rate = 0.5"), 17, "growth_rate = { cel = 0.5 }");
  EXPECT_THROW(build_simulation(load_scenario_text(unknown, "unknown.toml", ".")), InputError);
}

}  // namespace
}  // namespace cellmatrix
