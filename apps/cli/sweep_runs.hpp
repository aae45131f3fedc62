// The parts of a sweep that threads and MPI ranks share: what a run is (SweepSpec), running
// one (execute_run), handing out run indices (RunDispenser), keeping the records and the two
// tables (SweepLedger) and a pool of worker threads (run_on_threads).
#pragma once

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "cellmatrix/ensemble/run_table.hpp"
#include "cellmatrix/ensemble/sweep_plan.hpp"
#include "cellmatrix/scenario/scenario.hpp"
#include "progress.hpp"

namespace cellmatrix::cli {

// Everything a worker needs to run any run of the sweep; the same on every rank.
struct SweepSpec {
  std::string scenario;                // the file as given (recorded in each run's provenance)
  std::vector<std::string> overrides;  // --set texts
  std::optional<std::int64_t> mcs;     // --mcs
  SweepPlan plan;
  std::uint64_t scenario_seed = 0;  // simulation.seed after --set: the key of every run seed
  std::filesystem::path dir;
  std::int64_t checkpoint_every = 0;  // --checkpoint-every: each run's checkpoint cadence

  std::filesystem::path run_folder(std::size_t run) const;
  std::uint64_t seed(std::size_t run) const { return run_seed(scenario_seed, run); }
  // --set texts, then the run's varied values (so they win), its seed and --mcs.
  ScenarioOptions run_options(std::size_t run) const;
};

// The CPUs this process may run on (its affinity mask: what taskset, srun --cpus-per-task or
// mpirun's binding give it), or std::thread::hardware_concurrency where that is unknown.
int default_jobs();

// Runs run `run` into its folder. An unfinished earlier attempt that left a checkpoint of the
// same scenario is resumed from it (bit-identical to an uninterrupted run); anything else it
// left is replaced.
// Never throws: a failure is a kFailed record, and its message goes to stderr.
RunRecord execute_run(const SweepSpec& spec, std::size_t run);

// Hands out each of a list of run indices once, to any number of threads.
class RunDispenser {
 public:
  explicit RunDispenser(std::vector<std::size_t> runs) : runs_(std::move(runs)) {}
  std::optional<std::size_t> take();
  std::size_t size() const { return runs_.size(); }

 private:
  std::vector<std::size_t> runs_;
  std::atomic<std::size_t> next_{0};
};

// The record of every run, and DIR/runs.csv and DIR/summary.csv written from them (atomically,
// at most about once a second while runs finish, and on write_tables() and finish()), and the
// progress bar over runs. Thread-safe.
class SweepLedger {
 public:
  // `records`: one per run of the plan, in run order; `to_run` of them will be recorded.
  SweepLedger(const SweepSpec& spec, std::vector<RunRecord> records, std::size_t to_run,
              bool quiet);

  void record(RunRecord record);
  void write_tables();  // throws std::runtime_error if a table cannot be written
  void finish();        // ends the progress bar and writes the tables; throws as write_tables

  std::size_t count(RunStatus status) const;
  // The run indices with `status`, in run order.
  std::vector<std::size_t> runs_with(RunStatus status) const;

 private:
  void write_tables_locked();

  const SweepSpec& spec_;
  std::vector<std::uint64_t> seeds_;
  std::vector<std::string> measure_columns_;
  mutable std::mutex mutex_;
  std::vector<RunRecord> records_;
  std::size_t recorded_ = 0;
  Progress progress_;
  std::chrono::steady_clock::time_point last_write_;
};

// Runs what `dispenser` hands out on `jobs` threads, recording every result in `ledger`.
void run_on_threads(const SweepSpec& spec, int jobs, RunDispenser& dispenser, SweepLedger& ledger);

}  // namespace cellmatrix::cli
