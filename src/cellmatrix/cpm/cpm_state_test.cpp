#include "cellmatrix/cpm/cpm_state.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "cellmatrix/cpm/metropolis_sampler.hpp"
#include "cellmatrix/cpm/terms/area_terms.hpp"
#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"
#include "cellmatrix/cpm/testing.hpp"

namespace cellmatrix {
namespace {

using testing::make_random_state;
using testing::TestLatticeOptions;

void expect_moments_match_recount(const CpmState& state, int perimeter_order) {
  const auto counted =
      count_moments(state.lattice(), state.cells(), Neighbourhood::of_order(perimeter_order));
  for (CellId c = 0; c < state.cells().cell_count(); ++c) {
    EXPECT_EQ(state.cells().moments(c), counted[c]) << "cell " << c;
  }
}

// Random copies (no dynamics, just bookkeeping): incremental geometry equals a recount, bit
// for bit, at several perimeter orders.
TEST(CpmState, IncrementalGeometryEqualsRecount) {
  for (int order : {1, 2, 5, 10}) {
    TestLatticeOptions o;
    o.perimeter_order = order;
    CpmState state = make_random_state(o, 11 + order);
    RandomStream random(5, 99, static_cast<std::uint64_t>(order));
    for (int i = 0; i < 3000; ++i) {
      const SiteIndex target = state.lattice().index_of_nth(
          random.below(static_cast<std::uint32_t>(state.lattice().site_count())));
      state.copy_site(target, random.below(state.cells().cell_count()));
    }
    expect_moments_match_recount(state, order);
  }
}

// Periodic lattice: cells wander across the boundary under CPM dynamics. Area and perimeter
// equal a recount exactly; the unwrapped moments may differ from a recount by whole periods
// (the recount meets a straddling cell's sites in another order), so the shape is compared,
// with the centroid taken modulo the lattice size.
TEST(CpmState, PeriodicGeometryEqualsRecount) {
  TestLatticeOptions o;
  o.boundary_x = o.boundary_y = Boundary::kPeriodic;
  o.width = o.height = 30;
  o.cells = 12;
  CpmState state = make_random_state(o, 21);
  Hamiltonian h;
  h.add_term(std::make_unique<CellAreaTerm<AbsoluteAreaLaw>>(
      AbsoluteAreaLaw{std::vector<double>(state.cells().kind_count(), 1.0)}));
  h.add_constraint(std::make_unique<ConnectivityConstraint>(Connectivity::kMoore, state.lattice()));
  BoundarySampler sampler(state.lattice(), Neighbourhood::of_order(2));
  for (int mcs = 0; mcs < 40; ++mcs) {
    RandomStream random(2, 1, static_cast<std::uint64_t>(mcs));
    sampler.sweep(state, h, 4.0, random);
  }
  const auto counted = count_moments(state.lattice(), state.cells(), Neighbourhood::of_order(2));
  auto wrapped = [](double v, double period) {
    return std::fmod(std::fmod(v, period) + period, period);
  };
  for (CellId c = 1; c < state.cells().cell_count(); ++c) {
    const CellMoments& m = state.cells().moments(c);
    EXPECT_EQ(m.area, counted[c].area);
    EXPECT_EQ(m.perimeter, counted[c].perimeter);
    if (m.area == 0) continue;
    const CellShape a = state.cells().shape(c), b = shape_from_moments(counted[c]);
    EXPECT_NEAR(wrapped(a.centroid_x, 30), wrapped(b.centroid_x, 30), 1e-9);
    EXPECT_NEAR(wrapped(a.centroid_y, 30), wrapped(b.centroid_y, 30), 1e-9);
    EXPECT_NEAR(a.length, b.length, 1e-9);
    EXPECT_NEAR(a.eccentricity, b.eccentricity, 1e-9);
  }
  EXPECT_EQ(state.cells().area(0), counted[0].area);
}

TEST(CpmState, VersionCountsChanges) {
  CpmState state = make_random_state({}, 3);
  const auto v = state.version();
  const SiteIndex site = state.lattice().index(0, 0);
  state.copy_site(site, state.cell_at(site));  // no change
  EXPECT_EQ(state.version(), v);
  state.copy_site(site, state.cell_at(site) == 1 ? 2 : 1);
  EXPECT_EQ(state.version(), v + 1);
}

TEST(CpmState, RejectsPeriodicLatticeShorterThanStencil) {
  Lattice lattice(2, 20, Boundary::kPeriodic, Boundary::kWall, 10);
  CellRegistry cells({{"medium", 0}}, 2, 0);
  EXPECT_THROW(CpmState(lattice, cells, Neighbourhood::of_order(2)), std::invalid_argument);
}

}  // namespace
}  // namespace cellmatrix
