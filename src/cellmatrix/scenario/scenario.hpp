// Scenario files: reading, validating and resolving a TOML scenario, and wiring a Simulation
// from the module registries.
//
// Layout (every key documented by `cellmatrix describe`):
//   [simulation]      seed, mcs, sampler
//   [lattice]         width, height (sites), spacing (µm), boundary_x, boundary_y
//   [cpm]             temperature, copy_neighbourhood, connectivity, frozen_border
//   [[kinds]]         name, target_area — one table per cell kind (the medium is implicit)
//   [energy.NAME]     one table per energy term; `type` (default NAME) picks the term
//   [[init]]          initialisers, applied in order; `type` picks one
//   [substrate]       the FEM substrate (scenario/substrate_section.hpp)
//   [traction]        cell traction on the substrate; `type` picks a model
//   [yield]           the yield energy Y of eq. 4.1 (focal adhesions); `type` picks one
//   [adhesions]       focal-adhesion dynamics (scenario/adhesions_section.hpp)
//   [fields.NAME]     chemical fields (scenario/fields_section.hpp)
//   [output]          cells_every, frame_every, vti_every, pixels_per_site, scale_bar_um
//   [[outputs]]       one table per output beyond the [output] shorthand; `type` picks one
//   [provenance]      written by cellmatrix into run folders; ignored on input
#pragma once

#include <toml++/toml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"

namespace cellmatrix {

struct NamedObject {
  std::string name;  // table name ([energy.NAME], [fields.NAME]), position ([[init]]) or the
                     // section's own name (a single section)
  std::string type;  // the `type` key of a typed section; empty otherwise
  ParamValues values;
};

// A validated scenario: every section read (scenario/section_registry.hpp lists them), by
// name. A single section has one object when present; an array or named-table section one
// object per table, in file order. The sections read with defaults when absent
// ([simulation], [lattice], [cpm], [output]) are always present.
struct Scenario {
  std::string file;       // as given on the command line; "<default>" for the built-in one
  std::string directory;  // for relative paths inside the scenario
  std::map<std::string, std::vector<NamedObject>> sections;

  // The objects of `section` (empty if the scenario has none).
  const std::vector<NamedObject>& objects(const std::string& section) const;
  // The object of the single section `section`, or nullptr if the scenario has none.
  const NamedObject* object(const std::string& section) const;
  // The values of a section read with defaults when absent (std::logic_error otherwise).
  const ParamValues& values(const std::string& section) const;
  // The values of an optional single section, or nullptr.
  const ParamValues* optional_values(const std::string& section) const;

  const ParamValues& simulation() const { return values("simulation"); }
  const ParamValues& lattice() const { return values("lattice"); }
  const ParamValues& cpm() const { return values("cpm"); }
  const ParamValues& output() const { return values("output"); }
  const ParamValues* substrate() const { return optional_values("substrate"); }
  const ParamValues* adhesions() const { return optional_values("adhesions"); }
  const NamedObject* traction() const { return object("traction"); }
  const NamedObject* yield() const { return object("yield"); }  // Y of eq. 4.1
  const std::vector<NamedObject>& kinds() const { return objects("kinds"); }
  const std::vector<NamedObject>& energy() const { return objects("energy"); }
  const std::vector<NamedObject>& init() const { return objects("init"); }
  const std::vector<NamedObject>& fields() const { return objects("fields"); }
  const std::vector<NamedObject>& outputs() const { return objects("outputs"); }

  std::uint64_t seed() const { return static_cast<std::uint64_t>(simulation().integer("seed")); }
  std::int64_t mcs() const { return simulation().integer("mcs"); }
  // Every section with all defaults filled in (the run folder's scenario.toml).
  toml::table resolved() const;
};

struct ScenarioOptions {
  std::vector<std::string> overrides;  // "--set KEY=VALUE" texts
  std::optional<std::uint64_t> seed;
  std::optional<std::int64_t> mcs;
};

// Reads and validates; throws InputError naming file, line and key on any problem.
Scenario load_scenario(const std::string& path, const ScenarioOptions& options = {});
Scenario load_scenario_text(const std::string& text, const std::string& name,
                            const std::string& directory, const ScenarioOptions& options = {});
// The same from a TOML table already built (the Python API's dicts): `name` stands for the file
// in errors; values have no lines unless the table carries source regions.
Scenario load_scenario_table(toml::table root, const std::string& name,
                             const std::string& directory, const ScenarioOptions& options = {});
// The built-in default scenario (scenarios/default.toml, compiled in).
const std::string& default_scenario_text();

// Builds the configured Simulation without observers (the CLI adds those). Semantic errors
// (an unknown kind name, a neighbourhood longer than a periodic axis) are InputErrors too.
Simulation build_simulation(const Scenario& scenario);

// The Hamiltonian's parts of the [energy.NAME] tables, in file order, all built before any is
// used (build_simulation, and the Python API when a term's parameter changes between MCS).
// InputError for values only a term's factory checks (an unknown kind, a missing field).
std::vector<HamiltonianParts> energy_parts(const Scenario& s, const TermContext& context);

// Physical time of one MCS in seconds (the time_s column of cells.csv, metrics.csv): the
// scenario's simulation.seconds_per_mcs if set, else t_FA when it has focal adhesions (ch. 4:
// 1 MCS = t_FA = 10 s), else the longest steps_per_mcs·time_step of its fields (ch. 6: 3 s),
// else 0 (no physical time scale; time_s is left empty).
double seconds_per_mcs(const Scenario& scenario);

}  // namespace cellmatrix
