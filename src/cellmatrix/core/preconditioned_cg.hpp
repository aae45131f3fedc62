// The preconditioned conjugate-gradient iteration, once, for the SPD systems the library
// solves iteratively: the substrate by Jacobi PCG (the original code's rule) and by multigrid-
// preconditioned CG, the reaction–diffusion backward-Euler step, and the hyperelastic
// substrate's Newton steps (flexible CG, preconditioned by a linear solver).
//
// The iteration (Hestenes–Stiefel, preconditioner M):
//   r = b − A x;  repeat: z = M⁻¹ r,  β = (r·z)/(r·z)_previous (0 on a restart),
//   p = z + β p,  q = A p,  α = (r·z)/(p·q),  x += α p,  r −= α q.
// What differs between the users stays with them, in a `Space` that owns x, b and the work
// vectors and provides (all on its own vectors; the order of the floating-point sums is its
// own, so each user's results are those of its hand-written loop before):
//   bool converged()                   the stop test before preconditioning (‖r‖ small), or
//                                      false where the test needs r·z
//   void precondition()                z ← M⁻¹ r
//   double residual_dot_preconditioned()  r·z
//   bool converged_at(double rz)       the stop test on r·z (the original rᵀD⁻¹r ≤ ψ·fᵀD⁻¹f)
//   double direction_and_apply(double beta, bool restart)   p ← z + βp (p ← z when restarting,
//                                      if the space wants it exact), q ← A p; returns p·q
//   void step(double alpha)            x += αp, r −= αq (and whatever the stop test needs)
//   bool restart_after_step()          true to restart the directions from the current r
//                                      (multigrid: r replaced by the true residual b − A x)
// Optionally, for a preconditioner that changes between applications (an inexact inner solve):
//   double beta_numerator(double rz)   β's numerator instead of r·z, e.g. the flexible CG's
//                                      z·(r − r_previous) (Notay 2000), = −α z·q of the last step
// The space computes its initial residual before the call.
#pragma once

namespace cellmatrix {

struct CgOutcome {
  int iterations = 0;
  bool reached_limit = false;  // stopped by max_iterations, not by the stop test
  bool broke_down = false;     // p·q ≤ 0 or r·z ≤ 0: nothing left to gain in floating point
  bool ended_on_restart = false;  // the last thing done was restart_after_step() → true
};

template <typename Space>
CgOutcome preconditioned_cg(Space& space, int max_iterations) {
  CgOutcome outcome;
  bool restart = true;  // p ← z: the first iteration, or after the space restarted
  double rz = 0.0;
  while (!space.converged()) {
    if (outcome.iterations >= max_iterations) {
      outcome.reached_limit = true;
      break;
    }
    space.precondition();
    const double rz_next = space.residual_dot_preconditioned();
    if (space.converged_at(rz_next)) break;
    double beta = 0.0;
    if (!restart) {
      if constexpr (requires { space.beta_numerator(rz_next); }) {
        beta = space.beta_numerator(rz_next) / rz;
      } else {
        beta = rz_next / rz;
      }
    }
    rz = rz_next;
    const double pq = space.direction_and_apply(beta, restart);
    restart = false;
    if (!(pq > 0.0) || !(rz > 0.0)) {
      outcome.broke_down = true;
      break;
    }
    space.step(rz / pq);
    ++outcome.iterations;
    restart = space.restart_after_step();
  }
  outcome.ended_on_restart = restart;
  return outcome;
}

}  // namespace cellmatrix
