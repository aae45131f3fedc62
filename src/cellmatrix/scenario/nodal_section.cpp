#include "cellmatrix/scenario/nodal_section.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>

#include "cellmatrix/core/validate.hpp"

namespace cellmatrix {
namespace {

// Sections a Nodal scenario may have: [provenance] is written into run folders so that their
// scenario.toml runs again as it is; input ignores it.
const std::vector<std::string> kNodalSections = {"nodal", "provenance"};

// A node set by --set was parsed from a one-line snippet: it has no meaningful line.
InputError error_at(const toml::node& node, const std::string& file, const std::string& key,
                    const std::string& message) {
  const auto& source = node.source().path;
  if (source && *source == kOverrideFile) return InputError(kOverrideFile, 0, key, message);
  return InputError(file, static_cast<int>(node.source().begin.line), key, message);
}

ParamSpec real(std::string key, std::string unit, std::optional<double> min,
               std::optional<double> max, std::string def, std::string doc) {
  return make_param(std::move(key), ParamType::kReal, std::move(unit), min, max, std::move(def),
                    std::move(doc));
}

// `quantity` as a whole multiple of `unit`, or nothing when it is not one (relative tolerance
// 1e-9, so that 360 min / 15 s is 1440 despite the decimal-to-binary rounding of the inputs).
std::optional<std::size_t> whole_multiple(double quantity, double unit) {
  const double n = quantity / unit;
  const double rounded = std::round(n);
  if (!(std::abs(n - rounded) <= 1e-9 * std::max(1.0, n))) return std::nullopt;
  return static_cast<std::size_t>(rounded);
}

// The largest grids accepted: 10⁷ nodes or 10⁸ steps already take minutes and gigabytes, beyond
// which a typo (dx_um = 1e-6) should be an error rather than an out-of-memory abort.
constexpr std::size_t kMaxIntervals = 10'000'000;
constexpr std::size_t kMaxSteps = 100'000'000;

NodalScenario convert(const std::string& file, ParamValues values) {
  nodal::NodalParameters p;
  p.length_um = values.real("length_um");
  p.dx_um = values.real("dx_um");
  p.dt_s = values.real("dt_s");
  p.t_end_s = values.real("t_end_min") * 60.0;
  p.diffusion_um2_per_s = values.real("diffusion_um2_per_s");
  p.eps_e_per_s = values.real("eps_e_per_s");
  p.eps_i_per_s = values.real("eps_i_per_s");
  p.eps_i_m_per_s = values.real("eps_i_m_per_s");
  p.c_per_s = values.real("c_per_s");
  p.s_per_s = values.real("s_per_s");
  p.k_l_per_mol_s = values.real("k_l_per_mol_s");
  p.furin_mol_per_l = values.real("furin");
  p.h_e_mol_per_l = values.real("h_e_mol_per_l");
  p.m_e_mol_per_l = values.real("m_e_mol_per_l");
  p.influx_mol_per_m2_s = values.real("influx_mol_per_m2_s");
  p.threshold_mol_per_l = values.real("threshold_mol_per_l");

  // The grid of §5.5.1: nodes 0..L/Δx, so L must be a whole number of Δx (the library refuses
  // otherwise; here the message names the key).
  const std::optional<std::size_t> intervals = whole_multiple(p.length_um, p.dx_um);
  if (!intervals || *intervals < 2 || *intervals > kMaxIntervals) {
    throw values.error("dx_um", fmt::format("'nodal.length_um' / 'nodal.dx_um' = {:g} / {:g} must "
                                            "be a whole number of intervals in [2, {}]",
                                            p.length_um, p.dx_um, kMaxIntervals));
  }
  const std::optional<std::size_t> steps = whole_multiple(p.t_end_s, p.dt_s);
  if (!steps || *steps > kMaxSteps) {
    throw values.error("dt_s",
                       fmt::format("'nodal.t_end_min' = {:g} min must be a whole number (at most "
                                   "{}) of time steps 'nodal.dt_s' = {:g} s",
                                   values.real("t_end_min"), kMaxSteps, p.dt_s));
  }
  std::size_t record_every = 0;
  if (const double every_s = values.real("profile_every_min") * 60.0; every_s > 0.0) {
    const std::optional<std::size_t> every = whole_multiple(every_s, p.dt_s);
    if (!every || *every == 0) {
      throw values.error(
          "profile_every_min",
          fmt::format("'nodal.profile_every_min' = {:g} min must be a whole number of time "
                      "steps 'nodal.dt_s' = {:g} s",
                      values.real("profile_every_min"), p.dt_s));
    }
    record_every = *every;
  }
  const nodal::Production production = values.text("production") == "linearised"
                                           ? nodal::Production::kLinearised
                                           : nodal::Production::kMichaelisMenten;
  return {file, std::move(values), p, production, *steps, record_every};
}

}  // namespace

const ObjectSpec& nodal_spec() {
  static const ObjectSpec s{
      "nodal",
      "1D Nodal/FurinA (Spaw) model, thesis ch. 5 (eq. 5.1-5.8), table 5.1 defaults; "
      "backward Euler, central differences (§5.5.1)",
      {real("furin", "mol/L", 0.0, 5e-6, "1e-6",
            "F, FurinA level (table 5.1: 0 to 5e-6; 1e-6 for 25 pg mRNA, §5.5.2)"),
       real("influx_mol_per_m2_s", "mol/(m²·s)", 0.0, std::nullopt, "1.66e-8",
            "P, Spaw influx at x = 0 (eq. 5.5; table 5.1: 1.66e-8, which signals even at F = 0; "
            "1.66e-16 restores the §5.5.2 calibration)"),
       make_param("production", ParamType::kChoice, "", std::nullopt, std::nullopt,
                  "\"michaelis_menten\"",
                  "S_i production: c·m_e·(S_e/h_e)/(1 + S_e/h_e) (eq. 5.1) or c·S_e (eq. 5.9)",
                  {"michaelis_menten", "linearised"}),
       real("length_um", "µm", 1e-6, std::nullopt, "1000.0", "L, length of the tissue"),
       real("dx_um", "µm", 1e-6, std::nullopt, "1.0", "Δx; L/Δx must be a whole number"),
       real("dt_s", "s", 1e-9, std::nullopt, "15.0", "Δt, backward-Euler time step"),
       // At most 10 days: gastrulation takes hours (fig. 5.3: 180 min); 100000 min (69 days)
       // ran for minutes (found by make fuzz).
       real("t_end_min", "min", 0.0, 14400.0, "360.0",
            "t_end, simulated time; a whole number of dt_s"),
       real("profile_every_min", "min", 0.0, std::nullopt, "30.0",
            "profiles.csv interval, a whole number of dt_s (0 = t = 0 and t_end only)"),
       real("diffusion_um2_per_s", "µm²/s", 1e-12, std::nullopt, "3.2",
            "D, diffusion coefficient of S_e"),
       real("eps_e_per_s", "1/s", 0.0, std::nullopt, "1e-4", "ε_e, extracellular clearance"),
       real("eps_i_per_s", "1/s", 0.0, std::nullopt, "75e-4", "ε_i, intracellular clearance"),
       real("eps_i_m_per_s", "1/s", 0.0, std::nullopt, "1e-4",
            "ε_i^m, clearance of the mature intracellular form"),
       real("c_per_s", "1/s", 0.0, std::nullopt, "200e-4", "c, synthesis activation rate"),
       real("s_per_s", "1/s", 0.0, std::nullopt, "1e-4", "s, secretion rate"),
       real("k_l_per_mol_s", "L/(mol·s)", 0.0, std::nullopt, "1e4",
            "k, maturation rate k·F (model-spec §0: 1e4, not the printed 1e-4)"),
       real("h_e_mol_per_l", "mol/L", 1e-30, std::nullopt, "4.15e-10",
            "h_e, S_e at half-maximal synthesis activation"),
       real("m_e_mol_per_l", "mol/L", 0.0, std::nullopt, "8.3e-10",
            "m_e, S_e at which all receptors are occupied"),
       real("threshold_mol_per_l", "mol/L", 0.0, std::nullopt, "4.15e-10",
            "S_e^threshold of the readouts x_signal(t), t_signal(x) (§5.5.1)")}};
  return s;
}

toml::table NodalScenario::resolved() const {
  toml::table root;
  root.insert("nodal", nodal.table());
  return root;
}

bool is_nodal_scenario(const toml::table& root) {
  return root.contains("nodal");
}

bool is_nodal_scenario_file(const std::string& path) {
  if (path.empty()) return false;
  try {
    return is_nodal_scenario(load_toml_file(path));
  } catch (const InputError&) {
    return false;
  }
}

NodalScenario load_nodal_scenario(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  return load_nodal_scenario_table(load_toml_file(path), path, overrides);
}

NodalScenario load_nodal_scenario_table(toml::table root, const std::string& file,
                                        const std::vector<std::string>& overrides) {
  for (const std::string& text : overrides) apply_override(root, parse_override(text));
  for (const auto& [key, node] : root) {
    const std::string name(key.str());
    if (std::find(kNodalSections.begin(), kNodalSections.end(), name) != kNodalSections.end()) {
      continue;
    }
    std::string message = "unknown section '" + name + "' in a Nodal scenario";
    message +=
        did_you_mean(name, kNodalSections, " (a scenario with a [nodal] table has only [nodal])");
    throw error_at(node, file, name, message);
  }
  const toml::node* node = root.get("nodal");
  if (node == nullptr || !node->is_table()) {
    const toml::node& where = node ? *node : static_cast<const toml::node&>(root);
    throw error_at(where, file, "nodal", "'nodal' must be a table ([nodal])");
  }
  return convert(file, validate_object(*node->as_table(), nodal_spec(), file, "nodal", {}));
}

}  // namespace cellmatrix
