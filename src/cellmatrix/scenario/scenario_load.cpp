// Reading a scenario: TOML (a file or text, with --set overrides) → the validated Scenario,
// section by section against the specs of the fixed sections and the registries.
#include <filesystem>
#include <map>
#include <utility>

#include "cellmatrix/analysis/output_registry.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/init/initialiser.hpp"
#include "cellmatrix/scenario/adhesions_section.hpp"
#include "cellmatrix/scenario/fields_section.hpp"
#include "cellmatrix/scenario/nodal_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/scenario_specs.hpp"
#include "cellmatrix/scenario/substrate_section.hpp"
#include "cellmatrix/traction/register_traction.hpp"

namespace cellmatrix {
namespace {

const std::vector<std::string> kTopLevel = {
    "simulation", "lattice",   "cpm",      "kinds", "energy",    "init",   "output",
    "outputs",    "substrate", "traction", "yield", "adhesions", "fields", "provenance"};

// Values given with --set come from a one-line snippet: they have no meaningful line.

int line_of(const toml::node& node) {
  const auto& path = node.source().path;
  if (path && *path == kOverrideFile) return 0;
  return node.source().begin.line > 0 ? static_cast<int>(node.source().begin.line) : 0;
}
std::string file_of(const toml::node& node, const std::string& file) {
  const auto& path = node.source().path;
  return (path && *path == kOverrideFile) ? std::string(kOverrideFile) : file;
}

toml::table section_table(const toml::table& root, const std::string& key,
                          const std::string& file) {
  const toml::node* node = root.get(key);
  if (node == nullptr) return {};
  const toml::table* table = node->as_table();
  if (table == nullptr) {
    throw InputError(file_of(*node, file), line_of(*node), key, "'" + key + "' must be a table");
  }
  return *table;  // lines are lost in a copy, so validation reads the original below
}

ParamValues validate_section(const toml::table& root, const std::string& key,
                             const std::string& file) {
  if (const toml::node* node = root.get(key)) {
    if (const toml::table* table = node->as_table()) {
      return validate_object(*table, fixed_section_specs().at(key), file, key, {});
    }
    section_table(root, key, file);  // throws the type error
  }
  return validate_object(toml::table{}, fixed_section_specs().at(key), file, key, {});
}

const toml::array* array_of_tables(const toml::table& root, const std::string& key,
                                   const std::string& file) {
  const toml::node* node = root.get(key);
  if (node == nullptr) return nullptr;
  const toml::array* array = node->as_array();
  if (array == nullptr || !array->is_array_of_tables()) {
    throw InputError(file_of(*node, file), line_of(*node), key,
                     "'" + key + "' must be an array of tables ([[" + key + "]])");
  }
  return array;
}

std::string type_of(const toml::table& table, const std::string& path, const std::string& def,
                    const std::string& file, const std::vector<std::string>& known) {
  const toml::node* node = table.get("type");
  std::string type = def;
  if (node != nullptr) {
    if (!node->is_string()) {
      throw InputError(file_of(*node, file), line_of(*node), path + ".type",
                       "'" + path + ".type' must be a string");
    }
    type = **node->as_string();
  }
  if (std::find(known.begin(), known.end(), type) == known.end()) {
    std::string message = "unknown type '" + type + "' in '" + path + "'";
    if (auto near = closest_match(type, known)) message += " (did you mean '" + *near + "'?)";
    const toml::node& where = node ? *node : static_cast<const toml::node&>(table);
    throw InputError(file_of(where, file), line_of(where), path + ".type", message);
  }
  return type;
}

Scenario validate_root(const toml::table& root, const std::string& file,
                       const std::string& directory) {
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(kTopLevel.begin(), kTopLevel.end(), name) != kTopLevel.end()) continue;
    std::string message = "unknown section '" + name + "'";
    if (auto near = closest_match(name, kTopLevel)) message += " (did you mean '" + *near + "'?)";
    throw InputError(file_of(node, file), line_of(node), name, message);
  }
  // Typos first: unknown keys and bad values anywhere in the fixed sections are reported before
  // a missing required key, which is often only a consequence of the typo.
  for (const char* section : {"simulation", "lattice", "cpm", "output"}) {
    if (const toml::node* node = root.get(section); node && node->is_table()) {
      check_keys_and_values(*node->as_table(), fixed_section_specs().at(section), file, section,
                            {});
    }
  }
  Scenario s{file,
             directory,
             validate_section(root, "simulation", file),
             validate_section(root, "lattice", file),
             validate_section(root, "cpm", file),
             validate_section(root, "output", file),
             {},
             {},
             {},
             std::nullopt,
             std::nullopt,
             std::nullopt,
             std::nullopt,
             {},
             {}};
  if (const toml::array* kinds = array_of_tables(root, "kinds", file)) {
    for (std::size_t i = 0; i < kinds->size(); ++i) {
      const std::string path = "kinds." + std::to_string(i);
      s.kinds.push_back(validate_object(*(*kinds)[i].as_table(), kind_spec(), file, path, {}));
      const std::string name = s.kinds.back().text("name");
      if (name == "medium" || name.empty() || name.find(':') != std::string::npos) {
        throw s.kinds.back().error(
            "name", "kind name '" + name + "' is reserved or invalid (no ':' allowed)");
      }
      for (std::size_t j = 0; j + 1 < s.kinds.size(); ++j) {
        if (s.kinds[j].text("name") == name) {
          throw s.kinds.back().error("name", "kind '" + name + "' is defined twice");
        }
      }
    }
  }
  std::vector<std::string> term_types;
  for (const auto& f : energy_term_registry()) term_types.push_back(f.spec.type);
  if (const toml::node* energy = root.get("energy")) {
    const toml::table* table = energy->as_table();
    if (table == nullptr) {
      throw InputError(file_of(*energy, file), line_of(*energy), "energy",
                       "'energy' must be a table of [energy.NAME] tables");
    }
    for (const auto& [key, node] : *table) {
      const std::string name(key.str());
      const std::string path = "energy." + name;
      const toml::table* term = node.as_table();
      if (term == nullptr) {
        throw InputError(file_of(node, file), line_of(node), path,
                         "'" + path + "' must be a table");
      }
      const std::string type = type_of(*term, path, name, file, term_types);
      s.energy.push_back(
          {name, type, validate_object(*term, find_energy_term(type)->spec, file, path)});
    }
  }
  if (const toml::node* node = root.get("substrate")) {
    if (!node->is_table()) {
      throw InputError(file_of(*node, file), line_of(*node), "substrate",
                       "'substrate' must be a table");
    }
    s.substrate = validate_object(*node->as_table(), substrate_spec(), file, "substrate", {});
    check_solver_keys(*node->as_table(), *s.substrate);
  }
  if (const toml::node* node = root.get("traction")) {
    if (!node->is_table()) {
      throw InputError(file_of(*node, file), line_of(*node), "traction",
                       "'traction' must be a table");
    }
    std::vector<std::string> traction_types;
    for (const auto& f : traction_registry()) traction_types.push_back(f.spec.type);
    const std::string type = type_of(*node->as_table(), "traction", "", file, traction_types);
    s.traction = NamedObject{
        "traction", type,
        validate_object(*node->as_table(), find_traction(type)->spec, file, "traction")};
    if (!s.substrate) {
      throw InputError(file_of(*node, file), line_of(*node), "traction",
                       "[traction] needs a [substrate] to pull on");
    }
  }
  if (const toml::node* node = root.get("fields")) {
    const toml::table* table = node->as_table();
    if (table == nullptr) {
      throw InputError(file_of(*node, file), line_of(*node), "fields",
                       "'fields' must be a table of [fields.NAME] tables");
    }
    for (const auto& [key, child] : *table) {
      const std::string name(key.str());
      const std::string path = "fields." + name;
      if (!child.is_table()) {
        throw InputError(file_of(child, file), line_of(child), path,
                         "'" + path + "' must be a table");
      }
      s.fields.push_back(
          {name, "field", validate_object(*child.as_table(), field_spec(), file, path, {})});
    }
  }
  if (const toml::node* node = root.get("adhesions")) {
    if (!node->is_table()) {
      throw InputError(file_of(*node, file), line_of(*node), "adhesions",
                       "'adhesions' must be a table");
    }
    s.adhesions = validate_object(*node->as_table(), adhesions_spec(), file, "adhesions", {});
    if (!s.substrate || !s.traction) {
      throw InputError(file_of(*node, file), line_of(*node), "adhesions",
                       "[adhesions] needs a [substrate] and a [traction] (the stall forces)");
    }
  }
  if (const toml::node* node = root.get("yield")) {
    if (!node->is_table()) {
      throw InputError(file_of(*node, file), line_of(*node), "yield", "'yield' must be a table");
    }
    std::vector<std::string> yield_types;
    for (const auto& f : yield_registry()) yield_types.push_back(f.spec.type);
    const std::string type = type_of(*node->as_table(), "yield", "", file, yield_types);
    s.yield = NamedObject{
        "yield", type, validate_object(*node->as_table(), find_yield(type)->spec, file, "yield")};
  }
  std::vector<std::string> output_types;
  for (const auto& f : output_registry()) output_types.push_back(f.spec.type);
  if (const toml::array* outputs = array_of_tables(root, "outputs", file)) {
    for (std::size_t i = 0; i < outputs->size(); ++i) {
      const std::string path = "outputs." + std::to_string(i);
      const toml::table& table = *(*outputs)[i].as_table();
      const std::string type = type_of(table, path, "", file, output_types);
      ParamValues values = validate_object(table, find_output(type)->spec, file, path);
      for (const NamedObject& earlier : s.outputs) {
        if (earlier.type == type) {
          throw values.error("type", "'" + path + ".type': a second output of type '" + type +
                                         "' (outputs." + earlier.name +
                                         " has it; they would write the same files)");
        }
      }
      s.outputs.push_back({std::to_string(i), type, std::move(values)});
    }
  }
  std::vector<std::string> init_types;
  for (const auto& f : initialiser_registry()) init_types.push_back(f.spec.type);
  if (const toml::array* inits = array_of_tables(root, "init", file)) {
    for (std::size_t i = 0; i < inits->size(); ++i) {
      const std::string path = "init." + std::to_string(i);
      const toml::table& table = *(*inits)[i].as_table();
      const std::string type = type_of(table, path, "", file, init_types);
      s.init.push_back({std::to_string(i), type,
                        validate_object(table, find_initialiser(type)->spec, file, path)});
    }
  }
  return s;
}

Scenario finish_loading(toml::table root, const std::string& file, const std::string& directory,
                        const ScenarioOptions& options) {
  for (const std::string& text : options.overrides) apply_override(root, parse_override(text));
  if (options.seed) {
    apply_override(root, {"simulation.seed", std::to_string(*options.seed)});
  }
  if (options.mcs) apply_override(root, {"simulation.mcs", std::to_string(*options.mcs)});
  return validate_root(root, file, directory);
}

}  // namespace

Scenario load_scenario(const std::string& path, const ScenarioOptions& options) {
  const std::string directory = std::filesystem::path(path).parent_path().string();
  return finish_loading(load_toml_file(path), path, directory.empty() ? "." : directory, options);
}

Scenario load_scenario_text(const std::string& text, const std::string& name,
                            const std::string& directory, const ScenarioOptions& options) {
  toml::table root;
  try {
    root = toml::parse(text, std::string_view(name));
  } catch (const toml::parse_error& e) {
    throw InputError(name, static_cast<int>(e.source().begin.line), "",
                     std::string(e.description()));
  }
  return finish_loading(std::move(root), name, directory, options);
}

}  // namespace cellmatrix
