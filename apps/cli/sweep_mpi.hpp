// `cellmatrix sweep` over MPI ranks (when the build found MPI: CELLMATRIX_HAVE_MPI).
//
// Rank 0 validates and prepares the sweep folder exactly as a threads-only sweep does, then
// hands out run indices on request (dynamic scheduling: a rank asks for the next run when a
// thread of it is free, and its request carries the record of the run it finished); it alone
// writes runs.csv and summary.csv. Rank 0 works too: J threads of it run runs while its main
// thread serves the requests (polling every 2 ms, so it costs no core), because in an
// allocation of K tasks × J CPUs a pure coordinator would leave 1/K of the CPUs idle. Every
// rank runs J threads (--jobs, default: the CPUs it may run on). Which rank or thread runs a
// run does not change it: its files depend on the run index alone.
//
// MPI_Init is called only here, so `cellmatrix run` and a sweep not started by an MPI
// launcher never touch MPI.
#pragma once

#include <optional>

#include "sweep_command.hpp"

namespace cellmatrix::cli {

// The number of processes when this one was started by an MPI launcher (mpirun/mpiexec of
// Open MPI or MPICH, srun), 0 when launched but the number is unknown; none otherwise.
std::optional<int> mpi_launch_size();

// The number of tasks of a Slurm job step (srun) of more than one task that gave them no MPI
// process-manager interface (srun --mpi=none, or a site whose MpiDefault is none): each task
// would run the whole sweep. None when there is no such step or an MPI launch was detected.
std::optional<int> slurm_tasks_without_mpi();

bool built_with_mpi();

// The sweep on every rank of MPI_COMM_WORLD; every rank returns the same exit status. Without
// MPI in the build, an error (exit 2): each process would run the whole sweep.
int sweep_over_mpi(const SweepOptions& options);

}  // namespace cellmatrix::cli
