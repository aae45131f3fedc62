#include "cellmatrix/scenario/outputs_section.hpp"

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/coupling/mechanics_phases.hpp"
#include "cellmatrix/substrate/boundary_conditions.hpp"

namespace cellmatrix {
namespace {

ParamSpec cadence(std::string key, std::string def, std::string doc) {
  return make_param(std::move(key), ParamType::kInteger, "MCS", 0.0, std::nullopt, std::move(def),
                    std::move(doc));
}

struct Shorthand {
  const char* type;
  const char* every_key;  // the [output] key of its interval
};

// In the order the run folder's observers have always been added.
constexpr Shorthand kShorthands[] = {
    {"cells", "cells_every"},         {"adhesions", "cells_every"},
    {"metrics", "metrics_every"},     {"frames", "frame_every"},
    {"field_vti", "field_vti_every"}, {"substrate_vti", "substrate_vti_every"},
    {"lattice_vti", "vti_every"},
};

// The [output] values of one shorthand output as the registry type's values: `every` from
// its interval key, the type's options as they are.
// A located copy of the [output] table keeps each value's source line (and its "--set"
// origin) for errors; the keys that are not the type's options are dropped from it.
ParamValues shorthand_values(const Scenario& s, const Shorthand& shorthand) {
  toml::table table = std::move(*clone_located(s.output().table())->as_table());
  const std::vector<ParamSpec> options = output_options(shorthand.type);
  std::vector<std::string> others;
  for (const auto& [key, value] : table) {
    const auto is_option = [&key = key](const ParamSpec& o) { return o.key == key.str(); };
    if (std::none_of(options.begin(), options.end(), is_option)) others.emplace_back(key.str());
  }
  for (const std::string& key : others) table.erase(key);
  table.insert_or_assign("every", s.output().integer(shorthand.every_key));
  return ParamValues(std::move(table), s.output().file(), s.output().path());
}

// Whether the shorthand adds this output: cells.csv always; the others when their interval
// is > 0 and the part they read exists (the shorthand skips, [[outputs]] refuses).
bool shorthand_wanted(const Shorthand& shorthand, const Scenario& s, const OutputSources& src) {
  const std::string type = shorthand.type;
  if (type == "cells") return true;
  if (type == "adhesions") return src.adhesions != nullptr;
  if (s.output().integer(shorthand.every_key) <= 0) return false;
  if (type == "field_vti") return !src.chemical_fields.empty();
  if (type == "substrate_vti") return src.substrate != nullptr;
  return true;
}

void add_output(Simulation& simulation, const std::string& type, const ParamValues& values,
                const OutputSources& sources, const std::filesystem::path& out) {
  const OutputFactory* factory = find_output(type);
  simulation.add_observer(factory->make(values, sources, out),
                          Trigger{std::max<std::int64_t>(values.integer("every"), 0)});
}

}  // namespace

const ObjectSpec& output_shorthand_spec() {
  static const ObjectSpec spec = [] {
    ObjectSpec s{"output",
                 "what the run folder receives (shorthand; [[outputs]] tables add more)",
                 {cadence("cells_every", "10",
                          "cells.csv sampling interval (0 = never; MCS 0 and the last MCS "
                          "always)"),
                  cadence("frame_every", "100", "PNG frame interval (0 = none)"),
                  cadence("vti_every", "0", "VTK lattice interval (0 = none)"),
                  cadence("substrate_vti_every", "0",
                          "VTK substrate fields interval: strain, stress, E, displacement "
                          "(0 = none)"),
                  cadence("field_vti_every", "0",
                          "VTK chemical fields interval: every [fields.NAME] and cell_id per "
                          "site (0 = none)"),
                  cadence("metrics_every", "0",
                          "metrics.csv sampling interval: the measures of `metrics` (0 = "
                          "none)")}};
    for (const char* type : {"frames", "metrics", "lattice_vti"}) {
      for (ParamSpec& option : output_options(type)) s.params.push_back(std::move(option));
    }
    return s;
  }();
  return spec;
}

OutputSources output_sources(Simulation& simulation, const Scenario& s) {
  OutputSources sources;
  sources.fields = &simulation.fields();
  sources.substrate = simulation.substrate();
  sources.adhesions = simulation.adhesions();
  if (const auto* traction = simulation.phase<TractionPhase>()) {
    sources.nodal_force = &traction->nodal_force();
  }
  if (const CpmSweep* sweep = simulation.cpm_sweep()) sources.sweep_totals = &sweep->totals();
  sources.spacing_um = s.lattice().real("spacing");
  sources.seconds_per_mcs = seconds_per_mcs(s);
  // Aggregates are closed along the stretch axis (§3.5), 90° from the stretch angle.
  if (s.substrate()) {
    sources.closing_angle_deg = stretch_axis_deg(s.substrate()->real("stretch_angle_deg"));
  }
  for (const NamedObject& f : s.fields()) {
    sources.chemical_fields.push_back(f.name);
    sources.chemical_field_units.push_back(f.values.text("unit"));
  }
  return sources;
}

void check_outputs(Simulation& simulation, const Scenario& s) {
  const OutputSources sources = output_sources(simulation, s);
  // The shorthand's outputs that are on, and the options [output] holds (metrics, frame_field)
  // whether or not their output is on: `analyze` reads them too.
  for (const Shorthand& shorthand : kShorthands) {
    // The frame and metrics options are checked even when their output is off (analyze
    // reads them); the VTI outputs' encoding only matters, and is checked, when they are on.
    const std::string type = shorthand.type;
    const bool options_always = type == "frames" || type == "metrics";
    if (shorthand_wanted(shorthand, s, sources) || options_always) {
      find_output(shorthand.type)->check(shorthand_values(s, shorthand), sources);
    }
  }
  for (const NamedObject& o : s.outputs()) find_output(o.type)->check(o.values, sources);
}

void add_outputs(Simulation& simulation, const Scenario& s, const std::filesystem::path& out) {
  const OutputSources sources = output_sources(simulation, s);
  for (const Shorthand& shorthand : kShorthands) {
    if (!shorthand_wanted(shorthand, s, sources)) continue;
    // An [[outputs]] table of the type replaces the shorthand's (the same files).
    const auto replaced =
        std::find_if(s.outputs().begin(), s.outputs().end(),
                     [&](const NamedObject& o) { return o.type == shorthand.type; });
    if (replaced != s.outputs().end()) continue;
    add_output(simulation, shorthand.type, shorthand_values(s, shorthand), sources, out);
  }
  for (const NamedObject& o : s.outputs()) add_output(simulation, o.type, o.values, sources, out);
}

MetricsSettings metrics_settings(Simulation& simulation, const Scenario& s) {
  const auto metrics =
      std::find_if(std::begin(kShorthands), std::end(kShorthands),
                   [](const Shorthand& h) { return h.type == std::string("metrics"); });
  return metrics_settings(shorthand_values(s, *metrics), output_sources(simulation, s));
}

void add_output(Simulation& simulation, const Scenario& s, const std::string& type,
                const toml::table& options, const std::filesystem::path& out,
                const std::string& source) {
  const OutputFactory* factory = find_output(type);
  if (factory == nullptr) {
    std::vector<std::string> types;
    for (const OutputFactory& f : output_registry()) types.push_back(f.spec.type);
    std::string message = "unknown output type '" + type + "'";
    message += did_you_mean(type, types);
    throw InputError(source, 0, "type", message);
  }
  const ParamValues values = validate_object(options, factory->spec, source, "outputs." + type);
  const OutputSources sources = output_sources(simulation, s);
  factory->check(values, sources);
  add_output(simulation, type, values, sources, out);
}

}  // namespace cellmatrix
