// The build hooks of the CPM's sections (cpm_sections.hpp).
#include "cellmatrix/scenario/cpm_sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>

#include "cellmatrix/core/stream_ids.hpp"
#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/init/initialiser.hpp"

namespace cellmatrix {
namespace {

// Every stencil a scenario can ask for fits this halo (discs up to r = 10).
constexpr int kLatticeHalo = 10;

Neighbourhood copy_stencil_of(const Scenario& s) {
  return Neighbourhood::of_order(static_cast<int>(s.cpm().integer("copy_neighbourhood")));
}

// A cell's perimeter counts unlike pairs at the adhesion neighbourhood (Moore without one).
Neighbourhood perimeter_stencil_of(const Scenario& s) {
  Neighbourhood perimeter = Neighbourhood::of_order(2);
  for (const NamedObject& e : s.energy()) {
    if (e.type == "adhesion") perimeter = neighbourhood_from(e.values);
  }
  return perimeter;
}

// A periodic axis must hold a whole stencil twice over (a site must not see itself).
void check_periodic_extent(const Scenario& s, const Neighbourhood& stencil) {
  const bool periodic_x = s.lattice().text("boundary_x") == "periodic";
  const bool periodic_y = s.lattice().text("boundary_y") == "periodic";
  const int needed = 2 * stencil.reach() + 1;
  const bool short_x = periodic_x && s.lattice().integer("width") < needed;
  const bool short_y = periodic_y && s.lattice().integer("height") < needed;
  if (short_x || short_y) {
    throw s.lattice().error(short_x ? "width" : "height",
                            "a periodic axis must be at least " + std::to_string(needed) +
                                " sites for the " + stencil.description() + " neighbourhood");
  }
}

}  // namespace

void build_cpm_state(const Scenario& s, SimulationParts& parts) {
  std::vector<CellKind> kinds{{"medium", 0.0}};
  for (const NamedObject& k : s.kinds()) {
    kinds.push_back({k.values.text("name"), k.values.real("target_area")});
  }
  const int width = static_cast<int>(s.lattice().integer("width"));
  const int height = static_cast<int>(s.lattice().integer("height"));
  const bool periodic_x = s.lattice().text("boundary_x") == "periodic";
  const bool periodic_y = s.lattice().text("boundary_y") == "periodic";
  Lattice lattice(width, height, periodic_x ? Boundary::kPeriodic : Boundary::kWall,
                  periodic_y ? Boundary::kPeriodic : Boundary::kWall, kLatticeHalo);
  lattice.set_spacing_um(s.lattice().real("spacing"));
  CellRegistry cells(kinds, periodic_x ? width : 0, periodic_y ? height : 0);

  const Neighbourhood perimeter = perimeter_stencil_of(s);
  check_periodic_extent(s, perimeter);
  check_periodic_extent(s, copy_stencil_of(s));
  parts.state.emplace(std::move(lattice), std::move(cells), perimeter);
}

void add_cpm_constraints(const Scenario& s, SimulationParts& parts) {
  const Lattice& lattice = parts.state->lattice();
  const std::string connectivity = s.cpm().text("connectivity");
  if (connectivity != "none") {
    parts.hamiltonian.add_constraint(std::make_unique<ConnectivityConstraint>(
        connectivity == "moore" ? Connectivity::kMoore : Connectivity::kVonNeumann, lattice));
  }
  if (const auto border = s.cpm().integer("frozen_border"); border > 0) {
    // The frozen sites are the `border` outermost rows and columns on each side.
    if (2 * border >= std::min<std::int64_t>(lattice.width(), lattice.height())) {
      throw s.cpm().error("frozen_border",
                          fmt::format("'cpm.frozen_border' = {} sites leaves no free site on a "
                                      "{}×{} lattice (at most {})",
                                      border, lattice.width(), lattice.height(),
                                      (std::min(lattice.width(), lattice.height()) - 1) / 2));
    }
    parts.hamiltonian.add_constraint(
        std::make_unique<FrozenBorderConstraint>(static_cast<int>(border), lattice));
  }
}

void add_cpm_sweep(const Scenario& s, SimulationParts& parts, Simulation& simulation) {
  const SamplerKind sampler =
      s.simulation().text("sampler") == "plain" ? SamplerKind::kPlain : SamplerKind::kBoundary;
  parts.add_phase(PhaseStage::kSweep,
                  std::make_unique<CpmSweep>(
                      make_sampler(sampler, simulation.state().lattice(), copy_stencil_of(s)),
                      s.cpm().real("temperature")));
}

void add_energy_terms(const Scenario& s, SimulationParts& parts) {
  for (HamiltonianParts& part : energy_parts(s, parts.term_context())) {
    parts.hamiltonian.add(std::move(part));
  }
}

void set_yield_energy(const Scenario& s, SimulationParts& parts) {
  parts.hamiltonian.set_yield(
      find_yield(s.yield()->type)->make(s.yield()->values, parts.term_context()));
}

void apply_initialisers(const Scenario& s, SimulationParts& parts) {
  for (std::size_t i = 0; i < s.init().size(); ++i) {
    RandomStream random(s.seed(), stream_number(StreamId::kInitialiser), i);
    find_initialiser(s.init()[i].type)
        ->apply(s.init()[i].values, *parts.state, random, s.directory);
  }
  // A CPM without cells has nothing to simulate (e.g. a target area larger than the lattice
  // or a density that rounds to no cell).
  const CellRegistry& cells = parts.state->cells();
  bool any_cell = false;
  for (CellId c = 1; c < cells.cell_count() && !any_cell; ++c) any_cell = cells.area(c) > 0;
  if (!any_cell) {
    if (s.init().empty()) {
      throw s.lattice().error("width", "the scenario places no cell: add an [[init]] table");
    }
    throw s.init().back().values.error(
        "type",
        "the [[init]] tables placed no cell (check their count, density, area or "
        "image)");
  }
}

}  // namespace cellmatrix
