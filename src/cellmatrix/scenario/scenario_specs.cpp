// The specs of the fixed sections (scenario_specs.hpp).
#include "cellmatrix/scenario/scenario_specs.hpp"

#include <optional>
#include <utility>
#include <vector>

#include "cellmatrix/scenario/outputs_section.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {
namespace {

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

}  // namespace

const std::map<std::string, ObjectSpec>& fixed_section_specs() {
  static const std::map<std::string, ObjectSpec> specs = {
      {"simulation",
       {"simulation",
        "run length, seed and sampler",
        {// Any non-negative TOML integer: a sweep's runs get 64-bit seeds.
         integer("seed", "1", 0, 9223372036854775807.0, "1",
                 "random seed (every stream derives from it)"),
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
         real("spacing", "µm", 1e-6, 1e6, "2.5",
              "lattice spacing Δx (ch. 2–4: 2.5 µm, ch. 6: 2 µm)"),
         choice("boundary_x", {"wall", "periodic"}, "wall", "boundary along x"),
         choice("boundary_y", {"wall", "periodic"}, "wall", "boundary along y")}}},
      {"cpm",
       {"cpm",
        "Metropolis dynamics (thesis §1.2.1, eq. 2.2)",
        {real("temperature", "energy", 0, 1e12, "1",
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

const ObjectSpec& kind_spec() {
  static const ObjectSpec spec{
      "kinds",
      "a cell kind ([[kinds]] table; the medium is kind 0 and implicit)",
      {{"name", ParamType::kString, "", std::nullopt, std::nullopt, "", "kind name", {}},
       // At most the largest lattice (46000²); 0 = none (ch. 4's compression term).
       real("target_area", "sites", 0, 2.2e9, "0",
            "target area A of cells of this kind (ch. 2, 3, 6: 50)")}};
  return spec;
}

}  // namespace cellmatrix
