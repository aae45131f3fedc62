// From a validated Scenario: the resolved scenario (every default filled in, the run folder's
// scenario.toml) and the Simulation built from the registries.
#include <filesystem>
#include <map>
#include <utility>

#include "cellmatrix/analysis/metrics_observer.hpp"
#include "cellmatrix/core/stream_ids.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/coupling/adhesion_phases.hpp"
#include "cellmatrix/coupling/mechanics_phases.hpp"
#include "cellmatrix/cpm/terms/connectivity_constraint.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/init/initialiser.hpp"
#include "cellmatrix/scenario/adhesions_section.hpp"
#include "cellmatrix/scenario/fields_section.hpp"
#include "cellmatrix/scenario/outputs_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/section_registry.hpp"
#include "cellmatrix/scenario/substrate_section.hpp"
#include "cellmatrix/traction/register_traction.hpp"

namespace cellmatrix {
namespace {

// Every stencil a scenario can ask for fits this halo (discs up to r = 10).
constexpr int kLatticeHalo = 10;

// output.field_vti_every writes a cell_id array beside the fields; a field of that name would
// clash with it (an [[outputs]] field_vti table has the same check in the output registry,
// reported at its own `type` key).
void check_field_vti_names(const Scenario& s) {
  if (s.output().integer("field_vti_every") <= 0) return;
  for (const NamedObject& f : s.fields()) {
    if (f.name == "cell_id") {
      throw s.output().error("field_vti_every",
                             "'output.field_vti_every': a field named 'cell_id' clashes with "
                             "the cell id array of fields/*.vti");
    }
  }
}

}  // namespace

toml::table Scenario::resolved() const {
  toml::table root;
  for (const SectionEntry& section : section_registry()) {
    const std::vector<NamedObject>& found = objects(section.name);
    if (found.empty()) continue;
    switch (section.shape) {
      case SectionShape::kSingle:
        root.insert(section.name, resolved_table(section, found.front()));
        break;
      case SectionShape::kArray: {
        toml::array tables;
        for (const NamedObject& o : found) tables.push_back(resolved_table(section, o));
        root.insert(section.name, std::move(tables));
        break;
      }
      case SectionShape::kNamedTables: {
        toml::table tables;
        for (const NamedObject& o : found) tables.insert(o.name, resolved_table(section, o));
        root.insert(section.name, std::move(tables));
        break;
      }
    }
  }
  return root;
}

std::vector<HamiltonianParts> energy_parts(const Scenario& s, const TermContext& context) {
  std::vector<HamiltonianParts> parts;
  for (const NamedObject& e : s.energy()) {
    parts.push_back(find_energy_term(e.type)->make(e.values, context));
  }
  return parts;
}

double seconds_per_mcs(const Scenario& scenario) {
  if (const double given = scenario.simulation().real("seconds_per_mcs"); given > 0) return given;
  if (scenario.adhesions()) return scenario.adhesions()->real("fa_time");
  double field_time = 0.0;
  for (const NamedObject& f : scenario.fields()) {
    field_time = std::max(field_time, f.values.real("time_step") *
                                          static_cast<double>(f.values.integer("steps_per_mcs")));
  }
  return field_time;
}

Simulation build_simulation(const Scenario& s) {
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

  // A cell's perimeter counts unlike pairs at the adhesion neighbourhood (Moore without one).
  Neighbourhood perimeter = Neighbourhood::of_order(2);
  for (const NamedObject& e : s.energy()) {
    if (e.type == "adhesion") perimeter = neighbourhood_from(e.values);
  }
  const Neighbourhood copy_stencil =
      Neighbourhood::of_order(static_cast<int>(s.cpm().integer("copy_neighbourhood")));
  for (const Neighbourhood* stencil : {&std::as_const(perimeter), &copy_stencil}) {
    const int needed = 2 * stencil->reach() + 1;
    if ((periodic_x && width < needed) || (periodic_y && height < needed)) {
      throw s.lattice().error(periodic_x && width < needed ? "width" : "height",
                              "a periodic axis must be at least " + std::to_string(needed) +
                                  " sites for the " + stencil->description() + " neighbourhood");
    }
  }
  CpmState state(std::move(lattice), std::move(cells), perimeter);

  auto fields = std::make_unique<FieldRegistry>();
  // The substrate comes first: it creates the fields (strain, stress) that terms read.
  std::unique_ptr<Substrate> substrate;
  if (s.substrate()) {
    if (periodic_x || periodic_y) {
      throw s.lattice().error(periodic_x ? "boundary_x" : "boundary_y",
                              "a substrate needs walls: the FEM mesh is not periodic");
    }
    substrate = build_substrate(*s.substrate(), state.lattice(), s.directory, *fields);
  }
  // Focal adhesions next: they create the "adhesion_size" field the yield energy reads.
  std::unique_ptr<FocalAdhesionModel> adhesions;
  std::unique_ptr<AdhesionCopyListener> adhesion_listener;
  if (s.adhesions()) {
    SiteField<double>& size = add_adhesion_fields(*fields, LatticeGeometry(state.lattice()));
    const ElasticProblem& problem = substrate->problem();
    const std::vector<double> diagonal =
        stiffness_diagonal(problem, unit_element_stiffness(problem.poisson_ratio));
    adhesions = std::make_unique<FocalAdhesionModel>(adhesion_params_from(*s.adhesions()),
                                                     state.lattice(), size, diagonal);
    adhesion_listener = std::make_unique<AdhesionCopyListener>(*adhesions);
  }
  // Chemical fields before the terms that read them.
  std::vector<std::unique_ptr<FieldPhase>> field_phases;
  for (const NamedObject& f : s.fields()) {
    field_phases.push_back(build_field(f.name, f.values, state, *fields));
  }
  check_field_vti_names(s);
  Hamiltonian hamiltonian;
  if (adhesion_listener) hamiltonian.add_copy_listener(*adhesion_listener);
  for (HamiltonianParts& part : energy_parts(s, {state.lattice(), state.cells(), *fields})) {
    hamiltonian.add(std::move(part));
  }
  if (s.yield()) {
    hamiltonian.set_yield(find_yield(s.yield()->type)
                              ->make(s.yield()->values, {state.lattice(), state.cells(), *fields}));
  }
  const std::string connectivity = s.cpm().text("connectivity");
  if (connectivity != "none") {
    hamiltonian.add_constraint(std::make_unique<ConnectivityConstraint>(
        connectivity == "moore" ? Connectivity::kMoore : Connectivity::kVonNeumann,
        state.lattice()));
  }
  if (const auto border = s.cpm().integer("frozen_border"); border > 0) {
    hamiltonian.add_constraint(
        std::make_unique<FrozenBorderConstraint>(static_cast<int>(border), state.lattice()));
  }

  for (std::size_t i = 0; i < s.init().size(); ++i) {
    RandomStream random(s.seed(), stream_number(StreamId::kInitialiser), i);
    find_initialiser(s.init()[i].type)->apply(s.init()[i].values, state, random, s.directory);
  }

  Simulation simulation(std::move(state), std::move(fields), std::move(hamiltonian), s.seed());
  if (substrate && adhesions) {
    Substrate& pulled = simulation.set_substrate(std::move(substrate));
    FocalAdhesionModel& model = simulation.set_adhesions(std::move(adhesions));
    simulation.own(std::move(adhesion_listener));
    RandomStream seeding(s.seed(), stream_number(StreamId::kAdhesion), ~std::uint64_t{0});
    model.initialise(simulation.state(), seeding);
    auto& stall = simulation.own(
        std::make_unique<std::vector<Vec2>>(traction_node_count(simulation.state().lattice())));
    const TractionContext context{simulation.state().lattice(),
                                  simulation.state().lattice().spacing_m(),
                                  &simulation.hamiltonian()};
    // Per MCS (model-spec §5): stall forces → force build-up and cluster growth over t_FA →
    // solve with the built-up forces → strains and stresses → CPM sweep with the yield →
    // re-seed nascent adhesions.
    const double stall_reinforcement = s.adhesions()->real("stall_reinforcement");
    const StallReinforcement reinforcement{
        stall_reinforcement, s.adhesions()->real("stall_stress_half"),
        stall_reinforcement > 0.0 ? &simulation.fields().read<double>("hydrostatic_stress")
                                  : nullptr};
    simulation.add_phase(std::make_unique<StallForcePhase>(
        find_traction(s.traction()->type)->make(s.traction()->values, context), stall,
        reinforcement));
    simulation.add_phase(std::make_unique<AdhesionGrowthPhase>(model, stall, pulled));
    simulation.add_phase(std::make_unique<SubstrateSolvePhase>(pulled));
    simulation.add_phase(std::make_unique<StrainPhase>(pulled));
  } else if (substrate) {
    Substrate& pulled = simulation.set_substrate(std::move(substrate));
    if (s.traction()) {
      // Per MCS (§2.4.3): traction from the current cells → solve → strains → CPM sweep.
      const TractionContext context{simulation.state().lattice(),
                                    simulation.state().lattice().spacing_m(),
                                    &simulation.hamiltonian()};
      simulation.add_phase(std::make_unique<TractionPhase>(
          find_traction(s.traction()->type)->make(s.traction()->values, context), pulled));
      simulation.add_phase(std::make_unique<SubstrateSolvePhase>(pulled));
      simulation.add_phase(std::make_unique<StrainPhase>(pulled));
    } else {
      // Without traction the load (a stretch, or none) never changes: solve once.
      pulled.solve();
      pulled.update_fields();
    }
  }
  const SamplerKind sampler =
      s.simulation().text("sampler") == "plain" ? SamplerKind::kPlain : SamplerKind::kBoundary;
  for (auto& phase : field_phases) simulation.add_phase(std::move(phase));
  simulation.add_phase(
      std::make_unique<CpmSweep>(make_sampler(sampler, simulation.state().lattice(), copy_stencil),
                                 s.cpm().real("temperature")));
  if (FocalAdhesionModel* model = simulation.adhesions()) {
    simulation.add_phase(std::make_unique<AdhesionReseedPhase>(*model));
  }
  check_outputs(simulation, s);
  return simulation;
}

}  // namespace cellmatrix
