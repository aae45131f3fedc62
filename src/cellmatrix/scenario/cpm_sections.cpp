// The build hooks of the CPM's sections (cpm_sections.hpp).
#include "cellmatrix/scenario/cpm_sections.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "cellmatrix/core/memory_budget.hpp"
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

// Bytes per site, measured on the 300² network (peak RSS over the binary's own ≈ 6 MB): the
// CPM state, sampler and site fields ≈ 60; the substrate with multigrid or Jacobi-PCG ≈ 400,
// with the direct solver ≈ 3600 (its factor grows as n·log n, scaled from 90 000 sites). Each
// chemical field ≈ 24 (values and scratch). Rounded up, so the estimate errs on the safe side.
constexpr double kCpmBytesPerSite = 64;
constexpr double kIterativeSubstrateBytesPerSite = 500;
constexpr double kDirectSubstrateBytesPerSite = 4000;
constexpr double kFieldBytesPerSite = 32;

struct MemoryPart {
  double bytes;
  std::string what;
  const ParamValues* values;  // the table and key to name when this part is the largest
  std::string key;
};

// The frames' image (and its legend, PNG buffer) for the [output] shorthand and [[outputs]]
// tables of type frames: 3 bytes a pixel, about twice over.
double frame_bytes(const Scenario& s, double sites, const ParamValues*& values) {
  double largest = 0;
  auto consider = [&](const ParamValues& v, bool on) {
    if (!on || !v.has("pixels_per_site")) return;
    const double pps = static_cast<double>(v.integer("pixels_per_site"));
    const double bytes = 2.0 * 3.0 * sites * pps * pps;
    if (bytes > largest) {
      largest = bytes;
      values = &v;
    }
  };
  consider(s.output(), s.output().integer("frame_every") > 0);
  for (const NamedObject& o : s.outputs()) consider(o.values, o.type == "frames");
  return largest;
}

// Refuses a scenario whose lattice, substrate, fields or frames would not fit in the memory
// budget (core/memory_budget.hpp), before anything is allocated.
void check_memory_needed(const Scenario& s) {
  const std::uint64_t budget = memory_budget_bytes();
  if (budget == 0) return;
  const double sites = static_cast<double>(s.lattice().integer("width")) *
                       static_cast<double>(s.lattice().integer("height"));
  std::vector<MemoryPart> parts;
  parts.push_back({kCpmBytesPerSite * sites, "lattice", &s.lattice(), "width"});
  if (const ParamValues* substrate = s.substrate()) {
    const bool direct = substrate->text("solver") == "direct";
    const double growth = std::max(1.0, std::log2(sites) / std::log2(90000.0));
    parts.push_back(
        {(direct ? kDirectSubstrateBytesPerSite * growth : kIterativeSubstrateBytesPerSite) * sites,
         "substrate (" + substrate->text("solver") + " solver)", substrate, "solver"});
  }
  if (!s.fields().empty()) {
    parts.push_back({kFieldBytesPerSite * sites * static_cast<double>(s.fields().size()),
                     "chemical fields", &s.fields().front().values, "diffusion"});
  }
  const ParamValues* frames = nullptr;
  if (const double bytes = frame_bytes(s, sites, frames); bytes > 0) {
    parts.push_back({bytes, "frames", frames, "pixels_per_site"});
  }
  double total = 0;
  const MemoryPart* largest = &parts.front();
  for (const MemoryPart& p : parts) {
    total += p.bytes;
    if (p.bytes > largest->bytes) largest = &p;
  }
  if (total <= static_cast<double>(budget)) return;
  std::string breakdown;
  for (const MemoryPart& p : parts) {
    breakdown += (breakdown.empty() ? "" : ", ") + p.what + " " + format_bytes(p.bytes);
  }
  throw largest->values->error(
      largest->key,
      fmt::format("the run needs about {} of memory on its {}×{} lattice ({}), more than the {} "
                  "it may use; '{}.{}' is the largest part (a smaller lattice, "
                  "pixels_per_site or an iterative solver needs less; --max-memory sets the "
                  "budget)",
                  format_bytes(total), s.lattice().integer("width"), s.lattice().integer("height"),
                  breakdown, format_bytes(budget), largest->values->path(), largest->key));
}

}  // namespace

void build_cpm_state(const Scenario& s, SimulationParts& parts) {
  check_memory_needed(s);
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
