// A reaction–diffusion field on the lattice (thesis ch. 6, eq. 6.4/6.10):
//
//   ∂c/∂t = D∇²c + s(x) − k(x)·c
//
// with a source s (concentration per s) and a first-order removal rate k (1/s) per site. The
// field knows nothing about cells: the coupling phase (coupling/cell_sources.hpp) writes
// s = α(τ(σ))·1[σ>0] and k = ε·1[x in decay region] + u(τ(σ))·1[σ>0] from the CPM
// configuration (eq. 6.10) into source() and rate() whenever it changes. The field is a
// SiteField<double> in the lattice's padded index space, so the chemoinhibition term
// (eq. 6.11) reads c(x′) as `field[attempt.target]`.
//
// Space: 5-point Laplacian with spacing h; one ghost layer in the halo per step carries the
// boundary condition: sink (ghost c = 0, i.e. c vanishes one spacing beyond the last real
// site), no-flux (ghost mirrors the adjacent real site, so the boundary face carries no flux)
// or periodic (ghost is the real site on the other side). Walls take sink or no-flux by
// option; a periodic lattice axis is periodic.
//
// Time: forward Euler (the thesis' scheme), or backward Euler solved by Jacobi-preconditioned
// conjugate gradients for large D·dt. Forward Euler keeps c ≥ 0 and is stable when
// dt·(4D/h² + k_max) ≤ 1 (the centre coefficient 1 − 4D·dt/h² − k·dt stays ≥ 0); the
// von Neumann limit dt·(8D/h² + k) ≤ 2 is weaker. With on_unstable = kError a step beyond
// the limit is refused; with kSubstep it is split into the fewest equal stable sub-steps.
//
// Amounts are sums of c over real sites (multiply by h² for concentration × area). The ledger
// keeps secreted, decayed (decay plus uptake) and sink losses so that
// secreted − decayed − lost − solver_defect = total() − initial total, to round-off; the
// solver defect (Σ of the final linear residual) is zero for forward Euler.
//
// Single-threaded and bit-reproducible (every sum runs in a fixed order); advance() does not
// allocate: buffers are sized once by the constructor.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

enum class WallBoundary { kSink, kNoFlux };
enum class UnstablePolicy { kError, kSubstep };
enum class TimeScheme { kExplicit, kImplicit };

struct ReactionDiffusionParams {
  double diffusion = 0.0;  // D, m²/s
  double spacing = 1.0;    // h = Δx = Δy, m
  // k_max: the largest removal rate a site may get (1/s), for the stability limit of the
  // explicit scheme; rates_changed() refuses a larger one.
  double max_rate = 0.0;
  WallBoundary walls = WallBoundary::kSink;
  UnstablePolicy on_unstable = UnstablePolicy::kError;
  TimeScheme scheme = TimeScheme::kExplicit;
  double cg_tolerance = 1e-13;  // ‖b − Ac‖ ≤ tol·‖b‖ ends the CG iteration
  int cg_max_iterations = 2000;
};

struct MassLedger {
  double secreted = 0.0;
  double decayed = 0.0;        // first-order removal: decay and uptake
  double lost = 0.0;           // flux out through sink walls
  double solver_defect = 0.0;  // Σ(b − Ac) of the implicit solves (0 for explicit)
};

class ReactionDiffusion {
 public:
  // `field` must outlive this object and match `lattice`; its real sites hold the initial c.
  ReactionDiffusion(ReactionDiffusionParams params, const Lattice& lattice,
                    SiteField<double>& field);

  // The source s and removal rate k per padded site (0 until written; halo entries unused).
  // Write them, then call rates_changed(); they hold for every advance() until the next change.
  std::span<double> source() { return source_; }
  std::span<double> rate() { return rate_; }
  std::span<const double> source() const { return source_; }
  std::span<const double> rate() const { return rate_; }
  // Takes new sources and rates: Σ s for the ledger; std::invalid_argument for a source that
  // is not finite or a rate outside [0, max_rate].
  void rates_changed();

  // `steps` steps of length dt (s) with the current sources and rates. Throws
  // std::invalid_argument if dt is unstable under kError.
  void advance(double dt, int steps);

  // Sub-steps per step of length dt (1 when stable, or for the implicit scheme);
  // std::invalid_argument beyond kMaxSubsteps.
  int substeps_for(double dt) const;
  static constexpr double kMaxSubsteps = 1e6;
  // The forward-Euler steps run AVX2 kernels where the CPU has them (the same bits as the
  // baseline ones); tests choose. std::logic_error for AVX2 on a CPU without it.
  void select_kernels(KernelChoice kernels);
  // Largest stable forward-Euler dt: 1 / (4D/h² + k_max).
  double stable_dt() const;

  double total() const;  // Σ c over real sites
  const MassLedger& ledger() const { return ledger_; }
  int last_cg_iterations() const { return last_cg_iterations_; }
  const ReactionDiffusionParams& params() const { return params_; }
  const SiteField<double>& field() const { return field_; }

  // Checkpoints: the ledger, the CG iteration count and the work buffers (an odd number of
  // forward-Euler steps copies the scratch buffer's halo into the field). The concentration
  // itself is the field, saved with the other fields; the sources and rates are a pure
  // function of the configuration, written again by the coupling phase.
  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

 private:
  void fill_ghosts(double* c) const;
  double sink_edge_sum(const double* c) const;
  void explicit_step(double* in, double* out, double dt);
  double* run_explicit_steps(double dt, long total_steps);
  struct ExplicitKernels;  // run_explicit_steps() built for baseline x86-64 and for AVX2
  void implicit_step(double dt);
  class ImplicitStepSpace;  // the preconditioned_cg space of implicit_step()
  void apply_operator(double* x, double* y, double dt);  // y = A x (fills x's ghosts)
  double dot(const double* a, const double* b) const;

  ReactionDiffusionParams params_;
  SiteField<double>& field_;
  LatticeGeometry geometry_;
  bool periodic_x_;
  bool periodic_y_;
  bool use_avx2_;
  double d_over_h2_;
  double max_rate_;
  std::vector<double> scratch_;  // the other forward-Euler buffer
  std::vector<double> source_;   // s per padded site
  std::vector<double> rate_;     // k per padded site
  double total_source_ = 0.0;    // Σ source_ over real sites
  // Conjugate-gradient work vectors (sized only for the implicit scheme).
  std::vector<double> cg_b_, cg_r_, cg_z_, cg_p_, cg_q_;
  int last_cg_iterations_ = 0;
  MassLedger ledger_;
};

}  // namespace cellmatrix
