// Solvers for K u = f of an ElasticProblem, behind one interface. All work on the full DOF
// vector; fixed DOFs keep u = 0 (their load entries are ignored).
//
//   direct     sparse Cholesky (CHOLMOD, supernodal), factorised once: exact to rounding
//   multigrid  CG preconditioned by matrix-free geometric multigrid on the structured grid,
//              warm-started: the scenarios' default (faster at the accuracy the model needs,
//              no factorisation stall, memory linear in the lattice)
//   jacobi_pcg Jacobi-preconditioned CG with the original code's stopping rule
//              rᵀD⁻¹r ≤ ψ·fᵀD⁻¹f, warm-started: only to reproduce the original numbers
#pragma once

#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/substrate/elastic_problem.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

struct SolveReport {
  int iterations = 0;              // 0 for a direct solve
  double relative_residual = 0.0;  // ‖f − K u‖₂ / ‖f‖₂ over the free DOFs
  double seconds = 0.0;
};

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  virtual std::string_view name() const = 0;
  // Called once; the problem (mesh, moduli, fixed DOFs) does not change afterwards.
  virtual void setup(const ElasticProblem& problem) = 0;
  // On entry `displacement` holds the warm start (iterative solvers), on exit the solution.
  virtual SolveReport solve(std::span<const double> load, std::span<double> displacement) = 0;
  // Checkpoints: what a solver keeps from one solve to the next beyond the factorisation and
  // work buffers that setup() rebuilds (none by default: the iterative solvers' warm start is
  // the displacement, which the Substrate saves).
  virtual void save_state(CheckpointWriter&) const {}
  virtual void load_state(CheckpointReader&) {}
};

struct IterativeSolverParams {
  double tolerance = 1e-8;  // multigrid: relative residual; jacobi_pcg: ψ of the original rule
  int max_iterations = 10000;
};

std::unique_ptr<LinearSolver> make_direct_solver();
std::unique_ptr<LinearSolver> make_multigrid_solver(const IterativeSolverParams& params);

// The multigrid kernels are built for the x86-64 baseline and for AVX2 (bit-identical
// results); solvers set up after this call use the build asked for (automatic: AVX2 where
// the CPU has it). For tests; asking for AVX2 where it is not available makes setup() throw.
void force_multigrid_kernels(KernelChoice kernels);
std::unique_ptr<LinearSolver> make_jacobi_pcg_solver(const IterativeSolverParams& params);

// ‖f − K u‖₂ / ‖f‖₂ over the free DOFs (0 when f = 0 and u solves it).
double relative_residual(const ElasticProblem& problem, std::span<const double> load,
                         std::span<const double> displacement);

}  // namespace cellmatrix
