#include "sweep_mpi.hpp"

#include <cstdio>
#include <cstdlib>
#include <string>

#if CELLMATRIX_HAVE_MPI
// The C API only: the deprecated C++ bindings would drag in their own library.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <chrono>
#include <cstdint>
#include <mutex>
#include <thread>

#include "sweep_setup.hpp"
#endif

namespace cellmatrix::cli {
namespace {

std::optional<int> int_from_environment(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  return std::atoi(text);
}

}  // namespace

std::optional<int> mpi_launch_size() {
  // Open MPI's mpirun; MPICH's hydra and srun --mpi=pmi2.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"}) {
    if (const std::optional<int> size = int_from_environment(name)) return size;
  }
  // srun --mpi=pmix names the rank but not the size; Slurm does.
  if (std::getenv("PMIX_RANK") != nullptr) {
    for (const char* name : {"SLURM_STEP_NUM_TASKS", "SLURM_NTASKS"}) {
      if (const std::optional<int> size = int_from_environment(name)) return size;
    }
    return 0;
  }
  return std::nullopt;
}

std::optional<int> slurm_tasks_without_mpi() {
  if (mpi_launch_size()) return std::nullopt;
  // srun sets SLURM_STEP_NUM_TASKS for the tasks of a step; a batch script's own process
  // (one process, whatever its --ntasks) does not have it.
  const std::optional<int> tasks = int_from_environment("SLURM_STEP_NUM_TASKS");
  if (tasks && *tasks > 1) return tasks;
  return std::nullopt;
}

#if CELLMATRIX_HAVE_MPI

bool built_with_mpi() {
  return true;
}

namespace {

enum Tag : int {
  kRequest = 1,   // worker → 0: the record of the run it finished ("" at first), "next please"
  kAssign = 2,    // 0 → worker: a run index, or kNoMoreRuns
  kRankDone = 3,  // worker → 0: every thread of the rank has stopped
};
constexpr std::int64_t kNoMoreRuns = -1;
constexpr auto kPollInterval = std::chrono::milliseconds(2);

class MpiSession {
 public:
  MpiSession() {
    // Worker threads ask for runs themselves, one at a time (a mutex): SERIALIZED suffices.
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided_);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
  }
  ~MpiSession() { MPI_Finalize(); }
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool serialized() const { return provided_ >= MPI_THREAD_SERIALIZED; }
  int rank() const { return rank_; }
  int size() const { return size_; }

 private:
  int provided_ = 0;
  int rank_ = 0;
  int size_ = 1;
};

int jobs_for(const SweepOptions& options) {
  return options.jobs > 0 ? options.jobs : default_jobs();
}

std::string receive_text(const MPI_Status& probed) {
  int length = 0;
  MPI_Get_count(&probed, MPI_CHAR, &length);
  std::string text(static_cast<std::size_t>(length), '\0');
  MPI_Recv(text.data(), length, MPI_CHAR, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return text;
}

// Rank 0's main thread: answers requests until every other rank has stopped.
void serve_workers(RunDispenser& dispenser, SweepLedger& ledger, int worker_ranks) {
  int running = worker_ranks;
  while (running > 0) {
    int arrived = 0;
    MPI_Status probed;
    MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &arrived, &probed);
    if (arrived == 0) {
      std::this_thread::sleep_for(kPollInterval);
      continue;
    }
    const std::string message = receive_text(probed);
    if (probed.MPI_TAG == kRankDone) {
      --running;
      continue;
    }
    if (!message.empty()) {
      try {
        ledger.record(record_from_message(message));
      } catch (const std::exception& e) {
        std::fprintf(stderr, "\nerror: from rank %d: %s\n", probed.MPI_SOURCE, e.what());
      }
    }
    const std::optional<std::size_t> run = dispenser.take();
    const std::int64_t assigned = run ? static_cast<std::int64_t>(*run) : kNoMoreRuns;
    MPI_Send(&assigned, 1, MPI_INT64_T, probed.MPI_SOURCE, kAssign, MPI_COMM_WORLD);
  }
}

// Rank 0 to all: 0 and the scenario seed to go on, or the exit status to stop with.
struct StartMessage {
  std::uint64_t exit_status = 0;
  std::uint64_t scenario_seed = 0;
};

StartMessage broadcast_start(StartMessage message) {
  std::uint64_t data[2] = {message.exit_status, message.scenario_seed};
  MPI_Bcast(data, 2, MPI_UINT64_T, 0, MPI_COMM_WORLD);
  return {data[0], data[1]};
}

int broadcast_result(int exit_status) {
  MPI_Bcast(&exit_status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return exit_status;
}

std::optional<PreparedSweep> prepare_or_report(const SweepOptions& options, int& exit_status) {
  try {
    PreparedSweep sweep = prepare_sweep(options);
    exit_status = 0;
    return sweep;
  } catch (const SweepError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    exit_status = e.exit_status();
    return std::nullopt;
  }
}

int coordinate(const SweepOptions& options, const MpiSession& mpi) {
  int status = 0;
  std::optional<PreparedSweep> sweep = prepare_or_report(options, status);
  const int jobs = jobs_for(options);
  std::optional<SweepLedger> ledger;
  if (sweep) {
    ledger.emplace(sweep->spec, sweep->records, sweep->to_run.size(), options.quiet);
    try {
      ledger->write_tables();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "error: %s\n", e.what());
      status = 1;
    }
  }
  broadcast_start({static_cast<std::uint64_t>(status), sweep ? sweep->spec.scenario_seed : 0});
  if (status != 0) return status;
  announce_sweep(*sweep, jobs, mpi.size(), options.quiet);
  RunDispenser dispenser(sweep->to_run);
  std::thread local([&] { run_on_threads(sweep->spec, jobs, dispenser, *ledger); });
  serve_workers(dispenser, *ledger, mpi.size() - 1);
  local.join();
  return broadcast_result(finish_sweep(*sweep, *ledger));
}

int work(const SweepOptions& options) {
  const StartMessage start = broadcast_start({});
  if (start.exit_status != 0) return static_cast<int>(start.exit_status);
  const SweepSpec spec{options.scenario,
                       options.overrides,
                       options.mcs < 0 ? std::nullopt : std::optional(options.mcs),
                       sweep_plan(options),  // cannot fail: rank 0 built the same plan
                       start.scenario_seed,
                       options.out,
                       options.checkpoint_every};
  std::mutex in_mpi;
  auto next_run = [&](const std::string& report) -> std::optional<std::size_t> {
    const std::lock_guard<std::mutex> lock(in_mpi);
    MPI_Send(report.data(), static_cast<int>(report.size()), MPI_CHAR, 0, kRequest, MPI_COMM_WORLD);
    std::int64_t run = kNoMoreRuns;
    MPI_Recv(&run, 1, MPI_INT64_T, 0, kAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (run == kNoMoreRuns) return std::nullopt;
    return static_cast<std::size_t>(run);
  };
  {
    std::vector<std::jthread> threads;
    for (int j = 0; j < jobs_for(options); ++j) {
      threads.emplace_back([&] {
        std::string report;
        while (const std::optional<std::size_t> run = next_run(report)) {
          report = record_to_message(execute_run(spec, *run));
        }
      });
    }
  }
  MPI_Send(nullptr, 0, MPI_CHAR, 0, kRankDone, MPI_COMM_WORLD);
  return broadcast_result(0);
}

}  // namespace

int sweep_over_mpi(const SweepOptions& options) {
  const MpiSession mpi;
  if (!mpi.serialized()) {
    if (mpi.rank() == 0)
      std::fprintf(stderr, "error: MPI does not provide MPI_THREAD_SERIALIZED\n");
    return 1;
  }
  return mpi.rank() == 0 ? coordinate(options, mpi) : work(options);
}

#else

bool built_with_mpi() {
  return false;
}

int sweep_over_mpi(const SweepOptions&) {
  std::fprintf(stderr,
               "error: started by an MPI launcher with %d processes, but this cellmatrix was built "
               "without MPI, so every process would run the whole sweep; rebuild with MPI "
               "(libopenmpi-dev), or run one process with --jobs\n",
               mpi_launch_size().value_or(0));
  return 2;
}

#endif

}  // namespace cellmatrix::cli
