// `cellmatrix run|validate` for Nodal scenarios (a [nodal] table: the 1D Nodal/FurinA model of
// thesis ch. 5, scenario/nodal_section.hpp). main.cpp dispatches here before run_command.
//
// Run folder: scenario.toml (resolved + [provenance]), signal.csv (x_signal(t), every step),
// profiles.csv (S_i, S_i^m, S_e at every node every profile_every_min, t = 0 included),
// t_signal.csv (t_signal(x), every node) and summary.json, written last. The whole run is
// computed before anything is written (it takes well under a second at table 5.1's grid), and
// every file appears only complete: the tables grow as .partial files and are renamed at the
// end, and a failure removes the .partial files it leaves, so a failed run folder holds only
// complete files and no summary.json.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "cellmatrix/core/build_info.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/io/atomic_file.hpp"
#include "cellmatrix/io/csv_writer.hpp"
#include "cellmatrix/scenario/nodal_section.hpp"
#include "commands.hpp"

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

constexpr double kSecondsPerMinute = 60.0;

toml::table provenance(const std::string& file) {
  toml::table p;
  p.insert("version", CELLMATRIX_VERSION);
  p.insert("git_hash", CELLMATRIX_GIT_HASH);
  p.insert("scenario_file", file);
  p.insert("model", "nodal");
  return p;
}

// The resolved [nodal] table as JSON (its values are numbers and choice strings only).
nlohmann::json parameters_json(const toml::table& table) {
  nlohmann::json j = nlohmann::json::object();
  for (const auto& [key, node] : table) {
    const std::string name(key.str());
    if (const auto* real = node.as_floating_point()) {
      j[name] = real->get();
    } else if (const auto* integer = node.as_integer()) {
      j[name] = integer->get();
    } else if (const auto* text = node.as_string()) {
      j[name] = text->get();
    }
  }
  return j;
}

nlohmann::json finite_or_null(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json summary(const NodalScenario& s, const nodal::NodalRun& run, double wall_seconds) {
  const nodal::NodalParameters& p = s.parameters;
  nlohmann::json j;
  j["model"] = "nodal";
  j["version"] = CELLMATRIX_VERSION;
  j["git_hash"] = CELLMATRIX_GIT_HASH;
  j["scenario_file"] = s.file;
  j["parameters"] = parameters_json(s.nodal.table());
  j["nodes"] = run.t_signal_s.size();
  j["steps"] = s.steps;
  j["wall_time_s"] = wall_seconds;
  j["newton_iterations_max"] = run.max_newton_iterations;
  j["max_relative_residual"] = run.max_relative_residual;
  // t_signal at the far end x = L: when the signal has crossed the whole domain (§5.5.2's
  // calibration target: between 180 and 360 min at F = 1e-6).
  j["length_um"] = p.length_um;
  j["time_to_reach_length_min"] = finite_or_null(run.t_signal_s.back() / kSecondsPerMinute);
  const double x_end = run.x_signal_um.back();
  j["x_signal_end_um"] =
      x_end == nodal::kNoSignal ? nlohmann::json(nullptr) : nlohmann::json(x_end);
  j["total_s_e_end_mol_per_l_um"] = run.total_s_e.back();
  // The linearised model (eq. 5.9-5.11): α (text after eq. 5.20) and, where it has a steady
  // state (α < 0), its total extracellular Spaw N_e = −P/α (eq. 5.39).
  const double alpha = nodal::linear_alpha(p);
  j["linearised"] = {
      {"alpha_per_s", alpha},
      {"n_e_steady_mol_per_l_um",
       alpha < 0.0 ? nlohmann::json(nodal::linear_total_s_e(p)) : nlohmann::json(nullptr)}};
  return j;
}

// The three tables, each complete or absent: rows go to .partial files, which are renamed only
// once every table is written.
void write_tables(const fs::path& out, const nodal::NodalRun& run, double dx_um) {
  std::vector<CsvWriter> tables;
  tables.reserve(3);
  try {
    tables.emplace_back(out / "signal.csv", std::vector<std::string>{"time_min", "x_signal_um"});
    tables.emplace_back(out / "profiles.csv",
                        std::vector<std::string>{"time_min", "x_um", "S_i", "S_i_mature", "S_e"});
    tables.emplace_back(out / "t_signal.csv", std::vector<std::string>{"x_um", "t_signal_min"});
    CsvWriter& signal = tables[0];
    for (std::size_t i = 0; i < run.times_s.size(); ++i) {
      const double t_min = run.times_s[i] / kSecondsPerMinute;
      if (run.x_signal_um[i] == nodal::kNoSignal) {
        signal.row({t_min, ""});  // no node above the threshold
      } else {
        signal.row({t_min, run.x_signal_um[i]});
      }
    }
    CsvWriter& profiles = tables[1];
    for (std::size_t r = 0; r < run.profiles.size(); ++r) {
      const nodal::NodalState& state = run.profiles[r];
      const double t_min = run.record_times_s[r] / kSecondsPerMinute;
      for (std::size_t j = 0; j < state.s_e.size(); ++j) {
        profiles.row(
            {t_min, static_cast<double>(j) * dx_um, state.s_i[j], state.s_i_m[j], state.s_e[j]});
      }
    }
    CsvWriter& t_signal = tables[2];
    for (std::size_t j = 0; j < run.t_signal_s.size(); ++j) {
      const double x = static_cast<double>(j) * dx_um;
      if (std::isinf(run.t_signal_s[j])) {
        t_signal.row({x, ""});  // never above the threshold
      } else {
        t_signal.row({x, run.t_signal_s[j] / kSecondsPerMinute});
      }
    }
    for (CsvWriter& table : tables) table.finalize();
  } catch (...) {
    // A writer destroyed unfinalized keeps its .partial for inspection (a crash mid-run); here
    // the whole run is in memory, so an incomplete table is of no use and is removed.
    // (A writer still open goes on writing its buffer to the unlinked file, harmlessly.)
    for (const CsvWriter& table : tables) {
      if (table.finalized()) continue;
      std::error_code ignored;
      fs::remove(table.partial_path(), ignored);
    }
    throw;
  }
}

// --seed and --mcs belong to the CPM: the Nodal model is deterministic and runs in time steps.
std::optional<std::string> unsupported_option(const RunOptions& options) {
  if (options.mcs) {
    return "--mcs does not apply to a Nodal scenario (it has no Monte Carlo steps); set the "
           "simulated time with --set nodal.t_end_min=MINUTES";
  }
  if (options.seed) {
    return "--seed does not apply to a Nodal scenario (the model is deterministic)";
  }
  return std::nullopt;
}

}  // namespace

bool is_nodal_scenario(const std::string& file) {
  return is_nodal_scenario_file(file);
}

int nodal_run_command(const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (const auto problem = unsupported_option(options)) {
    std::fprintf(stderr, "error: %s\n", problem->c_str());
    return 2;
  }
  std::optional<NodalScenario> scenario;
  try {
    scenario.emplace(load_nodal_scenario(options.scenario, options.overrides));
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  }
  const fs::path out = options.out.empty() ? fs::path("runs") / fs::path(options.scenario).stem()
                                           : fs::path(options.out);
  const nodal::NodalParameters& p = scenario->parameters;
  try {
    if (!options.quiet) {
      std::fprintf(stderr,
                   "cellmatrix %s: Nodal/FurinA 1D, %zu nodes, %zu steps of %g s (%g min), F = "
                   "%g mol/L, %s production\n",
                   CELLMATRIX_VERSION, p.n_intervals() + 1, scenario->steps, p.dt_s,
                   p.t_end_s / kSecondsPerMinute, p.furin_mol_per_l,
                   scenario->nodal.text("production").c_str());
    }
    // The solver throws std::invalid_argument only for inputs the validation already refused.
    const nodal::NodalRun run = nodal::simulate(p, scenario->production, scenario->record_every);
    fs::create_directories(out);
    // summary.json marks a complete run: a stale one from an earlier run into this folder goes
    // first, so that a failure below does not leave a folder that looks complete.
    fs::remove(out / "summary.json");
    toml::table resolved = scenario->resolved();
    resolved.insert("provenance", provenance(options.scenario));
    write_file_atomically(out / "scenario.toml", format_toml(resolved));
    write_tables(out, run, p.length_um / static_cast<double>(p.n_intervals()));
    const double wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    write_file_atomically(out / "summary.json",
                          summary(*scenario, run, wall_seconds).dump(2) + "\n");
    std::printf("outputs: %s\n", out.string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

int nodal_validate_command(const std::string& file, const std::vector<std::string>& overrides) {
  try {
    const NodalScenario s = load_nodal_scenario(file, overrides);
    std::printf("%s: ok (Nodal/FurinA 1D: %zu nodes, %zu steps of %g s, F = %g mol/L)\n",
                file.c_str(), s.parameters.n_intervals() + 1, s.steps, s.parameters.dt_s,
                s.parameters.furin_mol_per_l);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  }
  return 0;
}

}  // namespace cellmatrix::cli
