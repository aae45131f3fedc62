// One scenario run into a run folder: the sequence shared by `cellmatrix run` and every run of
// `cellmatrix sweep`:
//   scenario.toml (resolved, with [provenance]) → observers (run_observers.hpp) → run →
//   finish (tables renamed from .partial) → summary.json
// summary.json is written last, so a folder holding a summary.json is complete. Nothing here
// touches process-wide state, so several runs may go at once on different threads, each into
// its own folder.
#pragma once

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix::cli {

struct RunFolderOptions {
  bool quiet = true;  // false: the run header and a progress bar on stderr
  // Where the setup time of summary.json starts (the caller loads and builds before).
  std::chrono::steady_clock::time_point setup_start = std::chrono::steady_clock::now();
  // > 0: write out/checkpoint.bin (the complete state, Simulation::write_checkpoint) after
  // every K-th MCS; it is removed when the run completes.
  std::int64_t checkpoint_every = 0;
  // Continue the run in `out` from out/checkpoint.bin instead of starting it: scenario.toml is
  // kept (the scenario must be the one loaded from it), the tables continue from the sizes the
  // checkpoint records, and the files end bit-identical to an uninterrupted run's (except the
  // wall times in summary.json).
  bool resume = false;
};

// Set from SIGINT/SIGTERM handlers (install_interrupt_handlers): a run stops after the MCS it
// is computing, with its files whole (RunInterrupted), instead of dying mid-write.
void install_interrupt_handlers();
struct RunInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The rules of a run folder (README, "Run folders"), checked by run_into_folder:
//   - an exclusive lock, DIR/run.lock (flock), for the life of the run: a second run or resume
//     into the folder is refused (InputError);
//   - nothing in the folder is a symbolic link (it would write elsewhere);
//   - leftover temporary files (NAME.tmp.PID of a killed process) are removed first.
class RunLock {
 public:
  explicit RunLock(const std::filesystem::path& dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// An input file a scenario names (an init image or CSV layout, the modulus file) and the copy
// of it a run folder keeps, relative to the folder (inputs/NN_NAME).
struct BundledInput {
  std::filesystem::path source;
  std::filesystem::path copy;
};

// The run folder's scenario.toml without [provenance]: the resolved scenario with every input
// file named by its copy, so that the folder reruns, resumes and analyses from anywhere (and a
// sweep's resume compares a run's scenario.toml with it). Lists the copies in `inputs`.
toml::table run_folder_scenario(const Scenario& scenario,
                                std::vector<BundledInput>* inputs = nullptr);

// Runs the built `simulation` of `scenario` for scenario.mcs() MCS, writing the run folder
// `out` (created if missing). Returns the summary.json contents. Throws InputError for
// semantic input problems found while wiring the observers and std::exception for I/O
// failures.
nlohmann::json run_into_folder(const Scenario& scenario, Simulation& simulation,
                               const std::filesystem::path& out, const RunFolderOptions& options);

}  // namespace cellmatrix::cli
