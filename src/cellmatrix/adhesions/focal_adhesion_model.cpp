#include "cellmatrix/adhesions/focal_adhesion_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "cellmatrix/core/branch_free.hpp"
#include "cellmatrix/core/checkpoint_archive.hpp"
#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/core/portable_exp.hpp"

namespace cellmatrix {

namespace {

// Relative tolerance of the implicit solves (site sizes and pools).
constexpr double kTolerance = 1e-12;
constexpr int kMaxIterations = 100;

// The constants of one adhesion sub-step of length dt, shared by both integrators.
struct SubstepRates {
  double dt = 0.0;
  double slip = 0.0;
  double catch_over_slip = 0.0;  // exp(φ_c − φ_s)
  double max_size = 0.0;
  double inverse_max_size = 0.0;
  double quarter_tension = 0.0;  // a quarter of the tension factor: Φ of the corner-force sum

  static SubstepRates of(const FocalAdhesionParams& params, double dt) {
    SubstepRates rates;
    rates.dt = dt;
    rates.slip = params.slip();
    rates.catch_over_slip = std::exp(params.catch_tension() - rates.slip);
    rates.max_size = params.max_size;
    rates.inverse_max_size = 1.0 / params.max_size;
    rates.quarter_tension = 0.25 * params.tension_factor();
    return rates;
  }

  // Φ of a site: the tension of the sum of the forces at its four corners c.
  double site_tension(const std::int32_t* c, const double* fx, const double* fy) const {
    const double mx = fx[c[0]] + fx[c[1]] + fx[c[2]] + fx[c[3]];
    const double my = fy[c[0]] + fy[c[1]] + fy[c[2]] + fy[c[3]];
    return std::sqrt(mx * mx + my * my) * quarter_tension;
  }
};

// Backward Euler for one cluster over one sub-step (eq. 4.10–4.11), y = N_{k+1}:
//   h(y) = y − n − dt·a·(1 − y/N_b)₊ + dt·D(y) = 0,   a = γ·N_a,  D(y) = y·k_off(φ/y).
// h is convex on (0, N_b] and on [N_b, ∞) (y·exp(φ/y) and y·exp(−φ/y) are convex) and → +∞
// at 0⁺ when φ > 0. If h(n) ≤ 0 (the cluster grows) the root is unique in [n, N_b]. If
// h(n) > 0 (it shrinks) the root continuing n is the largest one below n; Newton from the
// right of it descends to it monotonically (convexity), and when there is none (h' ≤ 0 or a
// step below 0) the cluster ruptures within the sub-step: y = 0.
struct ClusterStep : SubstepRates {
  struct Residual {
    double h = 0.0;
    double dh = 0.0;
  };
  // D(n) and D'(n) at the start of the sub-step: h(n) and h'(n) are affine in a, so one exp()
  // per site serves every pool iteration.
  struct Start {
    double decay = 0.0;
    double decay_slope = 0.0;
  };

  Start start(double n, double phi) const {
    const double x = phi / n;
    const double slip_rate = std::exp(x - slip);            // exp(f − φ_s)
    const double catch_rate = catch_over_slip / slip_rate;  // exp(φ_c − f)
    return {n * (slip_rate + catch_rate), slip_rate * (1.0 - x) + catch_rate * (1.0 + x)};
  }

  Residual residual_at_start(double n, const Start& s, double a) const {
    const bool grows = n < max_size;
    return {dt * s.decay - (grows ? dt * a * (1.0 - n * inverse_max_size) : 0.0),
            1.0 + (grows ? dt * a * inverse_max_size : 0.0) + dt * s.decay_slope};
  }

  Residual residual(double y, double n, double phi, double a) const {
    const double x = phi / y;
    const double slip_rate = std::exp(x - slip);
    const double catch_rate = catch_over_slip / slip_rate;
    const bool grows = y < max_size;
    const double growth = grows ? a * (1.0 - y * inverse_max_size) : 0.0;
    const double growth_slope = grows ? a * inverse_max_size : 0.0;
    return {y - n - dt * growth + dt * y * (slip_rate + catch_rate),
            1.0 + dt * growth_slope + dt * (slip_rate * (1.0 - x) + catch_rate * (1.0 + x))};
  }

  // Root of h in [lo, hi], h(lo) < 0 < h(hi), from y (r = residual at y): Newton, bisection
  // when Newton leaves the bracket. On return r is the residual at a point within the
  // tolerance of the result.
  double bracketed(double lo, double hi, double y, double n, double phi, double a,
                   Residual& r) const {
    for (int it = 0; it < kMaxIterations; ++it) {
      if (r.h == 0.0) return y;
      if (r.h < 0.0) {
        lo = y;
      } else {
        hi = y;
      }
      double next = r.dh > 0.0 ? y - r.h / r.dh : lo;
      if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - y) <= kTolerance * y || hi - lo <= kTolerance * hi) return next;
      y = next;
      r = residual(y, n, phi, a);
    }
    return y;
  }

  // N_{k+1} from n = N_k > 0. guess: a previous solution for a nearby a (or ≤ 0 for none).
  // *size_slope = dN_{k+1}/da (0 after a rupture), for the pool's Newton iteration.
  double solve(double n, double phi, const Start& s, double a, double guess,
               double* size_slope) const {
    *size_slope = 0.0;
    if (n <= 0.0) return 0.0;
    const Residual at_n = residual_at_start(n, s, a);
    Residual r = at_n;
    double y = n;
    if (at_n.h <= 0.0) {
      if (at_n.h == 0.0) return n;  // h(n) ≤ 0 implies n < N_b: the root is in (n, N_b]
      if (guess > n && guess < max_size) {
        y = guess;
        r = residual(y, n, phi, a);
      }
      y = bracketed(n, max_size, y, n, phi, a, r);
    } else {
      if (guess > 0.0 && guess < n) {
        const Residual rg = residual(guess, n, phi, a);
        if (rg.h < 0.0) {
          r = rg;
          y = bracketed(guess, n, guess, n, phi, a, r);
          return finish(y, r, size_slope);
        }
        if (rg.dh > 0.0) {  // right of the minimum with h ≥ 0: right of the largest root
          y = guess;
          r = rg;
        }
      }
      for (int it = 0;; ++it) {
        if (!(r.dh > 0.0)) return 0.0;
        const double next = y - r.h / r.dh;
        if (!(next > 0.0)) return 0.0;
        if (y - next <= kTolerance * y || it >= kMaxIterations) {
          y = next;
          break;
        }
        const Residual rn = residual(next, n, phi, a);
        if (rn.h < 0.0) {  // overshot (only across the kink at N_b): bracketed from here
          r = rn;
          y = bracketed(next, y, next, n, phi, a, r);
          break;
        }
        y = next;
        r = rn;
      }
    }
    return finish(y, r, size_slope);
  }

  double finish(double y, const Residual& r, double* size_slope) const {
    if (r.dh > 0.0 && y < max_size) *size_slope = dt * (1.0 - y * inverse_max_size) / r.dh;
    return y;
  }
};

void require(bool ok, const char* field, const std::string& why) {
  if (!ok) throw std::invalid_argument(std::string("focal adhesions: ") + field + " " + why);
}

}  // namespace

SiteField<double>& add_adhesion_fields(FieldRegistry& registry, const LatticeGeometry& geometry) {
  return registry.add<double>(std::string(kAdhesionSizeField), geometry, 0.0);
}

int FocalAdhesionParams::substeps() const {
  return static_cast<int>(std::lround(fa_time_s / fa_time_step_s));
}

FocalAdhesionParams original_fa_params() {
  return FocalAdhesionParams{};
}

FocalAdhesionParams thesis_fa_params() {
  FocalAdhesionParams p;
  p.growth_rate_per_s = 0.05;
  p.integrin_unit = 1.0;
  p.nascent_size = 5000.0;
  p.max_size = 39062.0;
  p.half_size = 20000.0;
  p.max_bound_per_cell = 8e6;
  p.slip_tension_pn = 7.76;
  p.catch_tension_pn = 4.02;
  p.thickness_m = 10e-6;
  p.empty_below = 100.0;  // the original's 1 unit
  p.reseed = ReseedRule::kThesis;
  p.scale_carried_force = false;
  p.require_both_stall_components = false;
  p.carry_force_before_last_step = false;
  return p;
}

void validate(const FocalAdhesionParams& p) {
  require(std::isfinite(p.fa_time_s) && p.fa_time_s > 0.0, "fa_time_s", "must be > 0");
  require(std::isfinite(p.fa_time_step_s) && p.fa_time_step_s > 0.0, "fa_time_step_s",
          "must be > 0");
  const int n = p.substeps();
  require(n >= 1 && std::abs(n * p.fa_time_step_s - p.fa_time_s) <= 1e-9 * p.fa_time_s,
          "fa_time_step_s", "must divide fa_time_s into a whole number of sub-steps");
  require(std::isfinite(p.motor_velocity_m_per_s) && p.motor_velocity_m_per_s > 0.0,
          "motor_velocity_m_per_s", "must be > 0");
  require(std::isfinite(p.growth_rate_per_s) && p.growth_rate_per_s >= 0.0, "growth_rate_per_s",
          "must be >= 0");
  require(std::isfinite(p.integrin_unit) && p.integrin_unit > 0.0, "integrin_unit", "must be > 0");
  require(std::isfinite(p.nascent_size) && p.nascent_size > 0.0, "nascent_size", "must be > 0");
  require(std::isfinite(p.max_size) && p.max_size >= p.nascent_size, "max_size",
          "must be >= nascent_size");
  require(std::isfinite(p.half_size) && p.half_size >= 0.0, "half_size", "must be >= 0");
  require(std::isfinite(p.max_bound_per_cell) && p.max_bound_per_cell > 0.0, "max_bound_per_cell",
          "must be > 0");
  require(std::isfinite(p.slip_tension_pn), "slip_tension_pn", "must be finite");
  require(std::isfinite(p.catch_tension_pn), "catch_tension_pn", "must be finite");
  require(std::isfinite(p.thickness_m) && p.thickness_m > 0.0, "thickness_m", "must be > 0");
  require(std::isfinite(p.empty_below) && p.empty_below >= 0.0 && p.empty_below <= p.nascent_size,
          "empty_below", "must be in [0, nascent_size]");
}

double catch_slip_off_rate(double tension_per_bond_pn, double slip_pn, double catch_pn) {
  return std::exp(tension_per_bond_pn - slip_pn) + std::exp(-(tension_per_bond_pn - catch_pn));
}

FocalAdhesionModel::FocalAdhesionModel(FocalAdhesionParams params, const Lattice& lattice,
                                       SiteField<double>& adhesion_size,
                                       std::span<const double> stiffness_diagonal)
    : params_(std::move(params)),
      nx_(lattice.width()),
      ny_(lattice.height()),
      size_(adhesion_size) {
  validate(params_);
  const std::size_t nodes = static_cast<std::size_t>(nx_ + 1) * static_cast<std::size_t>(ny_ + 1);
  if (stiffness_diagonal.size() != 2 * nodes) {
    throw std::invalid_argument("focal adhesions: stiffness diagonal has " +
                                std::to_string(stiffness_diagonal.size()) + " entries, expected " +
                                std::to_string(2 * nodes));
  }
  const LatticeGeometry& g = adhesion_size.geometry();
  if (g.width != nx_ || g.height != ny_ || g.halo != lattice.halo()) {
    throw std::invalid_argument("focal adhesions: adhesion_size field of another lattice");
  }
  stiffness_xx_.resize(nodes);
  for (std::size_t k = 0; k < nodes; ++k) stiffness_xx_[k] = stiffness_diagonal[2 * k];
  force_.assign(nodes, Vec2{});
  stall_.assign(nodes, Vec2{});
  carried_.assign(nodes, Vec2{});
  node_slot_.assign(nodes, -1);
  select_kernels();
}

void FocalAdhesionModel::ensure_cell(CellId cell) {
  if (cell >= total_.size()) {
    total_.resize(static_cast<std::size_t>(cell) + 1, 0.0);
    pool_.resize(static_cast<std::size_t>(cell) + 1, params_.max_bound_per_cell);
  }
}

void FocalAdhesionModel::set_total(CellId cell, double total) {
  total_[cell] = total;
  pool_[cell] = std::max(0.0, params_.max_bound_per_cell - total);
}

double FocalAdhesionModel::bound_total(CellId cell) const {
  return cell < total_.size() ? total_[cell] : 0.0;
}

double FocalAdhesionModel::free_pool(CellId cell) const {
  return cell < pool_.size() ? pool_[cell] : params_.max_bound_per_cell;
}

void FocalAdhesionModel::set_force(std::span<const Vec2> force) {
  if (force.size() != force_.size()) {
    throw std::invalid_argument("focal adhesions: set_force needs one force per node");
  }
  previous_nodes_.clear();
  for (std::size_t k = 0; k < force.size(); ++k) {
    force_[k] = force[k];
    if (force[k].x != 0.0 || force[k].y != 0.0 || stall_[k].x != 0.0 || stall_[k].y != 0.0 ||
        carried_[k].x != 0.0 || carried_[k].y != 0.0) {
      previous_nodes_.push_back(static_cast<std::int32_t>(k));
    }
  }
}

// The real cell sites of `state`, grouped by cell (counting sort), into site_index_ and the
// segments; the per-cell totals are recounted from the field.
void FocalAdhesionModel::collect_cell_sites(const CpmState& state) {
  const Lattice& lattice = state.lattice();
  if (lattice.width() != nx_ || lattice.height() != ny_) {
    throw std::invalid_argument("focal adhesions: state of another lattice size");
  }
  const CellId cells = state.cells().cell_count();
  if (cells > 0) ensure_cell(cells - 1);
  cell_count_.assign(static_cast<std::size_t>(cells) + 1, 0);
  for (int y = 0; y < ny_; ++y) {
    const CellId* row = lattice.data() + lattice.index(0, y);
    for (int x = 0; x < nx_; ++x) {
      const CellId c = row[x];
      if (c != kMediumCell && c < cells) ++cell_count_[c + 1];
    }
  }
  segment_cell_.clear();
  segment_begin_.clear();
  for (CellId c = 1; c < cells; ++c) {
    if (cell_count_[c + 1] > 0) {
      segment_cell_.push_back(c);
      segment_begin_.push_back(cell_count_[c]);
    }
    cell_count_[c + 1] += cell_count_[c];
  }
  const std::int32_t total_sites = cell_count_[cells];
  segment_begin_.push_back(total_sites);
  site_index_.resize(static_cast<std::size_t>(total_sites));
  for (int y = 0; y < ny_; ++y) {
    const SiteIndex row_start = lattice.index(0, y);
    const CellId* row = lattice.data() + row_start;
    for (int x = 0; x < nx_; ++x) {
      const CellId c = row[x];
      if (c != kMediumCell && c < cells) site_index_[cell_count_[c]++] = row_start + x;
    }
  }
  for (CellId c = 0; c < cells; ++c) set_total(c, 0.0);
  for (std::size_t s = 0; s + 1 < segment_begin_.size(); ++s) {
    double sum = 0.0;
    for (std::int32_t k = segment_begin_[s]; k < segment_begin_[s + 1]; ++k) {
      sum += size_[site_index_[k]];
    }
    set_total(segment_cell_[s], sum);
  }
}

void FocalAdhesionModel::build_lists(const CpmState& state) {
  collect_cell_sites(state);
  const Lattice& lattice = state.lattice();
  const std::size_t sites = site_index_.size();
  n_.resize(sites);
  corner_.resize(4 * sites);
  node_id_.clear();
  const int nodes_x = nx_ + 1;
  for (std::size_t s = 0; s < sites; ++s) {
    const SiteIndex site = site_index_[s];
    n_[s] = size_[site];
    const int x = lattice.x_of(site), y = lattice.y_of(site);
    const std::int32_t corners[4] = {x + y * nodes_x, x + 1 + y * nodes_x,
                                     x + 1 + (y + 1) * nodes_x, x + (y + 1) * nodes_x};
    for (int k = 0; k < 4; ++k) {
      std::int32_t& slot = node_slot_[corners[k]];
      if (slot < 0) {
        slot = static_cast<std::int32_t>(node_id_.size());
        node_id_.push_back(corners[k]);
      }
      corner_[4 * s + k] = slot;
    }
  }
  for (std::int32_t node : node_id_) node_slot_[node] = -1;
  free_capacity_.assign(segment_cell_.size(), 0.0);
  for (std::size_t g = 0; g < segment_cell_.size(); ++g) {
    double capacity = 0.0;
    for (std::int32_t k = segment_begin_[g]; k < segment_begin_[g + 1]; ++k) {
      const double n = n_[k];
      if (n > 0.0 && n < params_.max_size) capacity += 1.0 - n / params_.max_size;
    }
    free_capacity_[g] = capacity;
  }
}

void FocalAdhesionModel::prepare_forces(std::span<const Vec2> stall_force) {
  const std::size_t nodes = node_id_.size();
  fx_.resize(nodes);
  fy_.resize(nodes);
  fsx_.resize(nodes);
  fsy_.resize(nodes);
  decay_.resize(nodes);
  const int nodes_x = nx_ + 1;
  const double dt_v0 = params_.fa_time_step_s * params_.motor_velocity_m_per_s;
  for (std::size_t m = 0; m < nodes; ++m) {
    const std::int32_t node = node_id_[m];
    Vec2 fs = stall_force[node];
    Vec2 f0 = force_[node];
    if (params_.require_both_stall_components && !(fs.x != 0.0 && fs.y != 0.0)) {
      fs = Vec2{};
      f0 = Vec2{};
    }
    if (params_.scale_carried_force) {
      const int i = node % nodes_x, j = node / nodes_x;
      int mature = 0;
      for (int y = j - 1; y <= j; ++y) {
        for (int x = i - 1; x <= i; ++x) {
          if (x >= 0 && y >= 0 && x < nx_ && y < ny_ && size_.at(x, y) > params_.nascent_size) {
            ++mature;
          }
        }
      }
      f0 = (0.25 * mature) * f0;
    }
    fsx_[m] = fs.x;
    fsy_[m] = fs.y;
    fx_[m] = f0.x;
    fy_[m] = f0.y;
    // exp(−Δt/t_k), t_k = |F_s|/(v₀·K_xx); t_k = 0 (F_s = 0) relaxes at once.
    const double magnitude = std::hypot(fs.x, fs.y);
    decay_[m] = magnitude > 0.0 ? std::exp(-dt_v0 * stiffness_xx_[node] / magnitude) : 0.0;
  }
  for (std::int32_t node : previous_nodes_) {
    force_[node] = stall_[node] = carried_[node] = Vec2{};
  }
  for (std::size_t m = 0; m < nodes; ++m) {
    stall_[node_id_[m]] = {fsx_[m], fsy_[m]};
    carried_[node_id_[m]] = {fx_[m], fy_[m]};
  }
}

void FocalAdhesionModel::relax_forces() {
  const std::size_t nodes = node_id_.size();
  double* fx = fx_.data();
  double* fy = fy_.data();
  const double* sx = fsx_.data();
  const double* sy = fsy_.data();
  const double* decay = decay_.data();
  for (std::size_t m = 0; m < nodes; ++m) {
    fx[m] = sx[m] + (fx[m] - sx[m]) * decay[m];
    fy[m] = sy[m] + (fy[m] - sy[m]) * decay[m];
  }
}

namespace {

// The explicit sub-step of one cell's sites: the exponent Φ/N − φ_s of each site (from the
// sum of its corner forces), its exp (the slip rate) and the update, one site at a time. The
// exp is portable_exp(), a few multiplications and additions instead of a libm call, so the
// loop vectorizes; built for the baseline and for AVX2 (explicit_sites_baseline/_avx2), it
// gives the same bits in both. Sites with N ≤ 0 compute garbage (Φ/0), which the update
// discards: their size stays as it was, outside the sums.
struct ExplicitSites : SubstepRates {
  double growth_rate = 0.0;

  void advance(std::int32_t count, const std::int32_t* __restrict corner,
               const double* __restrict fx, const double* __restrict fy,
               double* __restrict sizes) const {
    for (std::int32_t s = 0; s < count; ++s) {
      const double n = sizes[s];
      const double slip_rate = portable_exp(site_tension(corner + 4 * s, fx, fy) / n - slip);
      const double off_rate = slip_rate + catch_over_slip / slip_rate;
      const double below_max_growth = growth_rate * (1.0 - n * inverse_max_size);
      // Bit-mask selections: with ?: GCC threads the loop into branches and cannot vectorize.
      const double growth = select_if(n < max_size, below_max_growth, 0.0);
      const double stepped = n + dt * (growth - off_rate * n);
      const double next = select_if(stepped > 0.0, stepped, 0.0);
      sizes[s] = select_if(n <= 0.0, n, next);
    }
  }
};

// __restrict here too: inlined, the site loop loses its own (GCC then assumes the corner
// gathers may alias `sizes` and does not vectorize).
__attribute__((flatten)) void explicit_sites_baseline(const ExplicitSites& step, std::int32_t count,
                                                      const std::int32_t* __restrict corner,
                                                      const double* __restrict fx,
                                                      const double* __restrict fy,
                                                      double* __restrict sizes) {
  step.advance(count, corner, fx, fy, sizes);
}
#if CELLMATRIX_X86_AVX2
__attribute__((target("avx2"), flatten)) void explicit_sites_avx2(
    const ExplicitSites& step, std::int32_t count, const std::int32_t* __restrict corner,
    const double* __restrict fx, const double* __restrict fy, double* __restrict sizes) {
  step.advance(count, corner, fx, fy, sizes);
}
#endif

using ExplicitSitesKernel = void (*)(const ExplicitSites&, std::int32_t,
                                     const std::int32_t* __restrict, const double* __restrict,
                                     const double* __restrict, double* __restrict);

ExplicitSitesKernel explicit_sites_kernel(bool avx2) {
#if CELLMATRIX_X86_AVX2
  if (avx2) return explicit_sites_avx2;
#endif
  (void)avx2;  // select_kernels() never sets it without the AVX2 build
  return explicit_sites_baseline;
}

KernelChoice forced_kernels = KernelChoice::automatic;

}  // namespace

void force_focal_adhesion_kernels(KernelChoice kernels) {
  forced_kernels = kernels;
}

void FocalAdhesionModel::select_kernels() {
  avx2_kernels_ = use_avx2_kernels(forced_kernels, "focal adhesions");
}

void FocalAdhesionModel::explicit_substep(double dt) {
  ExplicitSites step{SubstepRates::of(params_, dt)};
  const double gamma = params_.growth_rate_per_s;
  double* sizes = n_.data();
  const ExplicitSitesKernel advance_sites = explicit_sites_kernel(avx2_kernels_);
  for (std::size_t g = 0; g < segment_cell_.size(); ++g) {
    const CellId cell = segment_cell_[g];
    // Growth from the pool at the start of the sub-step, never more than the pool holds.
    const double demand = dt * gamma * free_capacity_[g];
    step.growth_rate = gamma * pool_[cell] * (demand > 1.0 ? 1.0 / demand : 1.0);
    const std::int32_t begin = segment_begin_[g], count = segment_begin_[g + 1] - begin;
    advance_sites(step, count, corner_.data() + 4 * static_cast<std::size_t>(begin), fx_.data(),
                  fy_.data(), sizes + begin);
    double sum = 0.0;
    double capacity = 0.0;
    for (std::int32_t s = begin; s < begin + count; ++s) {
      const double next = sizes[s];
      if (!(next > 0.0)) continue;  // what it skips adds +0.0 or was skipped in one loop too
      sum += next;
      if (next < step.max_size) capacity += 1.0 - next * step.inverse_max_size;
    }
    set_total(cell, sum);
    free_capacity_[g] = capacity;
  }
}

void FocalAdhesionModel::implicit_substep(double dt) {
  const ClusterStep step{SubstepRates::of(params_, dt)};
  const double gamma = params_.growth_rate_per_s;
  const double max_bound = params_.max_bound_per_cell;
  const std::size_t sites = n_.size();
  phi_.resize(sites);
  trial_.resize(sites);
  slope_.resize(sites);
  start_decay_.resize(sites);
  start_slope_.resize(sites);
  for (std::size_t s = 0; s < sites; ++s) {
    if (n_[s] <= 0.0) continue;
    phi_[s] = step.site_tension(corner_.data() + 4 * s, fx_.data(), fy_.data());
    const ClusterStep::Start start = step.start(n_[s], phi_[s]);
    start_decay_[s] = start.decay;
    start_slope_[s] = start.decay_slope;
  }
  for (std::size_t g = 0; g < segment_cell_.size(); ++g) {
    const CellId cell = segment_cell_[g];
    const std::int32_t begin = segment_begin_[g], end = segment_begin_[g + 1];
    // Φ(P) = P + ΣN_{k+1}(P) − N_m is increasing in the pool P; its root is the implicit
    // pool. Φ(N_m) ≥ 0; Φ(0) ≥ 0 means the cell is at capacity (P = 0).
    bool first = true;  // later evaluations start from the previous one's sizes
    auto evaluate = [&](double pool, double* derivative) {
      double sum = 0.0, slope_sum = 0.0;
      for (std::int32_t s = begin; s < end; ++s) {
        const double n = n_[s];
        if (n <= 0.0) {
          trial_[s] = slope_[s] = 0.0;
          continue;
        }
        trial_[s] = step.solve(n, phi_[s], {start_decay_[s], start_slope_[s]}, gamma * pool,
                               first ? 0.0 : trial_[s], &slope_[s]);
        sum += trial_[s];
        slope_sum += slope_[s];
      }
      first = false;
      *derivative = 1.0 + gamma * slope_sum;
      return pool + sum - max_bound;
    };
    double lo = 0.0, hi = max_bound;
    double pool = std::clamp(pool_[cell], lo, hi);
    bool tried_zero = false;
    for (int it = 0; it < kMaxIterations; ++it) {
      double derivative = 1.0;
      const double phi = evaluate(pool, &derivative);
      if (pool == 0.0) tried_zero = true;
      if (phi >= 0.0 && pool == 0.0) break;
      if (std::abs(phi) <= kTolerance * max_bound) break;
      if (phi < 0.0) {
        lo = pool;
      } else {
        hi = pool;
      }
      double next = pool - phi / derivative;
      if (!(next > lo && next < hi)) next = (lo == 0.0 && !tried_zero) ? 0.0 : 0.5 * (lo + hi);
      if (std::abs(next - pool) <= kTolerance * max_bound) {
        pool = next;
        evaluate(pool, &derivative);
        break;
      }
      pool = next;
    }
    double sum = 0.0;
    double capacity = 0.0;
    for (std::int32_t s = begin; s < end; ++s) {
      const double next = trial_[s];
      n_[s] = next;
      sum += next;
      if (next > 0.0 && next < params_.max_size) capacity += 1.0 - next * step.inverse_max_size;
    }
    set_total(cell, sum);
    free_capacity_[g] = capacity;
  }
}

void FocalAdhesionModel::advance_mcs(const CpmState& state, std::span<const Vec2> stall_force) {
  if (stall_force.size() != force_.size()) {
    throw std::invalid_argument("focal adhesions: stall force needs one entry per node");
  }
  build_lists(state);
  prepare_forces(stall_force);
  const int substeps = params_.substeps();
  const double dt = params_.fa_time_step_s;
  const bool keep_last = params_.carry_force_before_last_step;
  for (int k = 0; k < substeps; ++k) {
    const bool last = k == substeps - 1;
    if (params_.integrator == FaIntegrator::kExplicitEuler) {
      explicit_substep(dt);  // with F(k·Δt)
      if (last && keep_last) break;
      relax_forces();
    } else {
      if (last && keep_last) {
        last_fx_.assign(fx_.begin(), fx_.end());
        last_fy_.assign(fy_.begin(), fy_.end());
      }
      relax_forces();
      implicit_substep(dt);  // with F((k+1)·Δt)
    }
  }
  finish_mcs(keep_last && params_.integrator == FaIntegrator::kExponential);
}

void FocalAdhesionModel::finish_mcs(bool carried_last_step_force) {
  const std::size_t nodes = node_id_.size();
  const std::vector<double>& fx = carried_last_step_force ? last_fx_ : fx_;
  const std::vector<double>& fy = carried_last_step_force ? last_fy_ : fy_;
  for (std::size_t m = 0; m < nodes; ++m) force_[node_id_[m]] = {fx[m], fy[m]};
  previous_nodes_.assign(node_id_.begin(), node_id_.end());

  const bool zero_nascent = params_.reseed == ReseedRule::kThesis;
  for (std::size_t g = 0; g < segment_cell_.size(); ++g) {
    double sum = 0.0;
    for (std::int32_t s = segment_begin_[g]; s < segment_begin_[g + 1]; ++s) {
      double n = n_[s];
      if (zero_nascent && n < params_.nascent_size) n = 0.0;
      size_[site_index_[s]] = n;
      sum += n;
    }
    set_total(segment_cell_[g], sum);
  }
}

void FocalAdhesionModel::on_copy_accepted(const CopyAttempt& attempt) {
  ensure_cell(std::max(attempt.source_cell, attempt.target_cell));
  double& n = size_[attempt.target];
  if (attempt.target_cell != kMediumCell) {
    set_total(attempt.target_cell, total_[attempt.target_cell] - n);
  }
  n = 0.0;
  if (attempt.source_cell != kMediumCell) {
    const double given = std::min(params_.nascent_size, pool_[attempt.source_cell]);
    n = given;
    set_total(attempt.source_cell, total_[attempt.source_cell] + given);
  }
}

namespace {

// The first `count` entries of `items` become a uniformly random ordered sample without
// replacement (partial Fisher–Yates).
void shuffle_prefix(std::vector<SiteIndex>& items, std::size_t count, RandomStream& random) {
  const std::size_t size = items.size();
  for (std::size_t i = 0; i < count && i + 1 < size; ++i) {
    const std::size_t j = i + random.below(static_cast<std::uint32_t>(size - i));
    std::swap(items[i], items[j]);
  }
}

}  // namespace

void FocalAdhesionModel::reseed(const CpmState& state, RandomStream& random) {
  collect_cell_sites(state);
  const double nascent = params_.nascent_size;
  for (std::size_t g = 0; g < segment_cell_.size(); ++g) {
    const CellId cell = segment_cell_[g];
    candidates_.clear();
    std::size_t picks = 0;
    for (std::int32_t s = segment_begin_[g]; s < segment_begin_[g + 1]; ++s) {
      const double n = size_[site_index_[s]];
      if (params_.reseed == ReseedRule::kThesis) {
        if (n <= 0.0) candidates_.push_back(site_index_[s]);
      } else {
        if (n < nascent) candidates_.push_back(site_index_[s]);
        if (n < params_.empty_below) ++picks;
      }
    }
    if (params_.reseed == ReseedRule::kThesis) {
      picks = candidates_.size();
      // Random order only matters when the pool cannot serve every empty site.
      if (static_cast<double>(picks) * nascent > pool_[cell]) {
        shuffle_prefix(candidates_, picks, random);
      }
    } else {
      shuffle_prefix(candidates_, picks, random);
    }
    double total = total_[cell];
    for (std::size_t k = 0; k < picks; ++k) {
      double& n = size_[candidates_[k]];
      const double raise = std::min(nascent - n, std::max(0.0, params_.max_bound_per_cell - total));
      if (raise <= 0.0) continue;
      n += raise;
      total += raise;
    }
    set_total(cell, total);
  }
}

void FocalAdhesionModel::initialise(const CpmState& state, RandomStream& random) {
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) size_.at(x, y) = 0.0;
  }
  std::fill(force_.begin(), force_.end(), Vec2{});
  std::fill(stall_.begin(), stall_.end(), Vec2{});
  std::fill(carried_.begin(), carried_.end(), Vec2{});
  previous_nodes_.clear();
  std::fill(total_.begin(), total_.end(), 0.0);
  std::fill(pool_.begin(), pool_.end(), params_.max_bound_per_cell);
  const ReseedRule rule = params_.reseed;
  params_.reseed = ReseedRule::kThesis;  // every (empty) cell site gets N₀
  reseed(state, random);
  params_.reseed = rule;
}

void FocalAdhesionModel::save_state(CheckpointWriter& out) const {
  out.write(std::int32_t{nx_});
  out.write(std::int32_t{ny_});
  out.write_array(force_);
  out.write_array(stall_);
  out.write_array(carried_);
  out.write_array(total_);
  out.write_array(pool_);
  out.write_array(node_slot_);
  out.write_array(previous_nodes_);
  for (const auto* list : {&site_index_, &corner_, &segment_begin_, &node_id_}) {
    out.write_array(*list);
  }
  out.write_array(segment_cell_);
  for (const auto* list : {&n_, &free_capacity_, &fx_, &fy_, &fsx_, &fsy_, &decay_, &last_fx_,
                           &last_fy_, &phi_, &trial_, &slope_, &start_decay_, &start_slope_}) {
    out.write_array(*list);
  }
}

void FocalAdhesionModel::load_state(CheckpointReader& in) {
  const auto nx = in.read<std::int32_t>();
  const auto ny = in.read<std::int32_t>();
  if (nx != nx_ || ny != ny_) in.fail("focal adhesions of another lattice size");
  in.read_array_into(std::span<Vec2>(force_));
  in.read_array_into(std::span<Vec2>(stall_));
  in.read_array_into(std::span<Vec2>(carried_));
  in.read_array(total_);
  in.read_array(pool_);
  in.read_array_into(std::span<std::int32_t>(node_slot_));
  in.read_array(previous_nodes_);
  for (auto* list : {&site_index_, &corner_, &segment_begin_, &node_id_}) in.read_array(*list);
  in.read_array(segment_cell_);
  for (auto* list : {&n_, &free_capacity_, &fx_, &fy_, &fsx_, &fsy_, &decay_, &last_fx_, &last_fy_,
                     &phi_, &trial_, &slope_, &start_decay_, &start_slope_}) {
    in.read_array(*list);
  }
  const std::size_t nodes = force_.size();
  if (total_.size() != pool_.size() ||
      std::any_of(previous_nodes_.begin(), previous_nodes_.end(),
                  [&](std::int32_t k) { return k < 0 || static_cast<std::size_t>(k) >= nodes; })) {
    in.fail("inconsistent focal-adhesion tables");
  }
}

std::vector<CellAdhesionSummary> FocalAdhesionModel::summarise(const CpmState& state,
                                                               int bins) const {
  if (bins < 1) throw std::invalid_argument("focal adhesions: summarise needs bins >= 1");
  const Lattice& lattice = state.lattice();
  const CellId cells = state.cells().cell_count();
  std::vector<CellAdhesionSummary> out(cells);
  for (CellId c = 0; c < cells; ++c) {
    out[c].cell = c;
    out[c].histogram.assign(static_cast<std::size_t>(bins), 0);
  }
  const double width = params_.max_size / bins;
  for (int y = 0; y < ny_; ++y) {
    for (int x = 0; x < nx_; ++x) {
      const CellId c = lattice.at(x, y);
      if (c == kMediumCell || c >= cells) continue;
      const double n = size_.at(x, y);
      CellAdhesionSummary& s = out[c];
      ++s.sites;
      if (n > params_.nascent_size) ++s.mature_sites;
      s.total += n;
      const int bin = std::clamp(static_cast<int>(n / width), 0, bins - 1);
      ++s.histogram[static_cast<std::size_t>(bin)];
    }
  }
  for (CellId c = 0; c < cells; ++c) {
    out[c].pool = std::max(0.0, params_.max_bound_per_cell - out[c].total);
  }
  return out;
}

}  // namespace cellmatrix
