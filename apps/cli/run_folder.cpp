#include "run_folder.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>

#include "cellmatrix/core/build_info.hpp"
#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/io/atomic_file.hpp"
#include "progress.hpp"
#include "run_observers.hpp"

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

toml::table provenance(const Simulation& simulation, const Scenario& s) {
  toml::table p;
  p.insert("version", CELLMATRIX_VERSION);
  p.insert("git_hash", CELLMATRIX_GIT_HASH);
  p.insert("seed", static_cast<std::int64_t>(simulation.seed()));
  p.insert("scenario_file", s.file);
  toml::array phases;
  for (const std::string& name : simulation.phase_names()) phases.push_back(name);
  p.insert("phases", std::move(phases));
  return p;
}

void print_header(const Simulation& simulation, const Scenario& s) {
  std::string phases;
  for (const std::string& p : simulation.phase_names()) phases += (phases.empty() ? "" : " → ") + p;
  std::fprintf(stderr, "cellmatrix %s: %lld MCS on %d×%d, %u cells, seed %llu\nphases: %s\n",
               CELLMATRIX_VERSION, static_cast<long long>(s.mcs()),
               simulation.state().lattice().width(), simulation.state().lattice().height(),
               simulation.state().cells().cell_count() - 1,
               static_cast<unsigned long long>(simulation.seed()), phases.c_str());
}

nlohmann::json sweep_statistics(const Simulation& simulation, const CpmSweep& sweep) {
  const SweepStatistics& t = sweep.totals();
  nlohmann::json j;
  j["copy_attempts"] = t.attempts;
  j["copy_attempts_between_cells"] = t.evaluated;
  j["copies_vetoed"] = t.vetoed;
  j["copies_accepted"] = t.accepted;
  j["acceptance_rate"] = t.attempts ? static_cast<double>(t.accepted) / t.attempts : 0.0;
  j["acceptance_rate_between_cells"] =
      t.evaluated ? static_cast<double>(t.accepted) / t.evaluated : 0.0;
  j["accepted_delta_energy"] = t.accepted_delta_energy;
  j["accepted_bias_work"] = t.accepted_bias_work;
  double sweep_seconds = 0;
  for (const PhaseTiming& p : simulation.phase_timings()) {
    if (p.name == "cpm_sweep") sweep_seconds = p.seconds;
  }
  j["copy_attempts_per_s"] = sweep_seconds > 0 ? t.attempts / sweep_seconds : 0.0;
  return j;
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
                  {"spacing_um", s.lattice().real("spacing")},
                  {"boundary_x", s.lattice().text("boundary_x")},
                  {"boundary_y", s.lattice().text("boundary_y")}};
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
  if (const CpmSweep* sweep = simulation.cpm_sweep())
    j.update(sweep_statistics(simulation, *sweep));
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

nlohmann::json run_into_folder(const Scenario& scenario, Simulation& simulation,
                               const fs::path& out, const RunFolderOptions& options) {
  fs::create_directories(out);
  const fs::path checkpoint = out / "checkpoint.bin";
  std::string scenario_text;
  if (options.resume) {
    scenario_text = read_text(out / "scenario.toml");
  } else {
    toml::table resolved = scenario.resolved();
    resolved.insert("provenance", provenance(simulation, scenario));
    scenario_text = format_toml(resolved);
    write_file_atomically(out / "scenario.toml", scenario_text);
  }
  add_observers(simulation, scenario, out);
  // A checkpoint belongs to this scenario.toml: resuming with another one is refused.
  simulation.set_scenario_hash(content_hash(scenario_text));
  if (options.resume) {
    simulation.read_checkpoint(checkpoint);
    if (!options.quiet) {
      std::fprintf(stderr, "resuming %s at MCS %lld of %lld\n", out.string().c_str(),
                   static_cast<long long>(simulation.mcs()),
                   static_cast<long long>(scenario.mcs()));
    }
  }
  if (!options.quiet) print_header(simulation, scenario);
  const double setup_seconds = seconds_since(options.setup_start);
  const std::int64_t remaining = std::max<std::int64_t>(scenario.mcs() - simulation.mcs(), 0);
  // Counted in the run's own MCS (on_step passes the simulation's MCS): a resumed run shows
  // "mcs 11600/20000", its rate and ETA over what is left.
  Progress progress(simulation.mcs(), scenario.mcs(), options.quiet);
  const auto run_start = std::chrono::steady_clock::now();
  // Checkpoints are written after the observers of that MCS (on_step), so that a resumed run
  // neither repeats nor skips an observation.
  simulation.run(remaining, [&](std::int64_t done) {
    progress.update(done);
    const std::int64_t k = options.checkpoint_every;
    if (k > 0 && simulation.mcs() % k == 0 && simulation.mcs() < scenario.mcs()) {
      simulation.write_checkpoint(checkpoint);
    }
  });
  progress.finish();
  simulation.finish();
  fs::remove(checkpoint);
  const double run_seconds = seconds_since(run_start);
  nlohmann::json result = summary(simulation, scenario, setup_seconds, run_seconds);
  write_file_atomically(out / "summary.json", result.dump(2) + "\n");
  return result;
}

}  // namespace cellmatrix::cli
