#include "cellmatrix/fields/reaction_diffusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {
namespace {

// Sums run in four interleaved lanes in a fixed order: independent lanes let the compiler use
// SIMD without reassociating (which would make results depend on the compiler's choices), and
// the fixed combination keeps every run bit-identical.
constexpr int kLanes = 4;

double combine(const double (&lanes)[kLanes]) {
  return (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
}

void check_rates(const std::vector<double>& rates, const char* name) {
  for (const double r : rates) {
    if (!std::isfinite(r) || r < 0.0)
      throw std::invalid_argument(std::string("reaction-diffusion: ") + name +
                                  " rates must be finite and >= 0");
  }
  if (!rates.empty() && rates[0] != 0.0)
    throw std::invalid_argument(std::string("reaction-diffusion: ") + name +
                                "[0] (the medium) must be 0: only cell sites take part");
}

}  // namespace

ReactionDiffusion::ReactionDiffusion(ReactionDiffusionParams params, const Lattice& lattice,
                                     SiteField<double>& field)
    : params_(std::move(params)),
      field_(field),
      geometry_(lattice),
      periodic_x_(lattice.boundary_x() == Boundary::kPeriodic),
      periodic_y_(lattice.boundary_y() == Boundary::kPeriodic) {
  const LatticeGeometry& g = field.geometry();
  if (g.width != geometry_.width || g.height != geometry_.height || g.halo != geometry_.halo)
    throw std::invalid_argument("reaction-diffusion: field geometry differs from the lattice");
  if (!(params_.diffusion >= 0.0) || !std::isfinite(params_.diffusion))
    throw std::invalid_argument("reaction-diffusion: D must be finite and >= 0");
  if (!(params_.spacing > 0.0) || !std::isfinite(params_.spacing))
    throw std::invalid_argument("reaction-diffusion: lattice spacing must be > 0");
  if (!(params_.decay >= 0.0) || !std::isfinite(params_.decay))
    throw std::invalid_argument("reaction-diffusion: decay rate must be finite and >= 0");
  for (const double a : params_.secretion) {
    if (!std::isfinite(a)) throw std::invalid_argument("reaction-diffusion: secretion not finite");
  }
  if (!params_.secretion.empty() && params_.secretion[0] != 0.0)
    throw std::invalid_argument(
        "reaction-diffusion: secretion[0] (the medium) must be 0: only cells secrete (eq. 6.10)");
  check_rates(params_.uptake, "uptake");
  if (params_.scheme == TimeScheme::kImplicit &&
      (!(params_.cg_tolerance > 0.0) || params_.cg_max_iterations < 1))
    throw std::invalid_argument("reaction-diffusion: CG tolerance and iteration cap must be > 0");

  d_over_h2_ = params_.diffusion / (params_.spacing * params_.spacing);
  // The largest first-order rate any site can have (for the stability bound).
  double max_uptake = 0.0;
  for (const double u : params_.uptake) max_uptake = std::max(max_uptake, u);
  max_rate_ = params_.decay + max_uptake;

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

double ReactionDiffusion::stable_dt() const {
  const double lambda = 4.0 * d_over_h2_ + max_rate_;
  return lambda > 0.0 ? 1.0 / lambda : std::numeric_limits<double>::infinity();
}

int ReactionDiffusion::substeps_for(double dt) const {
  if (params_.scheme == TimeScheme::kImplicit) return 1;
  const double lambda = 4.0 * d_over_h2_ + max_rate_;
  if (dt * lambda <= 1.0) return 1;
  // ceil() may land one short when dt·λ is just above an integer; the loop settles it.
  int n = static_cast<int>(std::ceil(dt * lambda));
  while ((dt / n) * lambda > 1.0) ++n;
  return n;
}

void ReactionDiffusion::rebuild_rates(const CpmState& state) {
  if (rates_state_ == &state && rates_version_ == state.version()) return;
  const Lattice& lattice = state.lattice();
  if (lattice.width() != geometry_.width || lattice.height() != geometry_.height ||
      lattice.halo() != geometry_.halo)
    throw std::invalid_argument("reaction-diffusion: CPM lattice geometry differs from the field");
  const CellRegistry& cells = state.cells();
  const bool decay_medium = params_.decay_region != DecayRegion::kCells;
  const bool decay_cells = params_.decay_region != DecayRegion::kMedium;
  double lanes[kLanes] = {0.0, 0.0, 0.0, 0.0};
  for (int y = 0; y < geometry_.height; ++y) {
    for (int x = 0; x < geometry_.width; ++x) {
      const SiteIndex i = geometry_.index(x, y);
      const CellId id = lattice.at(i);
      double alpha = 0.0;
      double rate = 0.0;
      if (id == kMediumCell) {
        if (decay_medium) rate = params_.decay;
      } else {
        const KindId kind = cells.kind(id);
        if (kind < params_.secretion.size()) alpha = params_.secretion[kind];
        if (kind < params_.uptake.size()) rate = params_.uptake[kind];
        if (decay_cells) rate += params_.decay;
      }
      source_[static_cast<std::size_t>(i)] = alpha;
      rate_[static_cast<std::size_t>(i)] = rate;
      lanes[x % kLanes] += alpha;
    }
  }
  total_source_ = combine(lanes);
  rates_state_ = &state;
  rates_version_ = state.version();
}

void ReactionDiffusion::fill_ghosts(double* c) const {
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
double ReactionDiffusion::sink_edge_sum(const double* c) const {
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

// One forward-Euler step of eq. 6.10: out = c + dt·(D∇²c + α − k·c), 5-point ∇².
void ReactionDiffusion::explicit_step(double* in, double* out, double dt) {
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

// One backward-Euler step, (1 + dt·k − D·dt∇²) c¹ = c⁰ + dt·α, by Jacobi-preconditioned CG
// (A is symmetric positive definite for all three boundary kinds), started from c⁰.
void ReactionDiffusion::implicit_step(double dt) {
  double* x = &field_[0];
  double* b = cg_b_.data();
  double* res = cg_r_.data();
  double* z = cg_z_.data();
  double* p = cg_p_.data();
  double* q = cg_q_.data();
  const double r = d_over_h2_ * dt;
  const double* k = rate_.data();
  const int w = geometry_.width;
  const int h = geometry_.height;
  auto for_real = [&](auto&& f) {
    for (int row = 0; row < h; ++row) {
      const SiteIndex base = geometry_.index(0, row);
      for (int col = 0; col < w; ++col) f(base + col);
    }
  };
  for_real([&](SiteIndex i) { b[i] = x[i] + dt * source_[static_cast<std::size_t>(i)]; });
  apply_operator(x, q, dt);
  for_real([&](SiteIndex i) {
    res[i] = b[i] - q[i];
    z[i] = res[i] / (1.0 + 4.0 * r + dt * k[i]);
    p[i] = z[i];
  });
  const double limit = params_.cg_tolerance * std::sqrt(dot(b, b));
  double rz = dot(res, z);
  int it = 0;
  while (std::sqrt(dot(res, res)) > limit) {
    if (it == params_.cg_max_iterations) {
      std::ostringstream msg;
      msg << "reaction-diffusion: CG did not converge in " << it << " iterations (dt = " << dt
          << " s)";
      throw std::runtime_error(msg.str());
    }
    apply_operator(p, q, dt);
    const double alpha = rz / dot(p, q);
    for_real([&](SiteIndex i) {
      x[i] += alpha * p[i];
      res[i] -= alpha * q[i];
      z[i] = res[i] / (1.0 + 4.0 * r + dt * k[i]);
    });
    const double rz_new = dot(res, z);
    const double beta = rz_new / rz;
    rz = rz_new;
    for_real([&](SiteIndex i) { p[i] = z[i] + beta * p[i]; });
    ++it;
  }
  last_cg_iterations_ = it;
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

void ReactionDiffusion::advance(double dt, int steps, const CpmState& state) {
  if (!(dt > 0.0) || !std::isfinite(dt))
    throw std::invalid_argument("reaction-diffusion: dt must be finite and > 0");
  if (steps < 0) throw std::invalid_argument("reaction-diffusion: steps must be >= 0");
  rebuild_rates(state);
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
  double* current = &field_[0];
  double* other = scratch_.data();
  const long total_steps = static_cast<long>(steps) * sub;
  for (long n = 0; n < total_steps; ++n) {
    explicit_step(current, other, sub_dt);
    std::swap(current, other);
  }
  // An odd number of steps leaves the result in the scratch buffer.
  if (current != &field_[0]) std::copy(scratch_.begin(), scratch_.end(), &field_[0]);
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
