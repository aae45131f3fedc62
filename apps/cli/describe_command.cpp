#include <cstdio>
#include <string>

#include "cellmatrix/cpm/terms/register_terms.hpp"
#include "cellmatrix/cpm/terms/register_yield.hpp"
#include "cellmatrix/init/initialiser.hpp"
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

void print_object(const std::string& heading, const ObjectSpec& spec) {
  std::printf("%s\n  %s\n", heading.c_str(), spec.doc.c_str());
  for (const ParamSpec& p : spec.params) {
    std::string kind = param_type_name(p.type);
    if (p.type == ParamType::kChoice) {
      kind += " {";
      for (std::size_t i = 0; i < p.choices.size(); ++i) kind += (i ? "|" : "") + p.choices[i];
      kind += "}";
    }
    std::printf("    %-20s %-24s unit: %-10s bounds: %-14s default: %s\n", p.key.c_str(),
                kind.c_str(), p.unit.empty() ? "-" : p.unit.c_str(), bounds_text(p).c_str(),
                p.default_toml.empty() ? "(required)" : p.default_toml.c_str());
    std::printf("      %s\n", p.doc.c_str());
  }
  std::printf("\n");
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
  if (type.empty() || type == "substrate") {
    print_object("[substrate]", substrate_spec());
    found = true;
  }
  if (type.empty() || type == "nodal") {
    print_object("[nodal] (a Nodal/FurinA scenario, ch. 5: no other section)", nodal_spec());
    found = true;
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
  if (!found) {
    std::fprintf(stderr, "error: unknown type '%s' (try `cellmatrix describe`)\n", type.c_str());
    return 2;
  }
  return 0;
}

}  // namespace cellmatrix::cli
