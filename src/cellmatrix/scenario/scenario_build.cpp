// From a validated Scenario: the resolved scenario (every default filled in, the run folder's
// scenario.toml) and the Simulation built by the sections' hooks (simulation_parts.hpp).
#include <algorithm>
#include <utility>

#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/scenario/outputs_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/section_registry.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"

namespace cellmatrix {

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
  const std::vector<SectionEntry>& sections = section_registry();
  const auto present = [&](const SectionEntry& section) {
    return !s.objects(section.name).empty();
  };
  SimulationParts parts;
  for (std::size_t stage = 0; stage < kBuildStages; ++stage) {
    for (const SectionEntry& section : sections) {
      if (section.build && static_cast<std::size_t>(section.build_stage) == stage &&
          present(section)) {
        section.build(s, parts);
      }
    }
  }
  Simulation simulation(std::move(*parts.state), std::move(parts.fields),
                        std::move(parts.hamiltonian), s.seed());
  for (const SectionEntry& section : sections) {
    if (section.wire && present(section)) section.wire(s, parts, simulation);
  }
  for (auto& stage : parts.schedule) {
    for (auto& phase : stage) simulation.add_phase(std::move(phase));
  }
  // Outputs are checked against the whole built simulation (its phases and fields).
  check_outputs(simulation, s);
  return simulation;
}

}  // namespace cellmatrix
