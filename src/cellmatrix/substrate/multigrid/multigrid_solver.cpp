// Conjugate gradients preconditioned by one V-cycle of a geometric multigrid on the structured
// grid (linear_solver.hpp).
//
// Levels. Level 0 is the mesh itself; level l+1 coarsens level l by 2 in each direction: its
// nodes sit at the fine nodes 0, 2, 4, … and always at the last fine node, so an odd number of
// elements leaves one coarse element of width 1 at the end (ceil(n/2) coarse elements; the
// border stays the border). Coarsening stops once a level has ≤ 2000 DOFs.
//
// Precision. CG runs in double on level 0; the V-cycle that preconditions it runs in float on
// every level (half the memory traffic, twice the SIMD width; a preconditioner needs no more
// than float's 7 digits, the CG recurrence and its stop test stay in double). The hierarchy is
// built in double and then converted.
//
// Operators. Level 0 applies K matrix-free from the per-element moduli (a copy per precision,
// no stored matrix), with the element matrix split exactly into its one-point part and its
// hourglass part (ElementOperator). Coarse levels are Galerkin products A_c = Pᵀ A P, 9-node
// stencils (the 18 couplings of each DOF row) because every fine node interpolates from
// adjacent coarse nodes, stored symmetric: 19 values per node. Galerkin coarse operators
// follow moduli jumps and gradients without any averaging rule and make the two-grid
// correction an A-orthogonal projection.
//
// Fixed DOFs. In the multigrid the operator of a level has the rows and columns of its fixed
// DOFs removed (zero) and every vector keeps 0 there. A coarse DOF is fixed where the fine DOF
// at the same node is fixed (a fixed border stays the fixed border). Prolongation P is
// bilinear interpolation with the rows of fixed fine DOFs and the columns of fixed coarse DOFs
// zeroed; restriction is exactly Pᵀ. A free coarse DOF interpolates at least onto the free
// fine DOF at its node, so every coarse operator stays positive definite, also for a body held
// only by a few pinned DOFs that fall between coarse nodes (their effect then reaches the
// coarse grids through P). For such bodies (≤ 64 fixed DOFs) the preconditioner adds a
// balancing correction with the three rigid-body modes (RigidModeDeflation below).
//
// Smoother: Chebyshev polynomial of degree 3 in D⁻¹A (D = diag A) on [λ/8, λ], λ = 1.1 × a
// Rayleigh-quotient estimate of λ_max(D⁻¹A) after 20 power iterations at setup; the same
// polynomial before and after the coarse correction (3 + 3 steps), so the V-cycle is a
// symmetric positive definite preconditioner. Degree 3 rather than 2: on the coupled network
// a warm-started solve starts at a relative residual of ≈ 0.4 (the traction of every cell
// moves with its boundary each MCS), and 3 + 3 steps reach 1e-3 in 2 iterations where 2 + 2
// need 3 (2.1e-3 after the second), which costs less in all. Coarsest level: banded Cholesky factor
// (DOFs numbered along the shorter side first), computed at setup.
//
// Layout. Vectors hold an x plane and a y plane of nodes padded with a ring of ghost nodes
// kept at 0 (coarse stencils one such plane per coefficient), so that the loops along a node
// row have unit stride and need no bounds tests.
//
// The parts live beside this file: level.hpp (levels and layout), operators.hpp (level operators
// and row kernels), smoother.hpp (Chebyshev), transfer.hpp (restriction, prolongation, Galerkin
// coarsening), coarse_solve.hpp (banded Cholesky), deflation.hpp (rigid-mode correction).
#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/core/preconditioned_cg.hpp"
#include "cellmatrix/substrate/linear_solver.hpp"
#include "cellmatrix/substrate/multigrid/coarse_solve.hpp"
#include "cellmatrix/substrate/multigrid/deflation.hpp"
#include "cellmatrix/substrate/multigrid/level.hpp"
#include "cellmatrix/substrate/multigrid/operators.hpp"
#include "cellmatrix/substrate/multigrid/smoother.hpp"
#include "cellmatrix/substrate/multigrid/transfer.hpp"

namespace cellmatrix {
namespace {

using namespace multigrid;  // NOLINT(google-build-using-namespace): the solver's own parts

class MultigridSolver;
SolveReport conjugate_gradients_baseline(MultigridSolver& solver, double load_norm);
#if CELLMATRIX_X86_AVX2
SolveReport conjugate_gradients_avx2(MultigridSolver& solver, double load_norm);
#endif

KernelChoice forced_kernels = KernelChoice::automatic;

class MultigridSolver final : public LinearSolver {
 public:
  explicit MultigridSolver(const IterativeSolverParams& params) : params_(params) {}
  std::string_view name() const override { return "multigrid"; }

  void setup(const ElasticProblem& problem) override {
    const StructuredMesh& mesh = problem.mesh;
    if (mesh.nx < 1 || mesh.ny < 1) throw std::invalid_argument("multigrid: empty mesh");
    if (problem.youngs_modulus.nx() != mesh.nx || problem.youngs_modulus.ny() != mesh.ny ||
        problem.fixed.size() != static_cast<std::size_t>(mesh.dof_count())) {
      throw std::invalid_argument("multigrid: moduli or fixed DOFs do not match the mesh");
    }
    // The hierarchy is built in double (Galerkin products, intervals, the coarsest factor),
    // then kept in float for the V-cycle; only level 0 stays in double, for CG.
    std::vector<Level> hierarchy;
    {
      Level fine = make_level(mesh.nx, mesh.ny);
      fine.fixed = problem.fixed;
      fine.elementwise = true;
      fine.unit = unit_element_stiffness(problem.poisson_ratio);
      fine.poisson = problem.poisson_ratio;
      for (ElementRow<double>& row : fine.element_rows) row.resize(mesh.nx);
      fine.moduli.resize(static_cast<std::size_t>(mesh.nx) * mesh.ny);
      for (int j = 0; j < mesh.ny; ++j) {
        const double* row = problem.youngs_modulus.row(j);
        std::copy(row, row + mesh.nx,
                  fine.moduli.begin() + static_cast<std::ptrdiff_t>(j) * mesh.nx);
      }
      finish_level(fine);
      check_element_operator(fine.poisson, fine.unit);
      hierarchy.push_back(std::move(fine));
    }
    levels_.clear();
    transfers_.clear();
    while (hierarchy.back().dof_count() > kCoarsestMaxDofs &&
           (hierarchy.back().nx > 1 || hierarchy.back().ny > 1)) {
      const Transfer<double> transfer(hierarchy.back().nx, hierarchy.back().ny);
      transfers_.emplace_back(hierarchy.back().nx, hierarchy.back().ny);
      Level coarse = coarsen(hierarchy.back(), transfer.x, transfer.y);
      hierarchy.push_back(std::move(coarse));
    }
    for (std::size_t l = 0; l + 1 < hierarchy.size(); ++l) {
      estimate_smoothing_interval(hierarchy[l]);
    }
    coarsest_.factor(hierarchy.back());
    deflation_.setup(hierarchy.front());
    for (const Level& level : hierarchy) levels_.push_back(to_precision<float>(level));
    fine_ = std::move(hierarchy.front());
    hierarchy.clear();
    const bool avx2 = use_avx2_kernels(forced_kernels, "multigrid");
    conjugate_gradients_build_ = conjugate_gradients_baseline;
#if CELLMATRIX_X86_AVX2
    if (avx2) conjugate_gradients_build_ = conjugate_gradients_avx2;
#endif
    const std::size_t n = fine_.padded_dofs;
    r_.assign(n, 0.0);
    ax_.assign(n, 0.0);
    ax_is_current_ = false;
    z_.assign(n, 0.0);
    p_.assign(n, 0.0);
  }

  SolveReport solve(std::span<const double> load, std::span<double> displacement) override {
    const auto start = std::chrono::steady_clock::now();
    if (levels_.empty()) throw std::logic_error("multigrid: solve() before setup()");
    Level& fine = fine_;
    if (load.size() != static_cast<std::size_t>(fine.dof_count()) ||
        displacement.size() != load.size()) {
      throw std::invalid_argument("multigrid: load or displacement size does not match the mesh");
    }
    // Level 0's b and x hold the load and the solution; x is compared bit by bit with the
    // previous solve's result, whose A x is kept.
    bool same_x = true;
    for (int j = 0; j <= fine.ny; ++j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = fine.index(0, j, c);
        const double* mask = fine.free_mask.data() + q;
        for (int i = 0; i <= fine.nx; ++i) {
          const std::size_t d = 2 * static_cast<std::size_t>(fine.node(i, j)) + c;
          fine.b[q + i] = mask[i] * load[d];
          const double x = mask[i] * displacement[d];
          same_x = same_x &&
                   std::bit_cast<std::uint64_t>(x) == std::bit_cast<std::uint64_t>(fine.x[q + i]);
          fine.x[q + i] = x;
        }
      }
    }
    ax_is_current_ = ax_is_current_ && same_x;
    SolveReport report;
    const double load_norm = std::sqrt(dot(fine.padded_dofs, fine.b.data(), fine.b.data()));
    if (load_norm == 0.0) {
      std::fill(fine.x.begin(), fine.x.end(), 0.0);
      ax_is_current_ = false;
    } else {
      report = conjugate_gradients_build_(*this, load_norm);
    }
    for (int j = 0; j <= fine.ny; ++j) {
      for (int c = 0; c < 2; ++c) {
        const std::size_t q = fine.index(0, j, c);
        for (int i = 0; i <= fine.nx; ++i) {
          displacement[2 * static_cast<std::size_t>(fine.node(i, j)) + c] = fine.x[q + i];
        }
      }
    }
    report.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  }

 private:
  // r ← b − A x on level 0 (0 at fixed DOFs); returns ‖r‖₂. A x is kept (ax_): CG ends on a
  // true residual of its last x, so a solve warm-started from the displacement it returned
  // (the next MCS's) starts from b − ax_ without applying A: the same bits as applying it.
  double true_residual(bool reuse_ax = false) {
    Level& fine = fine_;
    if (!(reuse_ax && ax_is_current_)) apply(fine, fine.x.data(), ax_.data());
    ax_is_current_ = true;
    double norm2 = 0.0;
    for (std::size_t k = 0; k < fine.padded_dofs; ++k) {
      r_[k] = fine.free_mask[k] * fine.b[k] - ax_[k];
      norm2 += r_[k] * r_[k];
    }
    return std::sqrt(norm2);
  }

  friend SolveReport conjugate_gradients_baseline(MultigridSolver&, double);
#if CELLMATRIX_X86_AVX2
  friend SolveReport conjugate_gradients_avx2(MultigridSolver&, double);
#endif
  SolveReport conjugate_gradients(double load_norm) {
    cg_tolerance_ = params_.tolerance * load_norm;
    cg_residual_ = true_residual(/*reuse_ax=*/true);
    SolveReport report;
    const CgOutcome outcome = preconditioned_cg(*this, params_.max_iterations);
    report.iterations = outcome.iterations;
    report.relative_residual =
        (outcome.ended_on_restart ? cg_residual_ : true_residual()) / load_norm;
    return report;
  }

  // The preconditioned_cg space (core/preconditioned_cg.hpp) on level 0: stop on ‖r‖₂ ≤
  // tolerance·‖f‖₂, confirmed with the true residual.
  friend CgOutcome cellmatrix::preconditioned_cg<>(MultigridSolver&, int);
  bool converged() const {
    return !(cg_residual_ > cg_tolerance_);
  }
  void precondition() {
    if (deflation_.active()) {
      deflation_.precondition(fine_, r_.data(), z_.data(),
                              [&](const double* rr, double* zz) { float_vcycle(rr, zz); });
    } else {
      float_vcycle(r_.data(), z_.data());
    }
  }
  // z ← V r with the V-cycle in float: r is scaled by a power of two near 1/‖r‖₂ (exact, and
  // keeps residuals of any size away from float's underflow), z scaled back.
  void float_vcycle(const double* r, double* z) {
    FloatLevel& fine = levels_.front();
    int exponent = 0;
    std::frexp(cg_residual_, &exponent);
    if (!std::isfinite(cg_residual_) || cg_residual_ == 0.0) exponent = 0;
    const double down = std::ldexp(1.0, -exponent), up = std::ldexp(1.0, exponent);
    for (std::size_t k = 0; k < fine.padded_dofs; ++k) fine.b[k] = static_cast<float>(r[k] * down);
    vcycle();
    for (std::size_t k = 0; k < fine.padded_dofs; ++k) z[k] = static_cast<double>(fine.x[k]) * up;
  }
  double residual_dot_preconditioned() const {
    return dot(fine_.padded_dofs, r_.data(), z_.data());
  }
  bool converged_at(double) const {
    return false;
  }
  // p ← z + βp (β = 0 on a restart) and q ← A p in one sweep; q is level 0's smoother
  // direction, free while CG runs.
  double direction_and_apply(double beta, bool) {
    return update_and_apply(fine_, z_.data(), beta, p_.data(), fine_.d.data());
  }
  void step(double alpha) {
    Level& fine = fine_;
    double* x = fine.x.data();
    ax_is_current_ = false;
    const double* p = p_.data();
    const double* q = fine.d.data();
    double* r = r_.data();
    double norm2 = 0.0;
    for (std::size_t k = 0; k < fine.padded_dofs; ++k) {
      x[k] += alpha * p[k];
      r[k] -= alpha * q[k];
      norm2 += r[k] * r[k];
    }
    cg_residual_ = std::sqrt(norm2);
  }
  // Confirm a converged recurrence with the true residual; go on from it (restarted) if
  // rounding drifted.
  bool restart_after_step() {
    if (!(cg_residual_ <= cg_tolerance_)) return false;
    cg_residual_ = true_residual();
    return true;
  }

  // levels_[0].x ≈ A⁻¹ levels_[0].b by one V-cycle from x = 0: down the levels (pre-smooth,
  // restrict the residual into the next level's b), the coarsest solve, and up (prolongate
  // the correction, post-smooth). A loop, not a recursion, so that it inlines into the
  // kernel builds.
  void vcycle() {
    const std::size_t coarsest = levels_.size() - 1;
    for (std::size_t l = 0; l < coarsest; ++l) {
      FloatLevel& level = levels_[l];
      smooth(level, level.b.data(), level.x.data(), true);
      restrict_residual(level, transfers_[l], level.b.data(), level.x.data(), levels_[l + 1]);
    }
    coarsest_.solve(levels_[coarsest], levels_[coarsest].b.data(), levels_[coarsest].x.data());
    for (std::size_t l = coarsest; l-- > 0;) {
      FloatLevel& level = levels_[l];
      prolongate_add(levels_[l + 1], transfers_[l], level, level.x.data());
      smooth(level, level.b.data(), level.x.data(), false);
    }
  }

  IterativeSolverParams params_;
  Level fine_;                      // level 0 in double: CG's operator and vectors
  std::vector<FloatLevel> levels_;  // the V-cycle's levels, 0 = the mesh
  std::vector<Transfer<float>> transfers_;
  BandedCholesky coarsest_;
  RigidModeDeflation deflation_;
  std::vector<double> r_, z_, p_;  // CG residual, preconditioned residual, direction
  std::vector<double> ax_;         // A x at the last true residual
  bool ax_is_current_ = false;     // x has not changed since
  double cg_tolerance_ = 0.0;      // on ‖r‖₂
  double cg_residual_ = 0.0;       // ‖r‖₂ of the current r
  // The build of the kernels solve() runs, chosen at set-up.
  SolveReport (*conjugate_gradients_build_)(MultigridSolver&, double) = nullptr;
};

// The solve, CG and V-cycle with every kernel inlined (flatten), built twice: for the x86-64
// baseline (SSE2) and for AVX2, chosen at set-up by the CPU. The results are bit-identical:
// the loops are element-wise (the reductions stay scalar and in order, since no
// -ffast-math lets the compiler reorder them) and no fused multiply-add is generated (the
// AVX2 build does not enable FMA), so the wider registers only do the same operations on more
// elements at once. tests: MultigridSolver.Avx2KernelsAreBitIdenticalToBaseline.
__attribute__((flatten)) SolveReport conjugate_gradients_baseline(MultigridSolver& solver,
                                                                  double load_norm) {
  return solver.conjugate_gradients(load_norm);
}
#if CELLMATRIX_X86_AVX2
__attribute__((target("avx2"), flatten)) SolveReport conjugate_gradients_avx2(
    MultigridSolver& solver, double load_norm) {
  return solver.conjugate_gradients(load_norm);
}
#endif

}  // namespace

void force_multigrid_kernels(KernelChoice kernels) {
  forced_kernels = kernels;
}

std::unique_ptr<LinearSolver> make_multigrid_solver(const IterativeSolverParams& params) {
  return std::make_unique<MultigridSolver>(params);
}

}  // namespace cellmatrix
