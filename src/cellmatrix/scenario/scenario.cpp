#include "cellmatrix/scenario/scenario.hpp"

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
#include "cellmatrix/scenario/substrate_section.hpp"
#include "cellmatrix/traction/register_traction.hpp"

namespace cellmatrix {
namespace {

// Every stencil a scenario can ask for fits this halo (discs up to r = 10).
constexpr int kLatticeHalo = 10;

// Short forms of make_param for the fixed sections.
ParamSpec real(std::string key, std::string unit, std::optional<double> min,
               std::optional<double> max, std::string def, std::string doc) {
  return make_param(std::move(key), ParamType::kReal, std::move(unit), min, max, std::move(def),
                    std::move(doc));
}
ParamSpec integer(std::string key, std::string unit, std::optional<double> min,
                  std::optional<double> max, std::string def, std::string doc) {
  return make_param(std::move(key), ParamType::kInteger, std::move(unit), min, max, std::move(def),
                    std::move(doc));
}
ParamSpec choice(std::string key, std::vector<std::string> choices, std::string def,
                 std::string doc) {
  return make_param(std::move(key), ParamType::kChoice, "", std::nullopt, std::nullopt,
                    "\"" + def + "\"", std::move(doc), std::move(choices));
}

const std::map<std::string, ObjectSpec>& sections() {
  static const std::map<std::string, ObjectSpec> specs = {
      {"simulation",
       {"simulation",
        "run length, seed and sampler",
        {integer("seed", "1", 0, std::nullopt, "1", "random seed (every stream derives from it)"),
         integer("mcs", "MCS", 0, std::nullopt, "1000", "Monte Carlo steps to run"),
         choice("sampler", {"boundary", "plain"}, "boundary",
                "Metropolis sampler: boundary (fast, same dynamics) or plain (reference)"),
         real("seconds_per_mcs", "s", 0, std::nullopt, "0",
              "physical time of one MCS for the time_s columns; 0 = derived: t_FA with focal "
              "adhesions (ch. 4: 10 s), else steps_per_mcs·time_step of the fields (ch. 6: 3 s), "
              "else none (time_s left empty)")}}},
      {"lattice",
       {"lattice",
        "the 2D square lattice",
        {integer("width", "sites", 3, 46000, "", "sites along x"),
         integer("height", "sites", 3, 46000, "", "sites along y"),
         real("spacing", "µm", 1e-6, std::nullopt, "2.5",
              "lattice spacing Δx (ch. 2–4: 2.5 µm, ch. 6: 2 µm)"),
         choice("boundary_x", {"wall", "periodic"}, "wall", "boundary along x"),
         choice("boundary_y", {"wall", "periodic"}, "wall", "boundary along y")}}},
      {"cpm",
       {"cpm",
        "Metropolis dynamics (thesis §1.2.1, eq. 2.2)",
        {real("temperature", "energy", 0, std::nullopt, "1",
              "cellular temperature T (ch. 2–3: 1, ch. 4: 2, ch. 6: 50)"),
         integer("copy_neighbourhood", "1", 1, 10, "2",
                 "order of the copy-target neighbourhood (1 = von Neumann, 2 = Moore)"),
         choice("connectivity", {"moore", "von_neumann", "none"}, "moore",
                "connectivity constraint: cells stay 8- or 4-connected, or unconstrained"),
         integer("frozen_border", "sites", 0, std::nullopt, "0",
                 "sites next to a wall that never change (original code: 1)")}}},
      {"output", output_shorthand_spec()},
  };
  return specs;
}

// output.metrics: every name must be a measure, so that a typo fails before the run folder
// exists (the observer would only throw once the run has started).
void check_output_metrics(const Scenario& s) {
  const std::vector<std::string> known = metric_names();
  const std::vector<std::string> asked = s.output.texts("metrics");
  for (std::size_t i = 0; i < asked.size(); ++i) {
    const std::string& name = asked[i];
    if (std::find(asked.begin(), asked.begin() + static_cast<std::ptrdiff_t>(i), name) !=
        asked.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw s.output.error("metrics", "measure '" + name + "' is listed twice in 'output.metrics'");
    }
    if (std::find(known.begin(), known.end(), name) != known.end()) continue;
    std::string message = "unknown measure '" + name + "' in 'output.metrics'";
    if (auto near = closest_match(name, known)) {
      message += " (did you mean '" + *near + "'?)";
    } else {
      std::string list;
      for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
      message += " (measures: " + list + ")";
    }
    throw s.output.error("metrics", message);
  }
}

// The [output] keys that refer to chemical fields, checked where the simulation is built so
// that a typo fails before the run folder exists.
void check_output_fields(const Scenario& s) {
  const std::string frame_field = s.output.text("frame_field");
  if (!frame_field.empty()) {
    std::vector<std::string> names;
    for (const NamedObject& f : s.fields) names.push_back(f.name);
    if (std::find(names.begin(), names.end(), frame_field) == names.end()) {
      std::string message = "unknown chemical field '" + frame_field + "' in 'output.frame_field'";
      if (names.empty()) {
        message += " (the scenario has no [fields.NAME] table)";
      } else if (auto near = closest_match(frame_field, names)) {
        message += " (did you mean '" + *near + "'?)";
      }
      throw s.output.error("frame_field", message);
    }
    if (s.output.text("frame_background") != "none") {
      throw s.output.error("frame_field",
                           "'output.frame_field' and 'output.frame_background' are both set: a "
                           "frame has one map under the cells");
    }
  }
  if (s.output.integer("field_vti_every") > 0) {
    for (const NamedObject& f : s.fields) {
      if (f.name == "cell_id") {
        throw s.output.error("field_vti_every",
                             "'output.field_vti_every': a field named 'cell_id' clashes with "
                             "the cell id array of fields/*.vti");
      }
    }
  }
  check_output_metrics(s);
}

const ObjectSpec& kind_spec() {
  static const ObjectSpec spec{
      "kinds",
      "a cell kind ([[kinds]] table; the medium is kind 0 and implicit)",
      {{"name", ParamType::kString, "", std::nullopt, std::nullopt, "", "kind name", {}},
       real("target_area", "sites", 0, std::nullopt, "0",
            "target area A of cells of this kind (ch. 2, 3, 6: 50)")}};
  return spec;
}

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
      return validate_object(*table, sections().at(key), file, key, {});
    }
    section_table(root, key, file);  // throws the type error
  }
  return validate_object(toml::table{}, sections().at(key), file, key, {});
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
      check_keys_and_values(*node->as_table(), sections().at(section), file, section, {});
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

const ObjectSpec& section_spec(const std::string& section) {
  if (section == "kinds") return kind_spec();
  return sections().at(section);
}

std::vector<std::string> section_names() {
  return {"simulation", "lattice", "cpm", "kinds", "output"};
}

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

toml::table Scenario::resolved() const {
  toml::table root;
  root.insert("simulation", simulation.table());
  root.insert("lattice", lattice.table());
  root.insert("cpm", cpm.table());
  toml::array kind_tables;
  for (const ParamValues& k : kinds) kind_tables.push_back(k.table());
  if (!kind_tables.empty()) root.insert("kinds", std::move(kind_tables));
  toml::table energy_tables;
  for (const NamedObject& e : energy) {
    toml::table t = e.values.table();
    t.insert_or_assign("type", e.type);
    energy_tables.insert(e.name, std::move(t));
  }
  if (!energy_tables.empty()) root.insert("energy", std::move(energy_tables));
  toml::array init_tables;
  for (const NamedObject& i : init) {
    toml::table t = i.values.table();
    t.insert_or_assign("type", i.type);
    init_tables.push_back(std::move(t));
  }
  if (!init_tables.empty()) root.insert("init", std::move(init_tables));
  if (substrate) root.insert("substrate", resolved_substrate(*substrate));
  if (adhesions) root.insert("adhesions", adhesions->table());
  toml::table field_tables;
  for (const NamedObject& f : fields) field_tables.insert(f.name, f.values.table());
  if (!field_tables.empty()) root.insert("fields", std::move(field_tables));
  for (const std::optional<NamedObject>* object : {&traction, &yield}) {
    if (!*object) continue;
    toml::table t = (*object)->values.table();
    t.insert_or_assign("type", (*object)->type);
    root.insert((*object)->name, std::move(t));
  }
  root.insert("output", output.table());
  toml::array output_tables;
  for (const NamedObject& o : outputs) {
    toml::table t = o.values.table();
    t.insert_or_assign("type", o.type);
    output_tables.push_back(std::move(t));
  }
  if (!output_tables.empty()) root.insert("outputs", std::move(output_tables));
  return root;
}

double seconds_per_mcs(const Scenario& scenario) {
  if (const double given = scenario.simulation.real("seconds_per_mcs"); given > 0) return given;
  if (scenario.adhesions) return scenario.adhesions->real("fa_time");
  double field_time = 0.0;
  for (const NamedObject& f : scenario.fields) {
    field_time = std::max(field_time, f.values.real("time_step") *
                                          static_cast<double>(f.values.integer("steps_per_mcs")));
  }
  return field_time;
}

Simulation build_simulation(const Scenario& s) {
  std::vector<CellKind> kinds{{"medium", 0.0}};
  for (const ParamValues& k : s.kinds) kinds.push_back({k.text("name"), k.real("target_area")});
  const int width = static_cast<int>(s.lattice.integer("width"));
  const int height = static_cast<int>(s.lattice.integer("height"));
  const bool periodic_x = s.lattice.text("boundary_x") == "periodic";
  const bool periodic_y = s.lattice.text("boundary_y") == "periodic";
  Lattice lattice(width, height, periodic_x ? Boundary::kPeriodic : Boundary::kWall,
                  periodic_y ? Boundary::kPeriodic : Boundary::kWall, kLatticeHalo);
  lattice.set_spacing_um(s.lattice.real("spacing"));
  CellRegistry cells(kinds, periodic_x ? width : 0, periodic_y ? height : 0);

  // A cell's perimeter counts unlike pairs at the adhesion neighbourhood (Moore without one).
  Neighbourhood perimeter = Neighbourhood::of_order(2);
  for (const NamedObject& e : s.energy) {
    if (e.type == "adhesion") perimeter = neighbourhood_from(e.values);
  }
  const Neighbourhood copy_stencil =
      Neighbourhood::of_order(static_cast<int>(s.cpm.integer("copy_neighbourhood")));
  for (const Neighbourhood* stencil : {&std::as_const(perimeter), &copy_stencil}) {
    const int needed = 2 * stencil->reach() + 1;
    if ((periodic_x && width < needed) || (periodic_y && height < needed)) {
      throw s.lattice.error(periodic_x && width < needed ? "width" : "height",
                            "a periodic axis must be at least " + std::to_string(needed) +
                                " sites for the " + stencil->description() + " neighbourhood");
    }
  }
  CpmState state(std::move(lattice), std::move(cells), perimeter);

  auto fields = std::make_unique<FieldRegistry>();
  // The substrate comes first: it creates the fields (strain, stress) that terms read.
  std::unique_ptr<Substrate> substrate;
  if (s.substrate) {
    if (periodic_x || periodic_y) {
      throw s.lattice.error(periodic_x ? "boundary_x" : "boundary_y",
                            "a substrate needs walls: the FEM mesh is not periodic");
    }
    substrate = build_substrate(*s.substrate, state.lattice(), s.directory, *fields);
  }
  // Focal adhesions next: they create the "adhesion_size" field the yield energy reads.
  std::unique_ptr<FocalAdhesionModel> adhesions;
  std::unique_ptr<AdhesionCopyListener> adhesion_listener;
  if (s.adhesions) {
    SiteField<double>& size = add_adhesion_fields(*fields, LatticeGeometry(state.lattice()));
    const ElasticProblem& problem = substrate->problem();
    const std::vector<double> diagonal =
        stiffness_diagonal(problem, unit_element_stiffness(problem.poisson_ratio));
    adhesions = std::make_unique<FocalAdhesionModel>(adhesion_params_from(*s.adhesions),
                                                     state.lattice(), size, diagonal);
    adhesion_listener = std::make_unique<AdhesionCopyListener>(*adhesions);
    substrate->set_stress_needed(true);  // the yield's matrix-stress reinforcement (M2)
  }
  // Chemical fields before the terms that read them.
  std::vector<std::unique_ptr<FieldPhase>> field_phases;
  for (const NamedObject& f : s.fields) {
    field_phases.push_back(build_field(f.name, f.values, state, *fields));
  }
  check_output_fields(s);
  Hamiltonian hamiltonian;
  if (adhesion_listener) hamiltonian.add_copy_listener(*adhesion_listener);
  for (const NamedObject& e : s.energy) {
    hamiltonian.add(
        find_energy_term(e.type)->make(e.values, {state.lattice(), state.cells(), *fields}));
  }
  if (s.yield) {
    hamiltonian.set_yield(find_yield(s.yield->type)
                              ->make(s.yield->values, {state.lattice(), state.cells(), *fields}));
  }
  const std::string connectivity = s.cpm.text("connectivity");
  if (connectivity != "none") {
    hamiltonian.add_constraint(std::make_unique<ConnectivityConstraint>(
        connectivity == "moore" ? Connectivity::kMoore : Connectivity::kVonNeumann,
        state.lattice()));
  }
  if (const auto border = s.cpm.integer("frozen_border"); border > 0) {
    hamiltonian.add_constraint(
        std::make_unique<FrozenBorderConstraint>(static_cast<int>(border), state.lattice()));
  }

  for (std::size_t i = 0; i < s.init.size(); ++i) {
    RandomStream random(s.seed(), stream_number(StreamId::kInitialiser), i);
    find_initialiser(s.init[i].type)->apply(s.init[i].values, state, random, s.directory);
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
    const StallReinforcement reinforcement{s.adhesions->real("stall_reinforcement"),
                                           s.adhesions->real("stall_stress_half"),
                                           &simulation.fields().get<double>("hydrostatic_stress")};
    simulation.add_phase(std::make_unique<StallForcePhase>(
        find_traction(s.traction->type)->make(s.traction->values, context), stall, reinforcement));
    simulation.add_phase(std::make_unique<AdhesionGrowthPhase>(model, stall, pulled));
    simulation.add_phase(std::make_unique<SubstrateSolvePhase>(pulled));
    simulation.add_phase(std::make_unique<StrainPhase>(pulled));
  } else if (substrate) {
    Substrate& pulled = simulation.set_substrate(std::move(substrate));
    if (s.traction) {
      // Per MCS (§2.4.3): traction from the current cells → solve → strains → CPM sweep.
      const TractionContext context{simulation.state().lattice(),
                                    simulation.state().lattice().spacing_m(),
                                    &simulation.hamiltonian()};
      simulation.add_phase(std::make_unique<TractionPhase>(
          find_traction(s.traction->type)->make(s.traction->values, context), pulled));
      simulation.add_phase(std::make_unique<SubstrateSolvePhase>(pulled));
      simulation.add_phase(std::make_unique<StrainPhase>(pulled));
    } else {
      // Without traction the load (a stretch, or none) never changes: solve once.
      pulled.solve();
      pulled.update_fields();
    }
  }
  const SamplerKind sampler =
      s.simulation.text("sampler") == "plain" ? SamplerKind::kPlain : SamplerKind::kBoundary;
  for (auto& phase : field_phases) simulation.add_phase(std::move(phase));
  simulation.add_phase(
      std::make_unique<CpmSweep>(make_sampler(sampler, simulation.state().lattice(), copy_stencil),
                                 s.cpm.real("temperature")));
  if (FocalAdhesionModel* model = simulation.adhesions()) {
    simulation.add_phase(std::make_unique<AdhesionReseedPhase>(*model));
  }
  check_outputs(simulation, s);
  return simulation;
}

}  // namespace cellmatrix
