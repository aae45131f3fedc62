#include "sweep_runs.hpp"

#include <sched.h>

#include <cstdio>
#include <thread>

#include "cellmatrix/ensemble/run_measures.hpp"
#include "cellmatrix/io/atomic_file.hpp"
#include "run_folder.hpp"

namespace cellmatrix::cli {
namespace {

namespace fs = std::filesystem;

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The tables are rewritten whole; while runs finish, at most this often (a sweep of 10⁴ short
// runs would otherwise spend its time rewriting summary.csv).
constexpr std::chrono::seconds kTableInterval{1};

}  // namespace

fs::path SweepSpec::run_folder(std::size_t run) const {
  return dir / "runs" / run_folder_name(run);
}

ScenarioOptions SweepSpec::run_options(std::size_t run) const {
  ScenarioOptions options{overrides, seed(run), mcs};
  for (std::string& o : plan.overrides(plan.point_of(run))) options.overrides.push_back(o);
  return options;
}

int default_jobs() {
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  if (sched_getaffinity(0, sizeof cpus, &cpus) == 0 && CPU_COUNT(&cpus) > 0) {
    return CPU_COUNT(&cpus);
  }
  return std::max(1u, std::thread::hardware_concurrency());
}

namespace {

// The folder holds a checkpoint of a run of `scenario` (its scenario.toml less provenance is
// the scenario's run-folder table; the checkpoint's own scenario hash guards the rest).
bool resumable(const fs::path& folder, const Scenario& scenario) {
  if (!fs::is_regular_file(folder / "checkpoint.bin")) return false;
  try {
    toml::table written = toml::parse_file((folder / "scenario.toml").string());
    written.erase("provenance");
    return written == run_folder_scenario(scenario);
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

RunRecord execute_run(const SweepSpec& spec, std::size_t run) {
  const auto start = std::chrono::steady_clock::now();
  RunRecord record{run, RunStatus::kFailed, std::nullopt, {}};
  const fs::path folder = spec.run_folder(run);
  try {
    const Scenario scenario = load_scenario(spec.scenario, spec.run_options(run));
    Simulation simulation = build_simulation(scenario);
    RunFolderOptions folder_options{true, start};
    folder_options.checkpoint_every = spec.checkpoint_every;
    // A folder without a complete summary.json is what a killed attempt left: continue it from
    // its checkpoint if it has one of this very scenario, else start afresh.
    folder_options.resume = resumable(folder, scenario);
    if (!folder_options.resume) fs::remove_all(folder);
    const nlohmann::json summary = run_into_folder(scenario, simulation, folder, folder_options);
    record.measures = measure_fields(read_run_outputs(folder));
    record.wall_time_s = summary.at("wall_time_s").get<double>();
    record.status = RunStatus::kDone;
  } catch (const InputError& e) {
    std::fprintf(stderr, "\nerror: run %zu (%s): %s\n", run, folder.string().c_str(),
                 e.located_message().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nerror: run %zu (%s): %s\n", run, folder.string().c_str(), e.what());
  }
  if (!record.wall_time_s) record.wall_time_s = seconds_since(start);
  return record;
}

std::optional<std::size_t> RunDispenser::take() {
  const std::size_t i = next_.fetch_add(1);
  if (i >= runs_.size()) return std::nullopt;
  return runs_[i];
}

SweepLedger::SweepLedger(const SweepSpec& spec, std::vector<RunRecord> records, std::size_t to_run,
                         bool quiet)
    : spec_(spec),
      measure_columns_(measure_columns()),
      records_(std::move(records)),
      progress_(static_cast<std::int64_t>(to_run), quiet, "runs"),
      last_write_(std::chrono::steady_clock::now()) {
  for (std::size_t run = 0; run < spec.plan.run_count(); ++run) seeds_.push_back(spec.seed(run));
}

void SweepLedger::record(RunRecord record) {
  const std::lock_guard<std::mutex> lock(mutex_);
  const std::size_t run = record.run;
  records_.at(run) = std::move(record);
  ++recorded_;
  progress_.update(static_cast<std::int64_t>(recorded_));
  if (std::chrono::steady_clock::now() - last_write_ < kTableInterval) return;
  try {
    write_tables_locked();
  } catch (const std::exception& e) {
    // Called on a worker thread: report and go on; finish() writes the tables again.
    std::fprintf(stderr, "\nerror: %s\n", e.what());
  }
}

void SweepLedger::write_tables() {
  const std::lock_guard<std::mutex> lock(mutex_);
  write_tables_locked();
}

void SweepLedger::finish() {
  const std::lock_guard<std::mutex> lock(mutex_);
  progress_.finish();
  write_tables_locked();
}

void SweepLedger::write_tables_locked() {
  write_file_atomically(spec_.dir / "runs.csv", runs_csv(spec_.plan, seeds_, records_));
  write_file_atomically(spec_.dir / "summary.csv",
                        summary_csv(spec_.plan, seeds_, records_, measure_columns_));
  last_write_ = std::chrono::steady_clock::now();
}

std::size_t SweepLedger::count(RunStatus status) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::size_t n = 0;
  for (const RunRecord& r : records_) n += r.status == status;
  return n;
}

std::vector<std::size_t> SweepLedger::runs_with(RunStatus status) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::size_t> runs;
  for (const RunRecord& r : records_) {
    if (r.status == status) runs.push_back(r.run);
  }
  return runs;
}

void run_on_threads(const SweepSpec& spec, int jobs, RunDispenser& dispenser, SweepLedger& ledger) {
  auto work = [&] {
    while (const std::optional<std::size_t> run = dispenser.take()) {
      ledger.record(execute_run(spec, *run));
    }
  };
  std::vector<std::jthread> workers;
  for (int j = 0; j < jobs; ++j) workers.emplace_back(work);
}

}  // namespace cellmatrix::cli
