#include "run_folder.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "cellmatrix/core/build_info.hpp"
#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/error.hpp"
#include "cellmatrix/core/validate.hpp"
#include "cellmatrix/coupling/cell_division.hpp"
#include "cellmatrix/coupling/field_phase.hpp"
#include "cellmatrix/coupling/matrix_remodelling.hpp"
#include "cellmatrix/io/atomic_file.hpp"
#include "progress.hpp"
#include "run_observers.hpp"

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

volatile std::sig_atomic_t g_interrupt_signal = 0;

// One walk over the folder: symbolic links inside it (a `frames` link, a `cells.csv.partial`
// link) made the run write through them, outside the folder, so they are refused; NAME.tmp.PID
// files of a process killed mid-write (io/atomic_file.cpp's names) are removed.
void check_and_clean_folder(const fs::path& out) {
  std::vector<fs::path> stale;
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    if (entry.is_symlink()) {
      throw InputError(entry.path().string(), 0, "",
                       "is a symbolic link inside the run folder; cellmatrix does not write "
                       "through links (remove it, or use another --out)");
    }
    if (entry.is_regular_file() &&
        entry.path().filename().string().find(".tmp.") != std::string::npos) {
      stale.push_back(entry.path());
    }
  }
  for (const fs::path& path : stale) fs::remove(path);
}

// Points `key` of `table` at inputs/NN_NAME, the copy the run folder keeps of the file it
// names (relative to the scenario's folder), and lists the copy.
void bundle_file(toml::table& table, const std::string& key, const Scenario& s,
                 std::vector<BundledInput>& inputs) {
  const std::string named = table[key].value_or(std::string());
  if (named.empty()) return;
  fs::path source = named;
  if (source.is_relative()) source = fs::path(s.directory) / source;
  const fs::path copy =
      fs::path("inputs") / fmt::format("{:02d}_{}", inputs.size(), source.filename().string());
  table.insert_or_assign(key, copy.string());
  inputs.push_back({source, copy});
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path.string());
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Writes each listed input's copy into `out` (as every output: temp file, rename, no links).
void copy_inputs(const std::vector<BundledInput>& inputs, const fs::path& out) {
  if (inputs.empty()) return;
  fs::create_directories(out / "inputs");
  for (const BundledInput& input : inputs) {
    write_file_atomically(out / input.copy, read_text(input.source));
  }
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
    if (const HyperelasticSolver* newton = substrate->hyperelasticity()) {
      // A hyperelastic matrix: `iterations` are the flexible-CG steps of its Newton solves.
      j["substrate"]["material"] = std::string(stiffening_law_name(newton->params().law));
      j["substrate"]["newton_iterations"] = newton->total_newton_iterations();
      j["substrate"]["max_newton_iterations"] = newton->max_newton_iterations();
    }
  }
  // Chemical fields: the amount and its ledger (released from a latent pool counts as
  // secreted), and the pool left in the matrix.
  for (const FieldPhase* phase : simulation.phases_of<FieldPhase>()) {
    const ReactionDiffusion& field = phase->field();
    const std::string name(phase->name().substr(phase->name().find(':') + 1));
    nlohmann::json f = {{"total", field.total()},
                        {"secreted", field.ledger().secreted},
                        {"decayed", field.ledger().decayed},
                        {"lost", field.ledger().lost}};
    if (simulation.fields().has(name + "_latent")) {
      f["latent_remaining"] = simulation.fields().get<double>(name + "_latent").real_sum();
    }
    j["fields"][name] = f;
  }
  if (simulation.fields().has("matrix_density")) {
    // Remodelling: the mean density under the cells and in the free matrix at the end.
    const DensitySplit density =
        density_split(simulation.fields().get<double>("matrix_density"), lattice);
    j["matrix_density"] = {{"under_cells_mean", density.under_cells},
                           {"medium_mean", density.free_matrix},
                           {"mean", density.mean}};
  }
  if (const auto* proliferation = simulation.phase<ProliferationPhase>()) {
    j["proliferation"] = {{"divisions", proliferation->divisions()},
                          {"postponed", proliferation->postponed()}};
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

void install_interrupt_handlers() {
  struct sigaction action {};
  action.sa_handler = [](int signal) { g_interrupt_signal = signal; };
  sigemptyset(&action.sa_mask);
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

toml::table run_folder_scenario(const Scenario& scenario, std::vector<BundledInput>* inputs) {
  toml::table resolved = scenario.resolved();
  std::vector<BundledInput> listed;
  if (toml::array* init = resolved["init"].as_array()) {
    for (toml::node& node : *init) {
      toml::table* t = node.as_table();
      if (t != nullptr && (*t)["type"].value_or(std::string()) == "image") {
        bundle_file(*t, "file", scenario, listed);
      }
    }
  }
  if (toml::table* substrate = resolved["substrate"].as_table()) {
    if ((*substrate)["modulus"].value_or(std::string()) == "file") {
      bundle_file(*substrate, "modulus_file", scenario, listed);
    }
  }
  if (inputs != nullptr) *inputs = std::move(listed);
  return resolved;
}

RunLock::RunLock(const fs::path& dir) : path_(dir / "run.lock") {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
  if (fd_ < 0) {
    throw InputError(path_.string(), 0, "",
                     std::string("cannot create the run's lock file: ") + std::strerror(errno));
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd_);
    fd_ = -1;
    throw InputError(dir.string(), 0, "",
                     "the run folder is in use by another cellmatrix process (" + path_.string() +
                         " is locked); wait for it, or use another --out");
  }
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  std::error_code ignored;
  fs::remove(path_, ignored);  // a finished folder holds only the run's own files
  ::close(fd_);                // releases the lock
}

nlohmann::json run_into_folder(const Scenario& scenario, Simulation& simulation,
                               const fs::path& out, const RunFolderOptions& options) {
  fs::create_directories(out);
  const RunLock lock(out);
  check_and_clean_folder(out);
  const fs::path checkpoint = out / "checkpoint.bin";
  std::string scenario_text;
  if (options.resume) {
    scenario_text = read_text(out / "scenario.toml");
    // Verified before any observer opens (and truncates) a table: a refused resume leaves the
    // folder as it was, so a good checkpoint elsewhere or a fixed binary can still resume it.
    simulation.set_scenario_hash(content_hash(scenario_text));
    simulation.verify_checkpoint(checkpoint);
  } else {
    std::vector<BundledInput> inputs;
    toml::table resolved = run_folder_scenario(scenario, &inputs);
    copy_inputs(inputs, out);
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
    if (const int signal = g_interrupt_signal; signal != 0) {
      throw RunInterrupted(fmt::format(
          "interrupted by signal {} after MCS {} of {}{}", signal, simulation.mcs(), scenario.mcs(),
          options.checkpoint_every > 0 ? " (cellmatrix run --resume continues from the last "
                                         "checkpoint)"
                                       : ""));
    }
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
