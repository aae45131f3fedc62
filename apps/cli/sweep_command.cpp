#include "sweep_command.hpp"

#include <algorithm>
#include <cstdio>

#include "sweep_mpi.hpp"
#include "sweep_setup.hpp"

namespace cellmatrix::cli {
namespace {

int sweep_on_threads(const SweepOptions& options) {
  std::optional<PreparedSweep> sweep;
  try {
    sweep.emplace(prepare_sweep(options));
  } catch (const SweepError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return e.exit_status();
  }
  const int jobs = std::clamp<int>(options.jobs > 0 ? options.jobs : default_jobs(), 1,
                                   std::max<int>(1, static_cast<int>(sweep->to_run.size())));
  announce_sweep(*sweep, jobs, 1, options.quiet);
  SweepLedger ledger(sweep->spec, sweep->records, sweep->to_run.size(), options.quiet);
  try {
    ledger.write_tables();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  RunDispenser dispenser(sweep->to_run);
  run_on_threads(sweep->spec, jobs, dispenser, ledger);
  return finish_sweep(*sweep, ledger);
}

}  // namespace

CLI::App* add_sweep_subcommand(CLI::App& app, SweepOptions& options) {
  CLI::App* sweep = app.add_subcommand(
      "sweep", "run a scenario over varied values × replicates (threads; MPI under mpirun/srun)");
  sweep->add_option("scenario", options.scenario, "scenario TOML file")->required();
  sweep->add_option("--vary", options.vary, "vary a scenario key: KEY=v1,v2,... (repeatable)")
      ->type_name("KEY=V1,V2,...");
  sweep->add_option("--replicates", options.replicates, "runs per combination, each its own seed")
      ->check(CLI::Range(1, static_cast<int>(SweepPlan::kMaxRuns)));
  sweep
      ->add_option("--jobs", options.jobs,
                   "worker threads per process (default: the CPUs it may run on)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--out", options.out, "sweep folder")->required();
  sweep->add_option("--set", options.overrides, "override a scenario key in every run: KEY=VALUE")
      ->type_name("KEY=VALUE");
  sweep->add_option("--mcs", options.mcs, "MCS per run (overrides simulation.mcs)")
      ->check(whole_number());
  sweep->add_flag("--quiet", options.quiet, "no progress output");
  sweep
      ->add_option("--checkpoint-every", options.checkpoint_every,
                   "each run writes its checkpoint.bin every K MCS; a killed sweep resumes its "
                   "unfinished runs from them")
      ->check(whole_number());
  sweep->footer(
      "Examples:\n  cellmatrix sweep scenarios/ch2/single_cell.toml --vary "
      "substrate.youngs_modulus=500,12000,32000 --replicates 10 --out runs/stiffness\n"
      "  mpirun -np 4 cellmatrix sweep scenarios/ch2/network.toml --vary cpm.temperature=1,2 "
      "--out runs/T --jobs 2");
  return sweep;
}

int sweep_command(const SweepOptions& options) {
  if (const std::optional<int> tasks = slurm_tasks_without_mpi()) {
    std::fprintf(stderr,
                 "error: srun started %d tasks without an MPI process-manager interface, so "
                 "every task would run the whole sweep; use srun --mpi=pmix (srun --mpi=list "
                 "shows the plugins) or mpirun, or one task with --jobs\n",
                 *tasks);
    return 2;
  }
  // Started by mpirun/srun: the ranks share the runs. Without MPI in the build, one process
  // is still a plain threads sweep, several would each run everything (sweep_over_mpi refuses).
  if (const std::optional<int> ranks = mpi_launch_size();
      ranks && (built_with_mpi() || *ranks > 1)) {
    return sweep_over_mpi(options);
  }
  return sweep_on_threads(options);
}

}  // namespace cellmatrix::cli
