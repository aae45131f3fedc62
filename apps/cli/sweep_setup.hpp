// Before and after the runs of a sweep (on the only process, or on MPI rank 0):
//
// prepare_sweep checks everything up front, so that bad input runs nothing: the scenario with
// the --set values, each varied value on its own (an error names it: `error: --vary KEY=VALUE:
// ...`), then every combination, loaded and built as a run would be. It then opens the sweep
// folder: DIR/sweep.json records the scenario text, --set, --mcs, --vary and --replicates; a
// folder holding a different sweep is refused, an existing one of the same sweep resumed
// (after removing the temporary files of tables a killed sweep was writing).
// A run is finished when its summary.json (written last) holds the run's seed and its
// scenario.toml, less [provenance], is the run's resolved scenario; other run folders are
// redone from scratch. finish_sweep writes the final tables and reports.
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "sweep_command.hpp"
#include "sweep_runs.hpp"

namespace cellmatrix::cli {

// A sweep that cannot start: printed as `error: MESSAGE`; exit status 2 (bad input) or 1.
class SweepError : public std::runtime_error {
 public:
  SweepError(int exit_status, const std::string& message)
      : std::runtime_error(message), exit_status_(exit_status) {}
  int exit_status() const { return exit_status_; }

 private:
  int exit_status_;
};

// An exclusive lock (flock) on DIR/sweep.lock for the life of the sweep: the same command
// started twice is refused instead of two processes interleaving their runs and tables.
class SweepLock {
 public:
  explicit SweepLock(const std::filesystem::path& dir);  // throws SweepError if held
  ~SweepLock();
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  int fd_ = -1;
};

struct PreparedSweep {
  std::shared_ptr<const SweepLock> lock;
  SweepSpec spec;
  std::vector<RunRecord> records;   // one per run, in run order; the finished ones kDone
  std::vector<std::size_t> to_run;  // the unfinished runs, in run order
};

// The plan of `options` (no file access). Throws SweepError for a malformed --vary.
SweepPlan sweep_plan(const SweepOptions& options);

// Validates, creates DIR (with sweep.json) or checks that it holds this sweep, and finds the
// finished runs. Throws SweepError.
PreparedSweep prepare_sweep(const SweepOptions& options);

// One line on stderr before the runs start (unless quiet).
void announce_sweep(const PreparedSweep& sweep, int jobs, int ranks, bool quiet);

// Writes the final tables and reports; returns the exit status (0 all done, 1 otherwise).
int finish_sweep(const PreparedSweep& sweep, SweepLedger& ledger);

}  // namespace cellmatrix::cli
