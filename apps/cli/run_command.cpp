// `cellmatrix run` and `cellmatrix validate`.
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "cellmatrix/core/error.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "commands.hpp"
#include "run_folder.hpp"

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

// A new run goes into an empty (or missing) folder: one that holds anything is refused unless
// --overwrite, which empties it — and only a folder that is a run folder (has scenario.toml),
// so that a mistyped --out cannot delete unrelated files. (Writing over a finished run left
// its old frames, VTIs and metrics.csv beside the new ones.)
void prepare_out_folder(const fs::path& out, bool overwrite) {
  std::error_code error;
  if (!fs::exists(out, error)) return;
  if (!fs::is_directory(out, error)) {
    throw InputError(out.string(), 0, "", "--out names a file, not a folder");
  }
  if (fs::is_empty(out, error)) return;
  if (!overwrite) {
    throw InputError(out.string(), 0, "",
                     "the run folder is not empty; use another --out, or --overwrite to replace "
                     "the run in it");
  }
  if (!fs::exists(out / "scenario.toml", error)) {
    throw InputError(out.string(), 0, "",
                     "--overwrite empties only a run folder (one with a scenario.toml), and this "
                     "folder has none; nothing was removed");
  }
  const RunLock lock(out);  // not while another process runs in it
  for (const auto& entry : fs::directory_iterator(out)) {
    if (entry.path().filename() != "run.lock") fs::remove_all(entry.path());
  }
}

// run_into_folder with SIGINT/SIGTERM stopping it cleanly, its outcome reported as one line:
// "outputs: DIR" and 0; bad input found in the folder (it is locked, or holds a link) 2; an
// interrupted run 130; any other failure 1.
int run_and_report(const Scenario& scenario, Simulation& simulation, const fs::path& out,
                   const RunFolderOptions& folder) {
  install_interrupt_handlers();
  try {
    run_into_folder(scenario, simulation, out, folder);
    std::printf("outputs: %s\n", out.string().c_str());
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  } catch (const RunInterrupted& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 130;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace

// `cellmatrix run --resume RUN_DIR`: the scenario is the run folder's resolved scenario.toml
// (seed, MCS and overrides included), the state its checkpoint.bin.
int resume_command(const RunOptions& options) {
  const auto setup_start = std::chrono::steady_clock::now();
  if (!options.scenario.empty() || !options.overrides.empty() || options.seed || options.mcs ||
      !options.out.empty()) {
    std::fprintf(stderr,
                 "error: --resume RUN_DIR takes no scenario, --set, --seed, --mcs or --out: the "
                 "run folder's scenario.toml holds them\n");
    return 2;
  }
  const fs::path out = options.resume;
  std::optional<Scenario> scenario;
  std::optional<Simulation> simulation;
  try {
    if (!fs::is_regular_file(out / "checkpoint.bin")) {
      throw InputError((out / "checkpoint.bin").string(), 0, "",
                       "no checkpoint to resume from (run with --checkpoint-every K)");
    }
    scenario = load_scenario((out / "scenario.toml").string());
    // summary.json and provenance name the scenario the run started from.
    const toml::table resolved = toml::parse_file((out / "scenario.toml").string());
    scenario->file = resolved["provenance"]["scenario_file"].value_or(scenario->file);
    simulation.emplace(build_simulation(*scenario));
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  } catch (const toml::parse_error& e) {
    std::fprintf(stderr, "error: %s: %s\n", (out / "scenario.toml").c_str(),
                 std::string(e.description()).c_str());
    return 2;
  }
  RunFolderOptions folder{options.quiet, setup_start};
  folder.checkpoint_every = options.checkpoint_every;
  folder.resume = true;
  return run_and_report(*scenario, *simulation, out, folder);
}

int run_command(const RunOptions& options) {
  if (!options.resume.empty()) return resume_command(options);
  const auto setup_start = std::chrono::steady_clock::now();
  ScenarioOptions scenario_options{options.overrides, options.seed, options.mcs};
  std::optional<Scenario> scenario;
  std::optional<Simulation> simulation;
  // Validation and the initial configuration come before the run folder exists, so that bad
  // input leaves nothing behind.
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
    prepare_out_folder(out, options.overwrite);
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  }
  RunFolderOptions folder{options.quiet, setup_start};
  folder.checkpoint_every = options.checkpoint_every;
  return run_and_report(*scenario, *simulation, out, folder);
}

int validate_command(const std::string& file, const std::vector<std::string>& overrides) {
  try {
    const Scenario s = load_scenario(file, {overrides, std::nullopt, std::nullopt});
    const Simulation simulation = build_simulation(s);
    std::printf("%s: ok (%d×%d lattice, %u cells, %zu energy terms, %lld MCS)\n", file.c_str(),
                simulation.state().lattice().width(), simulation.state().lattice().height(),
                simulation.state().cells().cell_count() - 1, s.energy().size(),
                static_cast<long long>(s.mcs()));
  } catch (const InputError& e) {
    std::fprintf(stderr, "error: %s\n", e.located_message().c_str());
    return 2;
  }
  return 0;
}

}  // namespace cellmatrix::cli
