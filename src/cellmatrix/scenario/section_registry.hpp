// The sections of a scenario file, as one list: what the loader reads (and in which shape),
// which specs a table follows, what a section needs, how it appears in the run folder's
// scenario.toml and in `cellmatrix describe`. A new section is its spec (beside its builder)
// plus one entry in section_registry(); the loader, resolved() and describe read only this
// list, and build_simulation runs the entries' build and wire hooks (simulation_parts.hpp says
// in which order).
#pragma once

#include <toml++/toml.h>

#include <functional>
#include <string>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/simulation_parts.hpp"

namespace cellmatrix {

enum class SectionShape {
  kSingle,       // [name]
  kArray,        // [[name]], one table per entry
  kNamedTables,  // [name.KEY], one table per key
};

// How a table of the section picks its spec.
enum class SectionTyping {
  kUntyped,           // one spec, no `type` key
  kTypeRequired,      // `type` picks one of the specs and must be given
  kTypeDefaultsName,  // `type` picks one; without it the table's name is the type ([energy.NAME])
};

struct SectionEntry {
  std::string name;
  SectionShape shape = SectionShape::kSingle;
  SectionTyping typing = SectionTyping::kUntyped;
  std::string describe_note;  // after the heading in `describe`, e.g. "(focal adhesions, ch. 4)"
  // The specs a table may follow: one for an untyped section, one per type otherwise.
  std::function<std::vector<const ObjectSpec*>()> specs;
  // Read with every default when absent, so always present in a Scenario.
  bool read_when_absent = false;
  // Sections this one needs, and why (the error when one is missing).
  std::vector<std::string> needs;
  std::string needs_reason;
  // Checks beyond the spec, once the section is read: `tables` are the raw tables in the
  // order of `objects`. Throws InputError.
  std::function<void(const std::vector<const toml::table*>& tables,
                     const std::vector<NamedObject>& objects)>
      check;
  // The table of one object in the resolved scenario; empty = its values (with `type` for a
  // typed section).
  std::function<toml::table(const NamedObject&)> resolve;
  // The section's part of the Simulation, run only when the scenario has the section: `build`
  // at `build_stage` before the Simulation exists, `wire` after (simulation_parts.hpp).
  // Either may throw InputError for what only building shows (an unknown kind name).
  BuildStage build_stage = BuildStage::kResources;
  std::function<void(const Scenario&, SimulationParts&)> build;
  std::function<void(const Scenario&, SimulationParts&, Simulation&)> wire;
};

// Every section, in the order of the resolved scenario.toml.
const std::vector<SectionEntry>& section_registry();
const SectionEntry* find_section(const std::string& name);

// Top-level keys that are not sections but are accepted: [provenance], which cellmatrix writes
// into run folders, is ignored on input.
const std::vector<std::string>& ignored_top_level_keys();

// The table of `object` in the resolved scenario, by its section's rule.
toml::table resolved_table(const SectionEntry& section, const NamedObject& object);

}  // namespace cellmatrix
