#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

constexpr Offset kRing[8] = {{0, 1}, {1, 1}, {1, 0}, {1, -1}, {0, -1}, {-1, -1}, {-1, 0}, {-1, 1}};

// Brute force: number of connected components of `cell` on the lattice, optionally with one
// site removed, by depth-first search with 4- or 8-adjacency.
int count_components(const Lattice& lattice, CellId cell, Connectivity conn, SiteIndex removed) {
  const auto adjacency = Neighbourhood::of_order(conn == Connectivity::kMoore ? 2 : 1).offsets();
  std::vector<char> seen(lattice.padded_size(), 0);
  int components = 0;
  for (int y = 0; y < lattice.height(); ++y) {
    for (int x = 0; x < lattice.width(); ++x) {
      const SiteIndex start = lattice.index(x, y);
      if (start == removed || seen[start] || lattice.at(start) != cell) continue;
      ++components;
      std::vector<SiteIndex> stack{start};
      seen[start] = 1;
      while (!stack.empty()) {
        const SiteIndex s = stack.back();
        stack.pop_back();
        for (const Offset& o : adjacency) {
          const SiteIndex n = lattice.real_site(s + lattice.padded_offset(o));
          if (n < 0 || n == removed || seen[n] || lattice.at(n) != cell) continue;
          seen[n] = 1;
          stack.push_back(n);
        }
      }
    }
  }
  return components;
}

// Every ring pattern, embedded as the whole cell (centre + ring members): removing the centre
// is safe iff it does not raise the number of components (brute force), and both the
// precomputed table and the constraint's flood fill must say so.
TEST(Connectivity, RingTableAgreesWithFloodFillOnAllPatterns) {
  for (Connectivity conn : {Connectivity::kMoore, Connectivity::kVonNeumann}) {
    for (int pattern = 0; pattern < 256; ++pattern) {
      Lattice lattice(7, 7, Boundary::kWall, Boundary::kWall, 2);
      const SiteIndex centre = lattice.index(3, 3);
      lattice.set(centre, 1);
      for (int i = 0; i < 8; ++i) {
        if (pattern >> i & 1) lattice.set(centre + lattice.padded_offset(kRing[i]), 1);
      }
      const ConnectivityConstraint constraint(conn, lattice);
      const bool truth =
          count_components(lattice, 1, conn, centre) <= count_components(lattice, 1, conn, -1);
      EXPECT_EQ(constraint.ring_pattern_is_safe(static_cast<std::uint8_t>(pattern)), truth)
          << "pattern " << pattern;
      EXPECT_EQ(constraint.stays_connected_by_flood_fill(lattice, centre, 1), truth)
          << "pattern " << pattern;
    }
  }
}

// Known cases: a horizontal bar's middle site cannot be removed; an end site can.
TEST(Connectivity, BarMiddleIsVetoedEndIsAllowed) {
  testing::TestLatticeOptions o;
  o.cells = 0;
  CpmState state = testing::make_random_state(o, 1);
  const CellId c = state.add_cell(1);
  for (int x = 3; x <= 7; ++x) state.copy_site(state.lattice().index(x, 5), c);
  const ConnectivityConstraint constraint(Connectivity::kMoore, state.lattice());
  auto retract = [&](int x) {
    return CopyAttempt{
        state.lattice().index(x, 6), state.lattice().index(x, 5), kMediumCell, c, 0, 1};
  };
  EXPECT_FALSE(constraint.allows(retract(5), state));
  EXPECT_TRUE(constraint.allows(retract(3), state));
  // A U shape: removing the bottom-middle site of a ring-like cell with a path around is fine.
  for (int y = 6; y <= 8; ++y) {
    state.copy_site(state.lattice().index(3, y), c);
    state.copy_site(state.lattice().index(7, y), c);
  }
  for (int x = 3; x <= 7; ++x) state.copy_site(state.lattice().index(x, 8), c);
  EXPECT_TRUE(constraint.allows(retract(5), state));  // the loop keeps it connected
}

TEST(Connectivity, LastSiteCannotBeRemoved) {
  testing::TestLatticeOptions o;
  o.cells = 0;
  CpmState state = testing::make_random_state(o, 1);
  const CellId c = state.add_cell(1);
  state.copy_site(state.lattice().index(4, 4), c);
  const ConnectivityConstraint constraint(Connectivity::kMoore, state.lattice());
  const CopyAttempt attempt{
      state.lattice().index(5, 4), state.lattice().index(4, 4), kMediumCell, c, 1, 0};
  EXPECT_FALSE(constraint.allows(attempt, state));
}

// Diagonal contact: with 8-connectivity two sites touching at a corner are connected, with
// 4-connectivity they are not, so removing the bridge of an L differs.
TEST(Connectivity, DiagonalBridgeDependsOnConnectivity) {
  testing::TestLatticeOptions o;
  o.cells = 0;
  CpmState state = testing::make_random_state(o, 1);
  const CellId c = state.add_cell(1);
  // Sites (4,5), (5,5), (5,4): removing (5,5) leaves (4,5) and (5,4) touching diagonally.
  for (auto [x, y] : {std::pair{4, 5}, {5, 5}, {5, 4}}) {
    state.copy_site(state.lattice().index(x, y), c);
  }
  const CopyAttempt attempt{
      state.lattice().index(6, 5), state.lattice().index(5, 5), kMediumCell, c, 1, 0};
  EXPECT_TRUE(ConnectivityConstraint(Connectivity::kMoore, state.lattice()).allows(attempt, state));
  EXPECT_FALSE(
      ConnectivityConstraint(Connectivity::kVonNeumann, state.lattice()).allows(attempt, state));
}

// Random configurations: allows() (local test + flood fill) agrees with brute force for every
// retraction of every site.
TEST(Connectivity, AgreesWithBruteForceOnRandomConfigurations) {
  for (Connectivity conn : {Connectivity::kMoore, Connectivity::kVonNeumann}) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      testing::TestLatticeOptions o;
      o.width = o.height = 16;
      o.cells = 10;
      o.disc_radius = 2.6;
      o.boundary_x = seed % 2 ? Boundary::kWall : Boundary::kPeriodic;
      CpmState state = testing::make_random_state(o, seed);
      // Scramble: random single-site changes make ragged, holey shapes.
      RandomStream random(seed, 99, 1);
      for (int i = 0; i < 60; ++i) {
        state.copy_site(state.lattice().index_of_nth(random.below(256)), random.below(11));
      }
      const ConnectivityConstraint constraint(conn, state.lattice());
      const Lattice& lattice = state.lattice();
      for (int n = 0; n < 256; ++n) {
        const SiteIndex site = lattice.index_of_nth(n);
        const CellId cell = lattice.at(site);
        if (cell == kMediumCell || state.cells().area(cell) <= 1) continue;
        const CopyAttempt attempt{site, site, kMediumCell, cell, 0, 0};
        const bool truth = count_components(lattice, cell, conn, site) <=
                           count_components(lattice, cell, conn, -1);
        EXPECT_EQ(constraint.allows(attempt, state), truth) << "site " << n;
      }
    }
  }
}

// One ragged cell with holes on ≈ 60 % of the lattice: removing a site often leaves its ring in
// three or four groups, some joined far away, so the flood fill's fronts meet, merge and run
// dry in every order. It must agree with brute force at every site.
TEST(Connectivity, FloodFillAgreesWithBruteForceOnHoleyCells) {
  for (Connectivity conn : {Connectivity::kMoore, Connectivity::kVonNeumann}) {
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      const Boundary bx = seed % 2 ? Boundary::kWall : Boundary::kPeriodic;
      const Boundary by = seed % 3 ? Boundary::kWall : Boundary::kPeriodic;
      Lattice lattice(20, 18, bx, by, 2);
      RandomStream random(seed, 7, 1);
      for (int n = 0; n < 20 * 18; ++n) {
        if (random.below(10) < 6) lattice.set(lattice.index_of_nth(n), 1);
      }
      const ConnectivityConstraint constraint(conn, lattice);
      const int before = count_components(lattice, 1, conn, -1);
      int cut = 0;
      for (int n = 0; n < 20 * 18; ++n) {
        const SiteIndex site = lattice.index_of_nth(n);
        if (lattice.at(site) != 1) continue;
        const bool truth = count_components(lattice, 1, conn, site) <= before;
        cut += truth ? 0 : 1;
        EXPECT_EQ(constraint.stays_connected_by_flood_fill(lattice, site, 1), truth)
            << "seed " << seed << " site " << n;
      }
      EXPECT_GT(cut, 0);  // the configuration has cut sites, so both answers are exercised
    }
  }
}

}  // namespace
}  // namespace cellmatrix
