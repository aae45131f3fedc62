// Reading a scenario: TOML (a file or text, with --set overrides) → the validated Scenario,
// section by section against the specs of the fixed sections and the registries.
#include <algorithm>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/scenario_specs.hpp"
#include "cellmatrix/scenario/section_registry.hpp"

namespace cellmatrix {
namespace {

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
InputError error_at(const toml::node& node, const std::string& file, const std::string& key,
                    const std::string& message) {
  return InputError(file_of(node, file), line_of(node), key, message);
}

void check_top_level_keys(const toml::table& root, const std::string& file) {
  std::vector<std::string> known = ignored_top_level_keys();
  for (const SectionEntry& section : section_registry()) known.push_back(section.name);
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string message = "unknown section '" + name + "'";
    message += did_you_mean(name, known);
    throw error_at(node, file, name, message);
  }
}

// The tables of `section` in `root`, each with its dotted path and its name (table key or
// position), in file order; throws if the section has the wrong shape.
struct SectionTable {
  const toml::table* table;
  std::string path;
  std::string name;
};

std::vector<SectionTable> tables_of(const toml::table& root, const SectionEntry& section,
                                    const std::string& file) {
  const toml::node* node = root.get(section.name);
  if (node == nullptr) return {};
  const std::string& key = section.name;
  std::vector<SectionTable> tables;
  switch (section.shape) {
    case SectionShape::kSingle:
      if (!node->is_table()) throw error_at(*node, file, key, "'" + key + "' must be a table");
      tables.push_back({node->as_table(), key, key});
      break;
    case SectionShape::kArray: {
      const toml::array* array = node->as_array();
      if (array == nullptr || !array->is_array_of_tables()) {
        throw error_at(*node, file, key,
                       "'" + key + "' must be an array of tables ([[" + key + "]])");
      }
      for (std::size_t i = 0; i < array->size(); ++i) {
        tables.push_back(
            {(*array)[i].as_table(), key + "." + std::to_string(i), std::to_string(i)});
      }
      break;
    }
    case SectionShape::kNamedTables: {
      const toml::table* table = node->as_table();
      if (table == nullptr) {
        throw error_at(*node, file, key,
                       "'" + key + "' must be a table of [" + key + ".NAME] tables");
      }
      for (const auto& [child_key, child] : *table) {
        const std::string name(child_key.str());
        const std::string path = key + "." + name;
        if (!child.is_table()) throw error_at(child, file, path, "'" + path + "' must be a table");
        tables.push_back({child.as_table(), path, name});
      }
      break;
    }
  }
  return tables;
}

// The spec a table follows and its type (empty for an untyped section): by the `type` key,
// with did-you-mean for an unknown one.
std::pair<const ObjectSpec*, std::string> spec_of(const SectionEntry& section,
                                                  const SectionTable& table,
                                                  const std::string& file) {
  const std::vector<const ObjectSpec*> specs = section.specs();
  if (section.typing == SectionTyping::kUntyped) return {specs.front(), ""};
  const toml::node* node = table.table->get("type");
  std::string type = section.typing == SectionTyping::kTypeDefaultsName ? table.name : "";
  if (node != nullptr) {
    if (!node->is_string()) {
      throw error_at(*node, file, table.path + ".type",
                     "'" + table.path + ".type' must be a string");
    }
    type = **node->as_string();
  }
  std::vector<std::string> known;
  for (const ObjectSpec* spec : specs) {
    if (spec->type == type) return {spec, type};
    known.push_back(spec->type);
  }
  std::string message = "unknown type '" + type + "' in '" + table.path + "'";
  message += did_you_mean(type, known);
  const toml::node& where = node ? *node : static_cast<const toml::node&>(*table.table);
  throw error_at(where, file, table.path + ".type", message);
}

void read_section(const toml::table& root, const SectionEntry& section, const std::string& file,
                  Scenario& s) {
  std::vector<SectionTable> tables = tables_of(root, section, file);
  const toml::table empty;
  if (tables.empty() && section.read_when_absent) {
    tables.push_back({&empty, section.name, section.name});
  }
  if (tables.empty()) return;
  std::vector<NamedObject> objects;
  std::vector<const toml::table*> raw;
  for (const SectionTable& table : tables) {
    const auto [spec, type] = spec_of(section, table, file);
    const std::vector<std::string> ignored = section.typing == SectionTyping::kUntyped
                                                 ? std::vector<std::string>{}
                                                 : std::vector<std::string>{"type"};
    objects.push_back(
        {table.name, type, validate_object(*table.table, *spec, file, table.path, ignored)});
    raw.push_back(table.table);
  }
  if (section.check) section.check(raw, objects);
  s.sections[section.name] = std::move(objects);
}

// A section present without one it needs ([traction] without a [substrate]).
void check_needs(const toml::table& root, const Scenario& s, const std::string& file) {
  for (const SectionEntry& section : section_registry()) {
    if (s.objects(section.name).empty()) continue;
    for (const std::string& needed : section.needs) {
      if (s.objects(needed).empty()) {
        throw error_at(*root.get(section.name), file, section.name, section.needs_reason);
      }
    }
  }
}

Scenario validate_root(const toml::table& root, const std::string& file,
                       const std::string& directory) {
  check_top_level_keys(root, file);
  // Typos first: unknown keys and bad values anywhere in the sections read with defaults are
  // reported before a missing required key, which is often only a consequence of the typo.
  for (const SectionEntry& section : section_registry()) {
    if (!section.read_when_absent) continue;
    if (const toml::node* node = root.get(section.name); node && node->is_table()) {
      check_keys_and_values(*node->as_table(), *section.specs().front(), file, section.name, {});
    }
  }
  Scenario s{file, directory, {}};
  for (const bool defaults_first : {true, false}) {
    for (const SectionEntry& section : section_registry()) {
      if (section.read_when_absent == defaults_first) read_section(root, section, file, s);
    }
  }
  check_needs(root, s, file);
  return s;
}

}  // namespace

const std::vector<NamedObject>& Scenario::objects(const std::string& section) const {
  static const std::vector<NamedObject> none;
  const auto it = sections.find(section);
  return it == sections.end() ? none : it->second;
}

const NamedObject* Scenario::object(const std::string& section) const {
  const std::vector<NamedObject>& found = objects(section);
  return found.empty() ? nullptr : &found.front();
}

const ParamValues* Scenario::optional_values(const std::string& section) const {
  const NamedObject* found = object(section);
  return found == nullptr ? nullptr : &found->values;
}

const ParamValues& Scenario::values(const std::string& section) const {
  const ParamValues* found = optional_values(section);
  if (found == nullptr) throw std::logic_error("scenario has no [" + section + "] section");
  return *found;
}

namespace {

Scenario finish_loading(toml::table root, const std::string& file, const std::string& directory,
                        const ScenarioOptions& options) {
  // --seed and --mcs replace the file's values, which must still be valid (a file whose
  // simulation.mcs = -1 used to run under --mcs 3 although validate refused it).
  if (options.seed || options.mcs) {
    if (const toml::table* simulation = root["simulation"].as_table()) {
      check_keys_and_values(*simulation, fixed_section_specs().at("simulation"), file,
                            "simulation");
    }
  }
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

Scenario load_scenario_table(toml::table root, const std::string& name,
                             const std::string& directory, const ScenarioOptions& options) {
  return finish_loading(std::move(root), name, directory, options);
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
