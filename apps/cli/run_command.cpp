#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cellmatrix/io/atomic_file.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "cellmatrix/scenario/validate.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "run_observers.hpp"

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

Scenario load(const std::string& file, const ScenarioOptions& options) {
  if (file.empty()) return load_scenario_text(default_scenario_text(), "<default>", ".", options);
  return load_scenario(file, options);
}

std::string scenario_stem(const std::string& file) {
  return file.empty() ? "default" : fs::path(file).stem().string();
}

toml::table provenance(const Simulation& simulation, const std::string& file) {
  toml::table p;
  p.insert("version", CELLMATRIX_VERSION);
  p.insert("git_hash", CELLMATRIX_GIT_HASH);
  p.insert("seed", static_cast<std::int64_t>(simulation.seed()));
  p.insert("scenario_file", file.empty() ? "<default>" : file);
  toml::array phases;
  for (const std::string& name : simulation.phase_names()) phases.push_back(name);
  p.insert("phases", std::move(phases));
  return p;
}

nlohmann::json summary(const Simulation& simulation, const Scenario& s, double setup_seconds,
                       double run_seconds) {
  nlohmann::json j;
  j["version"] = CELLMATRIX_VERSION;
  j["git_hash"] = CELLMATRIX_GIT_HASH;
  j["seed"] = simulation.seed();
  j["scenario_file"] = s.file;
  const Lattice& lattice = simulation.state().lattice();
  j["lattice"] = {{"width", lattice.width()},
                  {"height", lattice.height()},
                  {"spacing_um", s.lattice.real("spacing")},
                  {"boundary_x", s.lattice.text("boundary_x")},
                  {"boundary_y", s.lattice.text("boundary_y")}};
  j["mcs"] = simulation.mcs();
  j["cells"] = simulation.state().cells().cell_count() - 1;
  j["wall_time_s"] = setup_seconds + run_seconds;
  nlohmann::json phases = nlohmann::json::array();
  phases.push_back({{"name", "setup"}, {"seconds", setup_seconds}});
  for (const PhaseTiming& t : simulation.phase_timings()) {
    phases.push_back({{"name", t.name}, {"seconds", t.seconds}});
  }
  phases.push_back({{"name", "observers"}, {"seconds", simulation.observer_seconds()}});
  j["time_per_phase"] = phases;
  if (const CpmSweep* sweep = simulation.cpm_sweep()) {
    const SweepStatistics& t = sweep->totals();
    j["copy_attempts"] = t.attempts;
    j["copy_attempts_between_cells"] = t.evaluated;
    j["copies_vetoed"] = t.vetoed;
    j["copies_accepted"] = t.accepted;
    j["acceptance_rate"] = t.attempts ? static_cast<double>(t.accepted) / t.attempts : 0.0;
    j["acceptance_rate_between_cells"] =
        t.evaluated ? static_cast<double>(t.accepted) / t.evaluated : 0.0;
    j["accepted_delta_energy"] = t.accepted_delta_energy;
    double sweep_seconds = 0;
    for (const PhaseTiming& p : simulation.phase_timings()) {
      if (p.name == "cpm_sweep") sweep_seconds = p.seconds;
    }
    j["copy_attempts_per_s"] = sweep_seconds > 0 ? t.attempts / sweep_seconds : 0.0;
  }
  if (const Substrate* substrate = simulation.substrate()) {
    j["substrate"] = {{"solver", std::string(substrate->solver().name())},
                      {"solves", substrate->solves()},
                      {"setup_seconds", substrate->setup_seconds()},
                      {"iterations", substrate->total_iterations()},
                      {"max_relative_residual", substrate->max_residual()},
                      {"solve_seconds", substrate->total_solve_seconds()},
                      {"last_relative_residual", substrate->last_report().relative_residual}};
  }
  nlohmann::json energy = nlohmann::json::object();
  double total = 0;
  for (const auto& [name, value] : simulation.hamiltonian().energy_breakdown(simulation.state())) {
    energy[name] = value;
    total += value;
  }
  j["final_energy"] = energy;
  j["final_energy_total"] = total;
  return j;
}

}  // namespace

int run_command(const RunOptions& options) {
  const auto setup_start = std::chrono::steady_clock::now();
  ScenarioOptions scenario_options{options.overrides, options.seed, options.mcs};
  std::optional<Scenario> scenario;
  std::optional<Simulation> simulation;
  try {
    scenario = load(options.scenario, scenario_options);
    simulation.emplace(build_simulation(*scenario));
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  }
  const fs::path out = options.out.empty() ? fs::path("runs") / scenario_stem(options.scenario)
                                           : fs::path(options.out);
  try {
    fs::create_directories(out);
    toml::table resolved = scenario->resolved();
    resolved.insert("provenance", provenance(*simulation, options.scenario));
    write_file_atomically(out / "scenario.toml", format_toml(resolved));
    add_observers(*simulation, *scenario, out);
    if (!options.quiet) {
      std::string phases;
      for (const std::string& p : simulation->phase_names())
        phases += (phases.empty() ? "" : " → ") + p;
      std::fprintf(stderr, "cellmatrix %s: %lld MCS on %d×%d, %u cells, seed %llu\nphases: %s\n",
                   CELLMATRIX_VERSION, static_cast<long long>(scenario->mcs()),
                   simulation->state().lattice().width(), simulation->state().lattice().height(),
                   simulation->state().cells().cell_count() - 1,
                   static_cast<unsigned long long>(simulation->seed()), phases.c_str());
    }
    const double setup_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - setup_start).count();
    Progress progress(scenario->mcs(), options.quiet);
    const auto run_start = std::chrono::steady_clock::now();
    simulation->run(scenario->mcs(), [&](std::int64_t done) { progress.update(done); });
    progress.finish();
    simulation->finish();
    const double run_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - run_start).count();
    write_file_atomically(
        out / "summary.json",
        summary(*simulation, *scenario, setup_seconds, run_seconds).dump(2) + "\n");
    std::printf("outputs: %s\n", out.string().c_str());
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

int validate_command(const std::string& file, const std::vector<std::string>& overrides) {
  try {
    const Scenario s = load_scenario(file, {overrides, std::nullopt, std::nullopt});
    const Simulation simulation = build_simulation(s);
    std::printf("%s: ok (%d×%d lattice, %u cells, %zu energy terms, %lld MCS)\n", file.c_str(),
                simulation.state().lattice().width(), simulation.state().lattice().height(),
                simulation.state().cells().cell_count() - 1, s.energy.size(),
                static_cast<long long>(s.mcs()));
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  }
  return 0;
}

}  // namespace cellmatrix::cli
