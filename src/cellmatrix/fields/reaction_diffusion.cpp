#include "cellmatrix/fields/reaction_diffusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/core/preconditioned_cg.hpp"

namespace cellmatrix {
namespace {

// Sums run in four interleaved lanes in a fixed order: independent lanes let the compiler use
// SIMD without reassociating (which would make results depend on the compiler's choices), and
// the fixed combination keeps every run bit-identical.
constexpr int kLanes = 4;

double combine(const double (&lanes)[kLanes]) {
  return (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
}

}  // namespace

ReactionDiffusion::ReactionDiffusion(ReactionDiffusionParams params, const Lattice& lattice,
                                     SiteField<double>& field)
    : params_(std::move(params)),
      field_(field),
      geometry_(lattice),
      periodic_x_(lattice.boundary_x() == Boundary::kPeriodic),
      periodic_y_(lattice.boundary_y() == Boundary::kPeriodic),
      use_avx2_(cpu_has_avx2()) {
  const LatticeGeometry& g = field.geometry();
  if (g.width != geometry_.width || g.height != geometry_.height || g.halo != geometry_.halo)
    throw std::invalid_argument("reaction-diffusion: field geometry differs from the lattice");
  if (!(params_.diffusion >= 0.0) || !std::isfinite(params_.diffusion))
    throw std::invalid_argument("reaction-diffusion: D must be finite and >= 0");
  if (!(params_.spacing > 0.0) || !std::isfinite(params_.spacing))
    throw std::invalid_argument("reaction-diffusion: lattice spacing must be > 0");
  if (!(params_.max_rate >= 0.0) || !std::isfinite(params_.max_rate))
    throw std::invalid_argument("reaction-diffusion: the maximum rate must be finite and >= 0");
  if (params_.scheme == TimeScheme::kImplicit &&
      (!(params_.cg_tolerance > 0.0) || params_.cg_max_iterations < 1))
    throw std::invalid_argument("reaction-diffusion: CG tolerance and iteration cap must be > 0");

  d_over_h2_ = params_.diffusion / (params_.spacing * params_.spacing);
  max_rate_ = params_.max_rate;

  const std::size_t n = geometry_.padded_size();
  scratch_.assign(n, 0.0);
  source_.assign(n, 0.0);
  rate_.assign(n, 0.0);
  if (params_.scheme == TimeScheme::kImplicit) {
    cg_b_.assign(n, 0.0);
    cg_r_.assign(n, 0.0);
    cg_z_.assign(n, 0.0);
    cg_p_.assign(n, 0.0);
    cg_q_.assign(n, 0.0);
  }
}

void ReactionDiffusion::select_kernels(KernelChoice kernels) {
  use_avx2_ = use_avx2_kernels(kernels, "reaction-diffusion");
}

double ReactionDiffusion::stable_dt() const {
  const double lambda = 4.0 * d_over_h2_ + max_rate_;
  return lambda > 0.0 ? 1.0 / lambda : std::numeric_limits<double>::infinity();
}

int ReactionDiffusion::substeps_for(double dt) const {
  if (params_.scheme == TimeScheme::kImplicit) return 1;
  const double lambda = 4.0 * d_over_h2_ + max_rate_;
  if (dt * lambda <= 1.0) return 1;
  // Beyond the cap a step would run for hours (and the count would overflow an int).
  if (!(dt * lambda <= kMaxSubsteps)) {
    std::ostringstream msg;
    msg.precision(3);
    msg << "reaction-diffusion: dt = " << dt << " s would need " << dt * lambda
        << " forward-Euler sub-steps (more than " << kMaxSubsteps
        << "); use the implicit scheme or a smaller D or dt";
    throw std::invalid_argument(msg.str());
  }
  // ceil() may land one short when dt·λ is just above an integer; the loop settles it.
  int n = static_cast<int>(std::ceil(dt * lambda));
  while ((dt / n) * lambda > 1.0) ++n;
  return n;
}

void ReactionDiffusion::rates_changed() {
  double lanes[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (int y = 0; y < geometry_.height; ++y) {
    for (int x = 0; x < geometry_.width; ++x) {
      const auto i = static_cast<std::size_t>(geometry_.index(x, y));
      if (!std::isfinite(source_[i]))
        throw std::invalid_argument("reaction-diffusion: a source is not finite");
      if (!(rate_[i] >= 0.0) || rate_[i] > max_rate_)
        throw std::invalid_argument("reaction-diffusion: a rate is outside [0, max_rate]");
      lanes[x % kLanes] += source_[i];
    }
  }
  total_source_ = combine(lanes);
}

inline void ReactionDiffusion::fill_ghosts(double* c) const {
  const int w = geometry_.width;
  const int h = geometry_.height;
  const bool sink = params_.walls == WallBoundary::kSink;
  for (int y = 0; y < h; ++y) {
    double& left = c[geometry_.index(-1, y)];
    double& right = c[geometry_.index(w, y)];
    if (periodic_x_) {
      left = c[geometry_.index(w - 1, y)];
      right = c[geometry_.index(0, y)];
    } else if (sink) {
      left = right = 0.0;
    } else {
      left = c[geometry_.index(0, y)];
      right = c[geometry_.index(w - 1, y)];
    }
  }
  for (int x = 0; x < w; ++x) {
    double& bottom = c[geometry_.index(x, -1)];
    double& top = c[geometry_.index(x, h)];
    if (periodic_y_) {
      bottom = c[geometry_.index(x, h - 1)];
      top = c[geometry_.index(x, 0)];
    } else if (sink) {
      bottom = top = 0.0;
    } else {
      bottom = c[geometry_.index(x, 0)];
      top = c[geometry_.index(x, h - 1)];
    }
  }
}

// Σ over sink faces of the adjacent real value: the discrete Laplacian summed over all real
// sites telescopes to Σ_faces (c_ghost − c_edge), which is −this sum at sink walls, zero at
// mirrored walls and cancels on periodic axes. So D·dt/h² times this is the amount lost.
inline double ReactionDiffusion::sink_edge_sum(const double* c) const {
  if (params_.walls != WallBoundary::kSink) return 0.0;
  const int w = geometry_.width;
  const int h = geometry_.height;
  double sum = 0.0;
  if (!periodic_x_) {
    for (int y = 0; y < h; ++y) sum += c[geometry_.index(0, y)] + c[geometry_.index(w - 1, y)];
  }
  if (!periodic_y_) {
    for (int x = 0; x < w; ++x) sum += c[geometry_.index(x, 0)] + c[geometry_.index(x, h - 1)];
  }
  return sum;
}

// One forward-Euler step of eq. 6.10: out = c + dt·(D∇²c + α − k·c), 5-point ∇². Inline, so
// that ExplicitKernels builds it for each instruction set.
inline void ReactionDiffusion::explicit_step(double* in, double* out, double dt) {
  fill_ghosts(in);
  const int w = geometry_.width;
  const SiteIndex s = geometry_.stride();
  const double r = d_over_h2_ * dt;
  double lanes[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (int y = 0; y < geometry_.height; ++y) {
    const std::size_t base = static_cast<std::size_t>(geometry_.index(0, y));
    // Row pointers with no aliasing, so that the update loop vectorizes.
    const double* __restrict c = in + base;
    const double* __restrict up = c + s;
    const double* __restrict down = c - s;
    double* __restrict o = out + base;
    const double* __restrict src = source_.data() + base;
    const double* __restrict k = rate_.data() + base;
    for (int x = 0; x < w; ++x) {
      const double lap = (c[x - 1] + c[x + 1]) + (down[x] + up[x]) - 4.0 * c[x];
      o[x] = c[x] + r * lap + dt * (src[x] - k[x] * c[x]);
    }
    // The decay Σ k·c in a second pass (one fused with the update does not vectorize).
    int x = 0;
    for (; x + kLanes <= w; x += kLanes) {
      for (int j = 0; j < kLanes; ++j) lanes[j] += k[x + j] * c[x + j];
    }
    for (; x < w; ++x) lanes[0] += k[x] * c[x];
  }
  ledger_.secreted += dt * total_source_;
  ledger_.decayed += dt * combine(lanes);
  ledger_.lost += r * sink_edge_sum(in);
}

// `total_steps` forward-Euler steps from the field, ping-ponging with the scratch buffer;
// returns the buffer that holds the result.
inline double* ReactionDiffusion::run_explicit_steps(double dt, long total_steps) {
  double* current = &field_[0];
  double* other = scratch_.data();
  for (long n = 0; n < total_steps; ++n) {
    explicit_step(current, other, dt);
    std::swap(current, other);
  }
  return current;
}

// run_explicit_steps() built for the baseline x86-64 and for AVX2 (core/cpu_features.hpp: the
// same bits; tests: ReactionDiffusion.Avx2StepsAreBitIdenticalToBaseline). AVX2 runs the ch. 6
// field ≈ 1.6× faster (bench/micro_bench.cpp, BM_ReactionDiffusion450).
struct ReactionDiffusion::ExplicitKernels {
  __attribute__((flatten)) static double* run_baseline(ReactionDiffusion& rd, double dt,
                                                       long steps) {
    return rd.run_explicit_steps(dt, steps);
  }
#if CELLMATRIX_X86_AVX2
  __attribute__((target("avx2"), flatten)) static double* run_avx2(ReactionDiffusion& rd, double dt,
                                                                   long steps) {
    return rd.run_explicit_steps(dt, steps);
  }
#else
  static double* run_avx2(ReactionDiffusion& rd, double dt, long steps) {
    return run_baseline(rd, dt, steps);
  }
#endif
};

// y = A·x with A = (1 + dt·k) − (D·dt/h²)∇², the backward-Euler operator.
void ReactionDiffusion::apply_operator(double* x, double* y, double dt) {
  fill_ghosts(x);
  const SiteIndex s = geometry_.stride();
  const double r = d_over_h2_ * dt;
  const double* k = rate_.data();
  for (int row = 0; row < geometry_.height; ++row) {
    const SiteIndex base = geometry_.index(0, row);
    for (int col = 0; col < geometry_.width; ++col) {
      const SiteIndex i = base + col;
      const double lap = (x[i - 1] + x[i + 1]) + (x[i - s] + x[i + s]) - 4.0 * x[i];
      y[i] = (1.0 + dt * k[i]) * x[i] - r * lap;
    }
  }
}

double ReactionDiffusion::dot(const double* a, const double* b) const {
  double lanes[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (int y = 0; y < geometry_.height; ++y) {
    const SiteIndex base = geometry_.index(0, y);
    for (int x = 0; x < geometry_.width; ++x) lanes[x % kLanes] += a[base + x] * b[base + x];
  }
  return combine(lanes);
}

// The backward-Euler system A c¹ = b for preconditioned_cg (core/preconditioned_cg.hpp) on
// the real sites: Jacobi preconditioner (A's diagonal 1 + 4r + dt·k), stop on
// ‖b − Ac‖₂ ≤ tol·‖b‖₂.
class ReactionDiffusion::ImplicitStepSpace {
 public:
  ImplicitStepSpace(ReactionDiffusion& rd, double dt) : rd_(rd), dt_(dt) {
    for_real([&](SiteIndex i) { b_[i] = x_[i] + dt * rd.source_[static_cast<std::size_t>(i)]; });
    rd.apply_operator(x_, q_, dt);
    for_real([&](SiteIndex i) { res_[i] = b_[i] - q_[i]; });
    limit_ = rd.params_.cg_tolerance * std::sqrt(rd.dot(b_, b_));
  }

  const double* b() const { return b_; }
  double* q() { return q_; }

  bool converged() const { return !(std::sqrt(rd_.dot(res_, res_)) > limit_); }
  void precondition() {
    for_real([&](SiteIndex i) { z_[i] = res_[i] / (1.0 + 4.0 * r_ + dt_ * k_[i]); });
  }
  double residual_dot_preconditioned() const { return rd_.dot(res_, z_); }
  bool converged_at(double) const { return false; }
  double direction_and_apply(double beta, bool restart) {
    if (restart) {
      for_real([&](SiteIndex i) { p_[i] = z_[i]; });
    } else {
      for_real([&](SiteIndex i) { p_[i] = z_[i] + beta * p_[i]; });
    }
    rd_.apply_operator(p_, q_, dt_);
    return rd_.dot(p_, q_);
  }
  void step(double alpha) {
    for_real([&](SiteIndex i) {
      x_[i] += alpha * p_[i];
      res_[i] -= alpha * q_[i];
    });
  }
  bool restart_after_step() const { return false; }

 private:
  template <typename F>
  void for_real(F&& f) const {
    for (int row = 0; row < rd_.geometry_.height; ++row) {
      const SiteIndex base = rd_.geometry_.index(0, row);
      for (int col = 0; col < rd_.geometry_.width; ++col) f(base + col);
    }
  }

  ReactionDiffusion& rd_;
  double dt_;
  double r_ = rd_.d_over_h2_ * dt_;
  const double* k_ = rd_.rate_.data();
  double* x_ = &rd_.field_[0];
  double* b_ = rd_.cg_b_.data();
  double* res_ = rd_.cg_r_.data();
  double* z_ = rd_.cg_z_.data();
  double* p_ = rd_.cg_p_.data();
  double* q_ = rd_.cg_q_.data();
  double limit_ = 0.0;
};

// One backward-Euler step, (1 + dt·k − D·dt∇²) c¹ = c⁰ + dt·α, by Jacobi-preconditioned CG
// (A is symmetric positive definite for all three boundary kinds), started from c⁰.
void ReactionDiffusion::implicit_step(double dt) {
  ImplicitStepSpace space(*this, dt);
  const CgOutcome outcome = preconditioned_cg(space, params_.cg_max_iterations);
  if (outcome.reached_limit) {
    std::ostringstream msg;
    msg << "reaction-diffusion: CG did not converge in " << outcome.iterations
        << " iterations (dt = " << dt << " s)";
    throw std::runtime_error(msg.str());
  }
  last_cg_iterations_ = outcome.iterations;
  double* x = &field_[0];
  const double* b = space.b();
  double* q = space.q();
  const double* k = rate_.data();
  const int w = geometry_.width;
  const int h = geometry_.height;
  const double r = d_over_h2_ * dt;
  // Ledger from the accepted c¹; the true residual b − Ac¹ is the part of the balance that
  // the solver, not the model, accounts for.
  apply_operator(x, q, dt);
  double defect[kLanes] = {0.0, 0.0, 0.0, 0.0};
  double removed[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (int row = 0; row < h; ++row) {
    const SiteIndex base = geometry_.index(0, row);
    for (int col = 0; col < w; ++col) {
      const SiteIndex i = base + col;
      defect[col % kLanes] += b[i] - q[i];
      removed[col % kLanes] += k[i] * x[i];
    }
  }
  ledger_.secreted += dt * total_source_;
  ledger_.decayed += dt * combine(removed);
  ledger_.lost += r * sink_edge_sum(x);
  ledger_.solver_defect += combine(defect);
}

void ReactionDiffusion::advance(double dt, int steps) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("reaction-diffusion: dt must be finite and > 0");
  if (steps < 0) throw std::invalid_argument("reaction-diffusion: steps must be >= 0");
  if (steps == 0) return;
  if (params_.scheme == TimeScheme::kImplicit) {
    for (int n = 0; n < steps; ++n) implicit_step(dt);
    return;
  }
  const int sub = substeps_for(dt);
  if (sub > 1 && params_.on_unstable == UnstablePolicy::kError) {
    std::ostringstream msg;
    msg.precision(6);
    msg << "reaction-diffusion: dt = " << dt << " s violates the forward-Euler stability limit "
        << "dt·(4D/h² + k_max) <= 1 (D = " << params_.diffusion << " m²/s, h = " << params_.spacing
        << " m, k_max = " << max_rate_ << " /s), i.e. dt <= " << stable_dt()
        << " s; use on_unstable = \"substep\" or the implicit scheme";
    throw std::invalid_argument(msg.str());
  }
  const double sub_dt = dt / sub;
  const long total_steps = static_cast<long>(steps) * sub;
  double* result = use_avx2_ ? ExplicitKernels::run_avx2(*this, sub_dt, total_steps)
                             : ExplicitKernels::run_baseline(*this, sub_dt, total_steps);
  // An odd number of steps leaves the result in the scratch buffer.
  if (result != &field_[0]) std::copy(scratch_.begin(), scratch_.end(), &field_[0]);
}

void ReactionDiffusion::save_state(CheckpointWriter& out) const {
  out.write(ledger_);
  out.write(last_cg_iterations_);
  for (const auto* buffer : {&scratch_, &cg_b_, &cg_r_, &cg_z_, &cg_p_, &cg_q_}) {
    out.write_array(*buffer);
  }
}

void ReactionDiffusion::load_state(CheckpointReader& in) {
  ledger_ = in.read<MassLedger>();
  last_cg_iterations_ = in.read<int>();
  for (auto* buffer : {&scratch_, &cg_b_, &cg_r_, &cg_z_, &cg_p_, &cg_q_}) {
    in.read_array_into(std::span<double>(*buffer));
  }
}

double ReactionDiffusion::total() const {
  const double* c = &field_[0];
  double lanes[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (int y = 0; y < geometry_.height; ++y) {
    const SiteIndex base = geometry_.index(0, y);
    for (int x = 0; x < geometry_.width; ++x) lanes[x % kLanes] += c[base + x];
  }
  return combine(lanes);
}

}  // namespace cellmatrix
