// Test support (header-only, used by tests only): small random CPM configurations.
#pragma once

#include <memory>
#include <vector>

#include "cellmatrix/core/random.hpp"
#include "cellmatrix/core/stream_ids.hpp"
#include "cellmatrix/cpm/cpm_state.hpp"
#include "cellmatrix/cpm/energy_term.hpp"

namespace cellmatrix::testing {

// A term with the same ΔH for every attempt: isolates the acceptance rule in tests.
class ConstantCostTerm final : public EnergyTerm {
 public:
  explicit ConstantCostTerm(double cost) : cost_(cost) {}
  std::string_view name() const override { return "constant"; }
  double delta_energy(const CopyAttempt&, const CpmState&) const override { return cost_; }
  double total_energy(const CpmState&) const override { return 0.0; }

 private:
  double cost_;
};

struct TestLatticeOptions {
  int width = 24;
  int height = 20;
  Boundary boundary_x = Boundary::kWall;
  Boundary boundary_y = Boundary::kWall;
  int halo = 10;
  int cells = 6;
  int kinds = 2;  // cell kinds besides the medium
  double disc_radius = 3.2;
  double target_area = 30.0;
  int perimeter_order = 2;
};

// Discs of cells at random centres (later cells do not overwrite earlier ones), kinds cycled.
inline CpmState make_random_state(const TestLatticeOptions& o, std::uint64_t seed) {
  std::vector<CellKind> kinds{{"medium", 0.0}};
  for (int k = 1; k <= o.kinds; ++k) kinds.push_back({"kind" + std::to_string(k), o.target_area});
  Lattice lattice(o.width, o.height, o.boundary_x, o.boundary_y, o.halo);
  CellRegistry cells(kinds, o.boundary_x == Boundary::kPeriodic ? o.width : 0,
                     o.boundary_y == Boundary::kPeriodic ? o.height : 0);
  CpmState state(std::move(lattice), std::move(cells), Neighbourhood::of_order(o.perimeter_order));
  RandomStream random(seed, stream_number(StreamId::kStatisticalTest), 0);
  const int r = static_cast<int>(o.disc_radius) + 1;
  for (int c = 0; c < o.cells; ++c) {
    const CellId id = state.add_cell(static_cast<KindId>(1 + c % o.kinds));
    const int cx = static_cast<int>(random.below(static_cast<std::uint32_t>(o.width)));
    const int cy = static_cast<int>(random.below(static_cast<std::uint32_t>(o.height)));
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (dx * dx + dy * dy > o.disc_radius * o.disc_radius) continue;
        int x = cx + dx, y = cy + dy;
        if (o.boundary_x == Boundary::kPeriodic) x = (x % o.width + o.width) % o.width;
        if (o.boundary_y == Boundary::kPeriodic) y = (y % o.height + o.height) % o.height;
        if (x < 0 || y < 0 || x >= o.width || y >= o.height) continue;
        const SiteIndex site = state.lattice().index(x, y);
        if (state.cell_at(site) == kMediumCell) state.copy_site(site, id);
      }
    }
  }
  return state;
}

// An empty 12×10 lattice (cells placed by hand) with the given x boundary: the bench of the
// single-copy tests of directional terms.
inline TestLatticeOptions empty_strip(Boundary boundary_x) {
  TestLatticeOptions o;
  o.width = 12;
  o.height = 10;
  o.cells = 0;
  o.boundary_x = boundary_x;
  return o;
}

// The attempt that copies σ(source) = from into the target (tx, ty), source = target + (dx, dy).
inline CopyAttempt copy_attempt(const Lattice& lattice, int tx, int ty, int dx, int dy, CellId from,
                                CellId into) {
  const SiteIndex target = lattice.index(tx, ty);
  return {target + lattice.padded_offset({dx, dy}), target, from, into, dx, dy};
}

}  // namespace cellmatrix::testing
