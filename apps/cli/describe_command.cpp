#include <algorithm>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/morphometry/measures.hpp"
#include "cellmatrix/scenario/nodal_section.hpp"
#include "cellmatrix/scenario/section_registry.hpp"
#include "cellmatrix/substrate/solver_registry.hpp"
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
std::size_t characters(const std::string& text) {
  std::size_t count = 0;
  for (const char c : text) count += (static_cast<unsigned char>(c) & 0xC0u) != 0x80u;
  return count;
}

std::string padded(const std::string& text, std::size_t width) {
  const std::size_t count = characters(text);
  return count >= width ? text : text + std::string(width - count, ' ');
}

// The columns of one parameter line: key, type, unit, bounds, default.
struct ParamColumns {
  std::string key, type, unit, bounds, fallback;
};

ParamColumns columns_of(const ParamSpec& p) {
  return {p.key, param_type_name(p.type), p.unit.empty() ? "-" : p.unit, bounds_text(p),
          p.default_toml.empty() ? "(required)" : p.default_toml};
}

// One table's parameters in aligned columns (widths from the table's own entries), each with
// its documentation, and a choice's values on a line of their own.
void print_object(const std::string& heading, const ObjectSpec& spec) {
  std::printf("%s\n  %s\n", heading.c_str(), spec.doc.c_str());
  std::size_t key = 0, type = 0, unit = 0, bounds = 0;
  for (const ParamSpec& p : spec.params) {
    const ParamColumns c = columns_of(p);
    key = std::max(key, characters(c.key));
    type = std::max(type, characters(c.type));
    unit = std::max(unit, characters(c.unit));
    bounds = std::max(bounds, characters(c.bounds));
  }
  for (const ParamSpec& p : spec.params) {
    const ParamColumns c = columns_of(p);
    std::printf("    %s  %s  unit: %s  bounds: %s  default: %s\n", padded(c.key, key).c_str(),
                padded(c.type, type).c_str(), padded(c.unit, unit).c_str(),
                padded(c.bounds.empty() ? "-" : c.bounds, std::max<std::size_t>(bounds, 1)).c_str(),
                c.fallback.c_str());
    if (p.type == ParamType::kChoice) {
      std::string values;
      for (std::size_t i = 0; i < p.choices.size(); ++i) {
        values += (i ? " | " : "") + p.choices[i];
      }
      std::printf("      one of: %s\n", values.c_str());
    }
    std::printf("      %s\n", p.doc.c_str());
  }
  std::printf("\n");
}

void print_solvers() {
  std::printf("solvers (substrate.solver)\n");
  std::size_t width = 0;
  for (const SolverEntry& s : solver_registry()) width = std::max(width, s.name.size());
  for (const SolverEntry& s : solver_registry()) {
    std::string keys;
    for (const std::string& k : s.keys) keys += (keys.empty() ? "" : ", ") + k;
    std::printf("    %s  reads: %s\n      %s\n", padded(s.name, width).c_str(),
                keys.empty() ? "-" : keys.c_str(), s.doc.c_str());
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

// The heading of a section's table in the file's own syntax: [name], [[name]], [name.NAME].
std::string section_heading(const SectionEntry& section) {
  switch (section.shape) {
    case SectionShape::kSingle:
      return "[" + section.name + "]";
    case SectionShape::kArray:
      return "[[" + section.name + "]]";
    case SectionShape::kNamedTables:
      return "[" + section.name + ".NAME]";
  }
  return section.name;
}

// A Nodal/FurinA scenario (ch. 5) is a scenario of its own kind, with [nodal] as its only
// section; it is listed after the sections of a lattice scenario.
const char kNodalHeading[] = "[nodal] (a Nodal/FurinA scenario, ch. 5: no other section)";

// Every word `describe TYPE` knows, for the did-you-mean of an unknown one.
std::vector<std::string> known_types() {
  std::vector<std::string> names = {"nodal", "measures", "solvers"};
  for (const SectionEntry& section : section_registry()) {
    names.push_back(section.name);
    if (section.typing == SectionTyping::kUntyped) continue;
    for (const ObjectSpec* spec : section.specs()) names.push_back(spec->type);
  }
  return names;
}

// Prints the section's tables that `type` asks for (all of them for an empty `type` or the
// section's name, else the one of that type); returns whether it printed any.
bool print_section(const SectionEntry& section, const std::string& type) {
  const bool whole = type.empty() || type == section.name;
  const std::string heading = section_heading(section);
  if (section.typing == SectionTyping::kUntyped) {
    if (!whole) return false;
    const std::string note = section.describe_note.empty() ? "" : " " + section.describe_note;
    print_object(heading + note, *section.specs().front());
    return true;
  }
  bool found = false;
  for (const ObjectSpec* spec : section.specs()) {
    if (whole || type == spec->type) {
      print_object(heading + " type = \"" + spec->type + "\"", *spec);
      found = true;
    }
  }
  return found;
}

}  // namespace

int describe_command(const std::string& type) {
  bool found = false;
  for (const SectionEntry& section : section_registry()) found |= print_section(section, type);
  if (type.empty() || type == "nodal") {
    print_object(kNodalHeading, nodal_spec());
    found = true;
  }
  if (type.empty() || type == "measures") {
    print_measures();
    found = true;
  }
  if (type.empty() || type == "solvers") {
    print_solvers();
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
