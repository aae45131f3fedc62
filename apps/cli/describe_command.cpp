#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cellmatrix/analysis/output_registry.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/init/initialiser.hpp"
#include "cellmatrix/morphometry/measures.hpp"
#include "cellmatrix/scenario/adhesions_section.hpp"
#include "cellmatrix/scenario/fields_section.hpp"
#include "cellmatrix/scenario/nodal_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/substrate_section.hpp"
#include "cellmatrix/traction/register_traction.hpp"
#include "commands.hpp"

namespace cellmatrix::cli {
namespace {

std::string bounds_text(const ParamSpec& p) {
  if (!p.min && !p.max) return "";
  auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  return "[" + (p.min ? number(*p.min) : "-inf") + ", " + (p.max ? number(*p.max) : "inf") + "]";
}

// `text` padded with spaces to `width` characters (UTF-8 code points, so that "µm" counts 2
// like "um": printf's %-10s counts bytes and misaligns the columns after it).
std::string padded(const std::string& text, std::size_t width) {
  std::size_t characters = 0;
  for (const char c : text) characters += (static_cast<unsigned char>(c) & 0xC0u) != 0x80u;
  return characters >= width ? text : text + std::string(width - characters, ' ');
}

void print_object(const std::string& heading, const ObjectSpec& spec) {
  std::printf("%s\n  %s\n", heading.c_str(), spec.doc.c_str());
  for (const ParamSpec& p : spec.params) {
    std::string kind = param_type_name(p.type);
    if (p.type == ParamType::kChoice) {
      kind += " {";
      for (std::size_t i = 0; i < p.choices.size(); ++i) kind += (i ? "|" : "") + p.choices[i];
      kind += "}";
    }
    std::printf("    %s %s unit: %s bounds: %s default: %s\n", padded(p.key, 20).c_str(),
                padded(kind, 24).c_str(), padded(p.unit.empty() ? "-" : p.unit, 10).c_str(),
                padded(bounds_text(p), 14).c_str(),
                p.default_toml.empty() ? "(required)" : p.default_toml.c_str());
    std::printf("      %s\n", p.doc.c_str());
  }
  std::printf("\n");
}

void print_measures() {
  std::printf("measures (output.metrics, cellmatrix analyze --measures)\n");
  for (const morphometry::ScalarMeasure& m : morphometry::scalar_measures()) {
    std::printf("    %s unit: %s %s\n", padded(std::string(m.name), 28).c_str(),
                padded(std::string(m.unit), 12).c_str(), std::string(m.definition).c_str());
  }
  std::printf("\n");
}

// The sections whose spec lives beside their own builder, not in section_spec().
struct SectionEntry {
  std::string name;  // what `describe NAME` takes
  std::string heading;
  const ObjectSpec& spec;
};

const std::vector<SectionEntry>& sections_with_own_spec() {
  static const std::vector<SectionEntry> entries = {
      {"substrate", "[substrate]", substrate_spec()},
      {"nodal", "[nodal] (a Nodal/FurinA scenario, ch. 5: no other section)", nodal_spec()},
      {"adhesions", "[adhesions] (focal adhesions, ch. 4)", adhesions_spec()},
      {"fields", "[fields.NAME] (one table per chemical field, ch. 6)", field_spec()},
  };
  return entries;
}

// Every word `describe TYPE` knows, for the did-you-mean of an unknown one.
std::vector<std::string> known_types() {
  std::vector<std::string> names = section_names();
  for (const SectionEntry& s : sections_with_own_spec()) names.push_back(s.name);
  for (const char* group : {"measures", "traction", "yield", "energy", "init", "outputs"}) {
    names.emplace_back(group);
  }
  for (const TractionFactory& f : traction_registry()) names.push_back(f.spec.type);
  for (const YieldFactory& f : yield_registry()) names.push_back(f.spec.type);
  for (const EnergyTermFactory& f : energy_term_registry()) names.push_back(f.spec.type);
  for (const InitialiserFactory& f : initialiser_registry()) names.push_back(f.spec.type);
  for (const OutputFactory& f : output_registry()) names.push_back(f.spec.type);
  return names;
}

}  // namespace

int describe_command(const std::string& type) {
  bool found = false;
  for (const std::string& section : section_names()) {
    if (type.empty() || type == section) {
      print_object("[" + section + "]" + (section == "kinds" ? " (array: [[kinds]])" : ""),
                   section_spec(section));
      found = true;
    }
  }
  for (const SectionEntry& s : sections_with_own_spec()) {
    if (type.empty() || type == s.name) {
      print_object(s.heading, s.spec);
      found = true;
    }
  }
  for (const TractionFactory& f : traction_registry()) {
    if (type.empty() || type == f.spec.type || type == "traction") {
      print_object("[traction] type = \"" + f.spec.type + "\"", f.spec);
      found = true;
    }
  }
  for (const YieldFactory& f : yield_registry()) {
    if (type.empty() || type == f.spec.type || type == "yield") {
      print_object("[yield] type = \"" + f.spec.type + "\"", f.spec);
      found = true;
    }
  }
  for (const EnergyTermFactory& f : energy_term_registry()) {
    if (type.empty() || type == f.spec.type || type == "energy") {
      print_object("[energy.NAME] type = \"" + f.spec.type + "\"", f.spec);
      found = true;
    }
  }
  for (const InitialiserFactory& f : initialiser_registry()) {
    if (type.empty() || type == f.spec.type || type == "init") {
      print_object("[[init]] type = \"" + f.spec.type + "\"", f.spec);
      found = true;
    }
  }
  for (const OutputFactory& f : output_registry()) {
    if (type.empty() || type == f.spec.type || type == "outputs") {
      print_object("[[outputs]] type = \"" + f.spec.type + "\"", f.spec);
      found = true;
    }
  }
  if (type.empty() || type == "measures") {
    print_measures();
    found = true;
  }
  if (!found) {
    const std::optional<std::string> near = closest_match(type, known_types());
    const std::string hint = near ? "did you mean '" + *near + "'?" : "try `cellmatrix describe`";
    std::fprintf(stderr, "error: unknown type '%s' (%s)\n", type.c_str(), hint.c_str());
    return 2;
  }
  return 0;
}

}  // namespace cellmatrix::cli
