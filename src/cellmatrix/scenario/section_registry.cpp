// The section registry (section_registry.hpp).
#include "cellmatrix/scenario/section_registry.hpp"

#include <utility>

#include "cellmatrix/analysis/output_registry.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/init/initialiser.hpp"
#include "cellmatrix/scenario/adhesions_section.hpp"
#include "cellmatrix/scenario/cpm_sections.hpp"
#include "cellmatrix/scenario/expected_section.hpp"
#include "cellmatrix/scenario/fields_section.hpp"
#include "cellmatrix/scenario/proliferation_section.hpp"
#include "cellmatrix/scenario/scenario_specs.hpp"
#include "cellmatrix/scenario/substrate_section.hpp"
#include "cellmatrix/scenario/traction_section.hpp"
#include "cellmatrix/traction/register_traction.hpp"

namespace cellmatrix {
namespace {

// The specs of a module registry's factories (every factory has a `spec`).
template <typename Registry>
std::function<std::vector<const ObjectSpec*>()> specs_of(const Registry& (*registry)()) {
  return [registry] {
    std::vector<const ObjectSpec*> specs;
    for (const auto& factory : registry()) specs.push_back(&factory.spec);
    return specs;
  };
}

std::function<std::vector<const ObjectSpec*>()> one_spec(const ObjectSpec& (*spec)()) {
  return [spec] { return std::vector<const ObjectSpec*>{&spec()}; };
}

std::function<std::vector<const ObjectSpec*>()> fixed_spec(const char* section) {
  return [section] { return std::vector<const ObjectSpec*>{&fixed_section_specs().at(section)}; };
}

SectionEntry section(std::string name, SectionShape shape = SectionShape::kSingle,
                     SectionTyping typing = SectionTyping::kUntyped) {
  SectionEntry entry;
  entry.name = std::move(name);
  entry.shape = shape;
  entry.typing = typing;
  return entry;
}

SectionEntry fixed_section(const char* name) {
  SectionEntry entry = section(name);
  entry.specs = fixed_spec(name);
  entry.read_when_absent = true;
  return entry;
}

// [[kinds]]: a name that is free and given once (the medium is kind 0 and implicit).
void check_kind_names(const std::vector<const toml::table*>&,
                      const std::vector<NamedObject>& kinds) {
  for (std::size_t i = 0; i < kinds.size(); ++i) {
    const ParamValues& kind = kinds[i].values;
    const std::string name = kind.text("name");
    if (name == "medium" || name.empty() || name.find(':') != std::string::npos) {
      throw kind.error("name", "kind name '" + name + "' is reserved or invalid (no ':' allowed)");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (kinds[j].values.text("name") == name) {
        throw kind.error("name", "kind '" + name + "' is defined twice");
      }
    }
  }
}

// [[outputs]]: each type at most once (two would write the same files).
void check_output_types(const std::vector<const toml::table*>&,
                        const std::vector<NamedObject>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (outputs[j].type == outputs[i].type) {
        throw outputs[i].values.error(
            "type", "'outputs." + outputs[i].name + ".type': a second output of type '" +
                        outputs[i].type + "' (outputs." + outputs[j].name +
                        " has it; they would write the same files)");
      }
    }
  }
}

std::vector<SectionEntry> make_registry() {
  std::vector<SectionEntry> entries;
  entries.push_back(fixed_section("simulation"));  // read by the others' hooks

  SectionEntry lattice = fixed_section("lattice");
  lattice.build_stage = BuildStage::kState;
  lattice.build = build_cpm_state;  // with the [[kinds]]
  entries.push_back(std::move(lattice));

  SectionEntry cpm = fixed_section("cpm");
  cpm.build_stage = BuildStage::kHamiltonian;
  cpm.build = add_cpm_constraints;
  cpm.wire = add_cpm_sweep;
  entries.push_back(std::move(cpm));

  SectionEntry kinds = section("kinds", SectionShape::kArray);
  kinds.specs = one_spec(kind_spec);
  kinds.check = check_kind_names;
  entries.push_back(std::move(kinds));

  SectionEntry energy =
      section("energy", SectionShape::kNamedTables, SectionTyping::kTypeDefaultsName);
  energy.specs = specs_of(energy_term_registry);
  energy.build_stage = BuildStage::kHamiltonian;
  energy.build = add_energy_terms;
  entries.push_back(std::move(energy));

  SectionEntry init = section("init", SectionShape::kArray, SectionTyping::kTypeRequired);
  init.describe_note = "(applied in order)";
  init.specs = specs_of(initialiser_registry);
  init.build_stage = BuildStage::kInitialState;
  init.build = apply_initialisers;
  entries.push_back(std::move(init));

  SectionEntry substrate = section("substrate");
  substrate.describe_note = "(the FEM substrate, ch. 2–4)";
  substrate.specs = one_spec(substrate_spec);
  substrate.check = [](const std::vector<const toml::table*>& tables,
                       const std::vector<NamedObject>& objects) {
    check_solver_keys(*tables.front(), objects.front().values);
    check_stretch_keys(*tables.front(), objects.front().values);
    check_material_keys(*tables.front(), objects.front().values);
  };
  substrate.resolve = [](const NamedObject& o) { return resolved_substrate(o.values); };
  substrate.build = add_substrate;
  substrate.wire = attach_substrate;
  entries.push_back(std::move(substrate));

  SectionEntry adhesions = section("adhesions");
  adhesions.describe_note = "(focal adhesions, ch. 4)";
  adhesions.specs = one_spec(adhesions_spec);
  adhesions.needs = {"substrate", "traction"};
  adhesions.needs_reason = "[adhesions] needs a [substrate] and a [traction] (the stall forces)";
  adhesions.build = add_adhesions;
  adhesions.wire = attach_adhesions;
  entries.push_back(std::move(adhesions));

  SectionEntry fields = section("fields", SectionShape::kNamedTables);
  fields.describe_note = "(one table per chemical field, ch. 6)";
  fields.specs = one_spec(field_spec);
  fields.build = add_fields;
  entries.push_back(std::move(fields));

  SectionEntry traction = section("traction", SectionShape::kSingle, SectionTyping::kTypeRequired);
  traction.describe_note = "(cell traction on the substrate)";
  traction.specs = specs_of(traction_registry);
  traction.needs = {"substrate"};
  traction.needs_reason = "[traction] needs a [substrate] to pull on";
  traction.wire = add_traction_phases;
  entries.push_back(std::move(traction));

  SectionEntry yield = section("yield", SectionShape::kSingle, SectionTyping::kTypeRequired);
  yield.describe_note = "(the yield energy Y of eq. 4.1)";
  yield.specs = specs_of(yield_registry);
  yield.build_stage = BuildStage::kHamiltonian;
  yield.build = set_yield_energy;
  entries.push_back(std::move(yield));

  SectionEntry proliferation = section("proliferation");
  proliferation.describe_note = "(growth and division, issue 17)";
  proliferation.specs = one_spec(proliferation_spec);
  proliferation.wire = add_proliferation;
  entries.push_back(std::move(proliferation));

  entries.push_back(fixed_section("output"));

  SectionEntry outputs = section("outputs", SectionShape::kArray, SectionTyping::kTypeRequired);
  outputs.describe_note = "(beyond the [output] shorthand; each type once)";
  outputs.specs = specs_of(output_registry);
  outputs.check = check_output_types;
  entries.push_back(std::move(outputs));

  SectionEntry expected = section("expected", SectionShape::kArray);
  expected.describe_note = "(thesis ranges drawn in `cellmatrix report`; no effect on the run)";
  expected.specs = one_spec(expected_spec);
  expected.check = [](const std::vector<const toml::table*>&,
                      const std::vector<NamedObject>& objects) { check_expected(objects); };
  entries.push_back(std::move(expected));
  return entries;
}

}  // namespace

const std::vector<SectionEntry>& section_registry() {
  static const std::vector<SectionEntry> entries = make_registry();
  return entries;
}

const SectionEntry* find_section(const std::string& name) {
  for (const SectionEntry& entry : section_registry()) {
    if (entry.name == name) return &entry;
  }
  return nullptr;
}

const std::vector<std::string>& ignored_top_level_keys() {
  static const std::vector<std::string> keys = {"provenance"};
  return keys;
}

toml::table resolved_table(const SectionEntry& section, const NamedObject& object) {
  if (section.resolve) return section.resolve(object);
  toml::table table = object.values.table();
  if (section.typing != SectionTyping::kUntyped) table.insert_or_assign("type", object.type);
  return table;
}

}  // namespace cellmatrix
