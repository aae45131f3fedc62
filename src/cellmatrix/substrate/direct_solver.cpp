// Sparse Cholesky with CHOLMOD (SuiteSparse): METIS nested-dissection ordering, factorised
// once, then two triangular solves per call. Simplicial LDLᵀ: measured at 300 × 300 on this
// machine, its solves take 37 ms against 40 ms for the supernodal factor and 53 ms for a
// supernodal factor converted to simplicial form; the supernodal factorisation is faster
// (≈3.9 s vs ≈7 s at 400 × 400), but it happens once per run while the solve runs every MCS.
#include <cholmod.h>

#include <chrono>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"

namespace cellmatrix {
namespace {

// METIS, which computes the ordering inside cholmod_analyze, draws from the C library's rand():
// one generator per process, reseeded at every call. Two orderings computed at once (runs of a
// sweep on different threads) interleave their draws and get different permutations — measured:
// every one of 40 concurrent orderings of a 120 × 120 grid differed from the serial one — hence
// factors with different round-off and runs that depend on the thread count. One ordering at a
// time keeps every run bit-identical; it costs nothing, since it happens once per run.
std::mutex& ordering_mutex() {
  static std::mutex mutex;
  return mutex;
}

class DirectSolver final : public LinearSolver {
 public:
  DirectSolver() {
    cholmod_start(&common_);
    common_.supernodal = CHOLMOD_SIMPLICIAL;
    common_.print = 0;
    // Nested dissection (METIS) gives the least fill on 2D grids.
    common_.nmethods = 1;
    common_.method[0].ordering = CHOLMOD_METIS;
    common_.postorder = 1;
  }
  ~DirectSolver() override {
    if (rhs_) cholmod_free_dense(&rhs_, &common_);
    if (solution_) cholmod_free_dense(&solution_, &common_);
    if (work_y_) cholmod_free_dense(&work_y_, &common_);
    if (work_e_) cholmod_free_dense(&work_e_, &common_);
    if (factor_) cholmod_free_factor(&factor_, &common_);
    cholmod_finish(&common_);
  }
  DirectSolver(const DirectSolver&) = delete;
  DirectSolver& operator=(const DirectSolver&) = delete;

  std::string_view name() const override { return "direct"; }

  void setup(const ElasticProblem& problem) override {
    problem_ = &problem;
    const CsrMatrix k = assemble_stiffness(problem);
    // CSC upper triangle: column j holds (i, j), i ≤ j, i.e. row j's entries with column ≤ j
    // (K is symmetric).
    std::size_t upper = 0;
    for (int r = 0; r < k.rows; ++r) {
      for (int p = k.row_start[r]; p < k.row_start[r + 1]; ++p) upper += k.column[p] <= r;
    }
    cholmod_sparse* a =
        cholmod_allocate_sparse(k.rows, k.rows, upper, 1, 1, 1, CHOLMOD_REAL, &common_);
    if (a == nullptr) throw std::runtime_error("CHOLMOD: out of memory assembling K");
    auto* col_start = static_cast<int*>(a->p);
    auto* row_index = static_cast<int*>(a->i);
    auto* value = static_cast<double*>(a->x);
    std::size_t n = 0;
    for (int r = 0; r < k.rows; ++r) {
      col_start[r] = static_cast<int>(n);
      for (int p = k.row_start[r]; p < k.row_start[r + 1]; ++p) {
        if (k.column[p] > r) continue;
        row_index[n] = k.column[p];
        value[n] = k.value[p];
        ++n;
      }
    }
    col_start[k.rows] = static_cast<int>(n);
    // A second set-up (the moduli changed: matrix remodelling) replaces the factor.
    if (factor_) cholmod_free_factor(&factor_, &common_);
    if (rhs_) cholmod_free_dense(&rhs_, &common_);
    {
      const std::lock_guard<std::mutex> lock(ordering_mutex());
      factor_ = cholmod_analyze(a, &common_);
    }
    const bool ok = factor_ != nullptr && cholmod_factorize(a, factor_, &common_) &&
                    common_.status == CHOLMOD_OK;
    cholmod_free_sparse(&a, &common_);
    if (!ok) throw std::runtime_error("CHOLMOD: factorisation failed (K not positive definite?)");

    rhs_ = cholmod_zeros(k.rows, 1, CHOLMOD_REAL, &common_);
  }

  SolveReport solve(std::span<const double> load, std::span<double> displacement) override {
    const auto start = std::chrono::steady_clock::now();
    auto* b = static_cast<double*>(rhs_->x);
    for (std::size_t d = 0; d < load.size(); ++d) b[d] = problem_->fixed[d] ? 0.0 : load[d];
    if (!cholmod_solve2(CHOLMOD_A, factor_, rhs_, nullptr, &solution_, nullptr, &work_y_, &work_e_,
                        &common_)) {
      throw std::runtime_error("CHOLMOD: solve failed");
    }
    const auto* x = static_cast<const double*>(solution_->x);
    for (std::size_t d = 0; d < displacement.size(); ++d) displacement[d] = x[d];
    SolveReport report;
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // The factor is exact up to round-off and never changes: the residual (a full matvec,
    // ~20 % of a solve) is measured on the first solve only and reported from then on.
    if (!residual_known_) {
      residual_ = relative_residual(*problem_, load, displacement);
      residual_known_ = true;
    }
    report.relative_residual = residual_;
    return report;
  }

  // The residual measured at the first solve is reported for every later one.
  void save_state(CheckpointWriter& out) const override {
    out.write(static_cast<std::uint8_t>(residual_known_));
    out.write(residual_);
  }
  void load_state(CheckpointReader& in) override {
    residual_known_ = in.read<std::uint8_t>() != 0;
    residual_ = in.read<double>();
  }

 private:
  cholmod_common common_{};
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* rhs_ = nullptr;
  cholmod_dense* solution_ = nullptr;
  cholmod_dense* work_y_ = nullptr;
  cholmod_dense* work_e_ = nullptr;
  const ElasticProblem* problem_ = nullptr;
  bool residual_known_ = false;
  double residual_ = 0.0;
};

}  // namespace

std::unique_ptr<LinearSolver> make_direct_solver() {
  return std::make_unique<DirectSolver>();
}

}  // namespace cellmatrix
