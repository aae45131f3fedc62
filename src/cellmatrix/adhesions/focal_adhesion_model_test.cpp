// Focal adhesions: the catch–slip off-rate, the cluster ODE's steady state at constant force,
// the force build-up of eq. 4.8 (with the original's switches), explicit vs implicit sub-steps,
// the integrin pool, CPM bookkeeping, both re-seeding rules and the summaries.
#include "cellmatrix/adhesions/focal_adhesion_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
#include <memory>
#include <numeric>
#include <set>
#include <vector>

#include "cellmatrix/core/cpu_features.hpp"
#include "cellmatrix/substrate/elastic_problem.hpp"

namespace cellmatrix {
namespace {

constexpr double kSpacing = 2.5e-6;

// One lattice with its adhesion field and a focal-adhesion model on a uniform substrate.
struct FaWorld {
  CpmState state;
  FieldRegistry fields;
  SiteField<double>* size = nullptr;
  std::vector<double> diagonal;
  std::unique_ptr<FocalAdhesionModel> model;

  FaWorld(int width, int height, double youngs_modulus = 10e3)
      : state(Lattice(width, height, Boundary::kWall, Boundary::kWall, 2),
              CellRegistry({{"medium", 0.0}, {"cell", 300.0}}, 0, 0), Neighbourhood::of_order(2)) {
    size = &add_adhesion_fields(fields, LatticeGeometry(state.lattice()));
    ElasticProblem problem;
    problem.mesh = StructuredMesh{width, height, kSpacing};
    problem.youngs_modulus = ElementModuli(width, height, youngs_modulus);
    problem.fixed = fixed_border(problem.mesh);
    diagonal = stiffness_diagonal(problem, unit_element_stiffness(problem.poisson_ratio));
  }
  void make_model(const FocalAdhesionParams& params) {
    model = std::make_unique<FocalAdhesionModel>(params, state.lattice(), *size, diagonal);
  }
  std::size_t nodes() const {
    return static_cast<std::size_t>(state.lattice().width() + 1) *
           static_cast<std::size_t>(state.lattice().height() + 1);
  }
  int node(int i, int j) const { return i + j * (state.lattice().width() + 1); }
  // Disc r² ≤ radius2 of a new cell centred on site (cx, cy); returns its id.
  CellId add_disc(int cx, int cy, int radius2) {
    const CellId id = state.add_cell(1);
    for (int y = 0; y < state.lattice().height(); ++y) {
      for (int x = 0; x < state.lattice().width(); ++x) {
        if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= radius2) {
          state.copy_site(state.lattice().index(x, y), id);
        }
      }
    }
    return id;
  }
  // All-pairs first-moment-of-area stall forces divided by the area (eq. 4.9 without line of
  // sight): F_i = μ·n·(x̄ − x_i)/(a·t), μ = 1e-3 N/m, t = 1 µm, over the cell's interior nodes.
  std::vector<Vec2> fma_stall_force(CellId cell, double mu = 1e-3, double thickness = 1e-6) const {
    const Lattice& lattice = state.lattice();
    const int w = lattice.width(), h = lattice.height();
    std::vector<int> cell_nodes;
    for (int j = 1; j < h; ++j) {
      for (int i = 1; i < w; ++i) {
        bool in = false;
        for (int y = j - 1; y <= j; ++y) {
          for (int x = i - 1; x <= i; ++x) in = in || lattice.at(x, y) == cell;
        }
        if (in) cell_nodes.push_back(node(i, j));
      }
    }
    double sx = 0.0, sy = 0.0;
    for (int n : cell_nodes) {
      sx += n % (w + 1);
      sy += n / (w + 1);
    }
    const double count = static_cast<double>(cell_nodes.size());
    const double scale =
        mu * count * kSpacing / (static_cast<double>(state.cells().area(cell)) * thickness);
    std::vector<Vec2> force(nodes());
    for (int n : cell_nodes) {
      force[static_cast<std::size_t>(n)] = {scale * (sx / count - n % (w + 1)),
                                            scale * (sy / count - n / (w + 1))};
    }
    return force;
  }
  double field_total(CellId cell) const {
    double sum = 0.0;
    for (int y = 0; y < state.lattice().height(); ++y) {
      for (int x = 0; x < state.lattice().width(); ++x) {
        if (state.lattice().at(x, y) == cell) sum += size->at(x, y);
      }
    }
    return sum;
  }
  std::vector<double> cell_sizes(CellId cell) const {
    std::vector<double> out;
    for (int y = 0; y < state.lattice().height(); ++y) {
      for (int x = 0; x < state.lattice().width(); ++x) {
        if (state.lattice().at(x, y) == cell) out.push_back(size->at(x, y));
      }
    }
    return out;
  }
};

FocalAdhesionParams plain_params() {
  FocalAdhesionParams p = original_fa_params();
  p.scale_carried_force = false;
  p.carry_force_before_last_step = false;
  return p;
}

// ---- off-rate ----------------------------------------------------------------------------

double minimum_off_rate(double slip, double catch_tension) {
  // Golden-section search of k_off(f) on [0, 20] pN per bond.
  double a = 0.0, b = 20.0;
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 200; ++it) {
    const double c = b - r * (b - a), d = a + r * (b - a);
    if (catch_slip_off_rate(c, slip, catch_tension) < catch_slip_off_rate(d, slip, catch_tension)) {
      b = d;
    } else {
      a = c;
    }
  }
  return catch_slip_off_rate(0.5 * (a + b), slip, catch_tension);
}

// Minimum 2·exp((φ_c − φ_s)/2): 0.305/s with the original's labels, 13.1/s with the table's.
TEST(FocalAdhesion, CatchSlipOffRateMinimum) {
  FocalAdhesionParams p = original_fa_params();
  const double original = minimum_off_rate(p.slip(), p.catch_tension());
  EXPECT_NEAR(original, 2.0 * std::exp((4.02 - 7.78) / 2.0), 1e-9);
  EXPECT_NEAR(original, 0.3, 0.01);
  p.labels = CatchSlipLabels::kThesisTable;
  EXPECT_DOUBLE_EQ(p.slip(), 4.02);
  EXPECT_DOUBLE_EQ(p.catch_tension(), 7.78);
  const double table = minimum_off_rate(p.slip(), p.catch_tension());
  EXPECT_NEAR(table, 2.0 * std::exp((7.78 - 4.02) / 2.0), 1e-6);
  EXPECT_NEAR(table, 13.1, 0.1);
  // No load: the catch term dominates, exp(φ_c) + exp(−φ_s).
  EXPECT_NEAR(catch_slip_off_rate(0.0, 7.78, 4.02), std::exp(4.02) + std::exp(-7.78), 1e-12);
}

// ---- steady state at constant force ------------------------------------------------------

// g(N) = γ·(N_m − N)·(1 − N/N_b) − k_off(φ/N)·N for one site holding the whole cell.
double single_site_rate(const FocalAdhesionParams& p, double phi, double n) {
  const double growth =
      n < p.max_size ? p.growth_rate_per_s * (p.max_bound_per_cell - n) * (1.0 - n / p.max_size)
                     : 0.0;
  return growth - catch_slip_off_rate(phi / n, p.slip(), p.catch_tension()) * n;
}

// The stable root of g in [N₀, N_b] by bisection (g(N₀) > 0 > g(N_b)).
double steady_state(const FocalAdhesionParams& p, double phi) {
  double lo = p.nascent_size, hi = p.max_size;
  if (single_site_rate(p, phi, lo) <= 0.0) {  // the root lies below N₀
    lo = 1e-9;
    hi = p.nascent_size;
  }
  EXPECT_GT(single_site_rate(p, phi, lo), 0.0);
  EXPECT_LT(single_site_rate(p, phi, hi), 0.0);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (single_site_rate(p, phi, mid) > 0.0 ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// A one-site cell under a constant force (F₀ = F_s on its four corners, so F(t) = F_s): N
// reaches the root of γ(N_m − N)(1 − N/N_b) = k_off(φ/N)·N, for both integrators, with the
// pool coupled. Fixed points of explicit and backward Euler are exact roots of g, so the
// match is to solver precision.
TEST(FocalAdhesion, ClusterReachesAnalyticSteadyStateAtConstantForce) {
  for (FaIntegrator integrator : {FaIntegrator::kExplicitEuler, FaIntegrator::kExponential}) {
    for (double phi : {0.0, 150.0, 400.0}) {
      FaWorld s(12, 12);
      const CellId cell = s.add_disc(5, 5, 0);
      FocalAdhesionParams p = plain_params();
      p.integrator = integrator;
      s.make_model(p);
      RandomStream random(1, 7, 0);
      s.model->initialise(s.state, random);
      ASSERT_DOUBLE_EQ(s.size->at(5, 5), p.nascent_size);
      const double f = phi / p.tension_factor();  // N/m on every corner: |mean| = f
      std::vector<Vec2> stall(s.nodes());
      for (int node : {s.node(5, 5), s.node(6, 5), s.node(6, 6), s.node(5, 6)}) {
        stall[static_cast<std::size_t>(node)] = {0.6 * f, 0.8 * f};
      }
      s.model->set_force(stall);
      for (int mcs = 0; mcs < 40; ++mcs) s.model->advance_mcs(s.state, stall);
      const double expected = steady_state(p, phi);
      EXPECT_NEAR(s.size->at(5, 5), expected, 1e-7 * expected)
          << "phi " << phi << " integrator " << static_cast<int>(integrator);
      EXPECT_NEAR(s.model->bound_total(cell) + s.model->free_pool(cell), p.max_bound_per_cell,
                  1e-9 * p.max_bound_per_cell);
      for (int node : {s.node(5, 5), s.node(6, 6)}) {
        EXPECT_DOUBLE_EQ(s.model->force()[static_cast<std::size_t>(node)].x, 0.6 * f);
      }
    }
  }
}

// ---- force build-up ----------------------------------------------------------------------

// Eq. 4.8 over one MCS: F(t_FA) = F_s + (F₀ − F_s)·exp(−t_FA/t_k), t_k = |F_s|/(v₀·K_xx), from
// F₀ = 0 and then from the carried force under new stall forces; with option (c) the MCS
// ends at t_FA − Δt_FA; with option (a) F₀ is scaled by the fraction of mature corners.
TEST(FocalAdhesion, ForceBuildUpMatchesEquation48) {
  for (bool before_last : {false, true}) {
    for (bool scale_carried : {false, true}) {
      FaWorld s(40, 40);
      const CellId cell = s.add_disc(20, 20, 100);
      ASSERT_EQ(s.state.cells().area(cell), 317);
      FocalAdhesionParams p = plain_params();
      p.carry_force_before_last_step = before_last;
      p.scale_carried_force = scale_carried;
      s.make_model(p);
      RandomStream random(3, 7, 0);
      s.model->initialise(s.state, random);
      const double t = before_last ? p.fa_time_s - p.fa_time_step_s : p.fa_time_s;
      auto t_k = [&](const Vec2& fs, int node) {
        return std::hypot(fs.x, fs.y) /
               (p.motor_velocity_m_per_s * s.diagonal[2 * static_cast<std::size_t>(node)]);
      };
      const std::vector<Vec2> stall = s.fma_stall_force(cell);
      s.model->advance_mcs(s.state, stall);
      std::vector<Vec2> first(s.model->force().begin(), s.model->force().end());
      double largest = 0.0;
      for (std::size_t n = 0; n < s.nodes(); ++n) {
        const Vec2 fs = stall[n];
        const double decay =
            fs.x == 0.0 && fs.y == 0.0 ? 0.0 : std::exp(-t / t_k(fs, static_cast<int>(n)));
        const Vec2 expected = (1.0 - decay) * fs;
        EXPECT_NEAR(first[n].x, expected.x, 1e-12 * std::abs(fs.x) + 1e-300) << n;
        EXPECT_NEAR(first[n].y, expected.y, 1e-12 * std::abs(fs.y) + 1e-300) << n;
        largest = std::max(largest, std::hypot(fs.x, fs.y));
      }
      // The realistic scale: t_k of the strongest node is ~10 s at 10 kPa.
      EXPECT_GT(largest, 0.01);
      // Second MCS with half the stall force: build-down from the carried force.
      std::vector<Vec2> stall2(stall.size());
      for (std::size_t n = 0; n < stall.size(); ++n) stall2[n] = 0.5 * stall[n];
      const std::vector<double> sizes_before = [&] {
        std::vector<double> v;
        for (int y = 0; y < 40; ++y) {
          for (int x = 0; x < 40; ++x) v.push_back(s.size->at(x, y));
        }
        return v;
      }();
      s.model->advance_mcs(s.state, stall2);
      int scaled_nodes = 0;
      for (int j = 1; j < 40; ++j) {
        for (int i = 1; i < 40; ++i) {
          const auto n = static_cast<std::size_t>(s.node(i, j));
          const Vec2 fs = stall2[n];
          if (fs.x == 0.0 && fs.y == 0.0) continue;
          double fraction = 1.0;
          if (scale_carried) {
            int mature = 0;
            for (int y = j - 1; y <= j; ++y) {
              for (int x = i - 1; x <= i; ++x) {
                mature += sizes_before[static_cast<std::size_t>(x + 40 * y)] > p.nascent_size;
              }
            }
            fraction = 0.25 * mature;
            scaled_nodes += mature < 4;
          }
          const Vec2 f0 = fraction * first[n];
          const double decay = std::exp(-t / t_k(fs, static_cast<int>(n)));
          const Vec2 expected = fs + decay * (f0 - fs);
          EXPECT_NEAR(s.model->force()[n].x, expected.x, 1e-12 * std::abs(fs.x) + 1e-15);
          EXPECT_NEAR(s.model->force()[n].y, expected.y, 1e-12 * std::abs(fs.y) + 1e-15);
          EXPECT_DOUBLE_EQ(s.model->carried_force()[n].x, f0.x);
          EXPECT_DOUBLE_EQ(s.model->stall_force()[n].y, fs.y);
        }
      }
      if (scale_carried) {
        EXPECT_GT(scaled_nodes, 0);
      }
    }
  }
}

// Option (b), the original's `&` for `|`: nodes whose stall force has one component exactly 0
// (here: the x component zeroed on node column 20, as on a symmetry axis) get no force at
// all; without it they build up normally.
TEST(FocalAdhesion, BothComponentsBugZeroesAxisNodes) {
  for (bool bug : {false, true}) {
    FaWorld s(40, 40);
    const CellId cell = s.add_disc(20, 20, 100);
    FocalAdhesionParams p = plain_params();
    p.require_both_stall_components = bug;
    s.make_model(p);
    RandomStream random(3, 7, 0);
    s.model->initialise(s.state, random);
    std::vector<Vec2> stall = s.fma_stall_force(cell);
    for (int j = 0; j <= 40; ++j) stall[static_cast<std::size_t>(s.node(20, j))].x = 0.0;
    s.model->advance_mcs(s.state, stall);
    int axis_nodes = 0;
    for (std::size_t n = 0; n < s.nodes(); ++n) {
      const Vec2 fs = stall[n];
      if (fs.x == 0.0 && fs.y == 0.0) continue;
      const Vec2 f = s.model->force()[n];
      if (fs.x == 0.0 || fs.y == 0.0) {
        ++axis_nodes;
        if (bug) {
          EXPECT_EQ(f, Vec2{});
        } else {
          EXPECT_GT(std::hypot(f.x, f.y), 0.1 * std::hypot(fs.x, fs.y));
        }
      } else {
        EXPECT_GT(std::hypot(f.x, f.y), 0.0);
      }
    }
    EXPECT_GT(axis_nodes, 10);
  }
}

// ---- integrators -------------------------------------------------------------------------

struct DiscRun {
  std::vector<double> totals;  // ΣN after every MCS
  std::vector<double> sizes;   // per site at the end
};

// The 317-site disc of the thesis set-up under its FMA stall forces, no CPM moves.
DiscRun run_disc(FaIntegrator integrator, double dt, int mcs_count, double youngs = 10e3) {
  FaWorld s(40, 40, youngs);
  const CellId cell = s.add_disc(20, 20, 100);
  FocalAdhesionParams p = plain_params();
  p.integrator = integrator;
  p.fa_time_step_s = dt;
  s.make_model(p);
  RandomStream random(3, 7, 0);
  s.model->initialise(s.state, random);
  const std::vector<Vec2> stall = s.fma_stall_force(cell);
  DiscRun run;
  for (int m = 0; m < mcs_count; ++m) {
    s.model->advance_mcs(s.state, stall);
    run.totals.push_back(s.model->bound_total(cell));
    EXPECT_NEAR(run.totals.back(), s.field_total(cell), 1e-9 * run.totals.back());
  }
  run.sizes = s.cell_sizes(cell);
  return run;
}

double max_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) d = std::max(d, std::abs(a[k] - b[k]));
  return d;
}

// At Δt_FA = 0.01 s explicit and backward Euler are both first-order accurate with opposite
// leading error terms (±½Δt²N'' per step), so their difference is discretisation error of
// order Δt and nothing else: it halves when Δt halves (Richardson ratio 2 ± 10 %), i.e. it
// extrapolates to 0 as Δt → 0 and each scheme's own error is about half of it. The bound
// that matters physically: at 0.01 s the two agree to within 0.01 units (one integrin) on
// every site, and ΣN to 1e-5 relative (measured: 2e-5 units per site).
TEST(FocalAdhesion, ExplicitAndImplicitAgreeAtSmallStep) {
  const int mcs = 3;
  const DiscRun explicit_1 = run_disc(FaIntegrator::kExplicitEuler, 0.01, mcs);
  const DiscRun implicit_1 = run_disc(FaIntegrator::kExponential, 0.01, mcs);
  const DiscRun explicit_2 = run_disc(FaIntegrator::kExplicitEuler, 0.02, mcs);
  const DiscRun implicit_2 = run_disc(FaIntegrator::kExponential, 0.02, mcs);
  const double d1 = max_difference(explicit_1.sizes, implicit_1.sizes);
  const double d2 = max_difference(explicit_2.sizes, implicit_2.sizes);
  EXPECT_LT(d1, 0.01);
  EXPECT_GT(d2 / d1, 1.8);
  EXPECT_LT(d2 / d1, 2.2);
  for (int m = 0; m < mcs; ++m) {
    EXPECT_NEAR(explicit_1.totals[m], implicit_1.totals[m], 1e-5 * explicit_1.totals[m]);
  }
  // The run is not trivial: mature adhesions formed, and the pool is the limit.
  EXPECT_GT(*std::max_element(explicit_1.sizes.begin(), explicit_1.sizes.end()),
            2.0 * original_fa_params().nascent_size);
}

// At Δt_FA = 1 s (10 sub-steps per MCS) backward Euler stays within 1 % of the converged
// solution (explicit Euler at 0.001 s). Explicit Euler at 1 s is unstable (Δt·k_off(0) = 56,
// Δt·γ·Σ(1 − N/N_b) ≈ 3): its first sub-step drives every cluster far below zero, where the
// clip leaves it empty, so ΣN is off by 100 %.
TEST(FocalAdhesion, ImplicitStaysStableAtLargeStep) {
  const int mcs = 5;
  const DiscRun reference = run_disc(FaIntegrator::kExplicitEuler, 0.001, mcs);
  const DiscRun implicit = run_disc(FaIntegrator::kExponential, 1.0, mcs);
  const DiscRun explicit_run = run_disc(FaIntegrator::kExplicitEuler, 1.0, mcs);
  for (int m = 0; m < mcs; ++m) {
    EXPECT_NEAR(implicit.totals[m], reference.totals[m], 0.01 * reference.totals[m]) << m;
    EXPECT_GT(std::abs(explicit_run.totals[m] - reference.totals[m]), 0.5 * reference.totals[m])
        << m;
  }
  for (double n : implicit.sizes) {
    EXPECT_GE(n, 0.0);
    EXPECT_LE(n, original_fa_params().max_size);
  }
}

// The original counts integrins in units of 100 and divides φ by 100: the dynamics are the
// same as unscaled (integrin_unit 1, every size ×100) up to rounding.
TEST(FocalAdhesion, IntegrinUnitScalesOut) {
  auto final_sizes = [](const FocalAdhesionParams& p) {
    FaWorld s(40, 40);
    const CellId cell = s.add_disc(20, 20, 100);
    s.make_model(p);
    RandomStream random(3, 7, 0);
    s.model->initialise(s.state, random);
    const std::vector<Vec2> stall = s.fma_stall_force(cell);
    for (int m = 0; m < 3; ++m) s.model->advance_mcs(s.state, stall);
    return s.cell_sizes(cell);
  };
  const FocalAdhesionParams scaled = original_fa_params();
  FocalAdhesionParams unscaled = scaled;
  unscaled.integrin_unit = 1.0;
  unscaled.nascent_size *= 100.0;
  unscaled.max_size *= 100.0;
  unscaled.max_bound_per_cell *= 100.0;
  unscaled.empty_below *= 100.0;
  const std::vector<double> a = final_sizes(scaled), b = final_sizes(unscaled);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_NEAR(100.0 * a[k], b[k], 1e-8 * b[k] + 1e-9);
}

// ---- pool --------------------------------------------------------------------------------

// N_m below what the cell could bind: ΣN + N_a = N_m after every MCS and N_a ≥ 0, for both
// integrators, at small and large steps (the explicit growth limiter), with γ raised.
TEST(FocalAdhesion, PoolIsConservedAndNeverNegative) {
  for (FaIntegrator integrator : {FaIntegrator::kExplicitEuler, FaIntegrator::kExponential}) {
    for (double dt : {0.01, 0.5}) {
      FaWorld s(40, 40);
      const CellId cell = s.add_disc(20, 20, 100);
      FocalAdhesionParams p = plain_params();
      p.integrator = integrator;
      p.fa_time_step_s = dt;
      p.max_bound_per_cell = 12000.0;  // < 317·N₀
      p.growth_rate_per_s = 0.05;
      s.make_model(p);
      RandomStream random(5, 7, 0);
      s.model->initialise(s.state, random);
      EXPECT_NEAR(s.model->bound_total(cell), p.max_bound_per_cell, 1e-9);
      EXPECT_EQ(s.model->free_pool(cell), 0.0);
      const std::vector<Vec2> stall = s.fma_stall_force(cell);
      for (int m = 0; m < 5; ++m) {
        s.model->advance_mcs(s.state, stall);
        const double total = s.model->bound_total(cell), pool = s.model->free_pool(cell);
        EXPECT_GE(pool, 0.0);
        EXPECT_LE(total, p.max_bound_per_cell * (1.0 + 1e-12));
        EXPECT_NEAR(total + pool, p.max_bound_per_cell, 1e-9 * p.max_bound_per_cell);
        EXPECT_NEAR(total, s.field_total(cell), 1e-9 * p.max_bound_per_cell);
        RandomStream r(5, 7, static_cast<std::uint64_t>(m + 1));
        s.model->reseed(s.state, r);
        EXPECT_NEAR(s.model->bound_total(cell) + s.model->free_pool(cell), p.max_bound_per_cell,
                    1e-9 * p.max_bound_per_cell);
        EXPECT_GE(s.model->free_pool(cell), 0.0);
      }
    }
  }
}

// The explicit sub-step's baseline and AVX2 builds: the same bits (a run's outputs do not
// depend on the CPU). A disc of 317 sites (a tail of sites after the last full vector), 8
// MCS with re-seeding, so that clusters rupture, reach N_b and start again.
TEST(FocalAdhesion, Avx2KernelsAreBitIdenticalToBaseline) {
  if (!cpu_has_avx2()) GTEST_SKIP() << "this CPU or build has no AVX2 kernels";
  std::vector<double> sizes[2];
  std::vector<Vec2> forces[2];
  const KernelChoice kernels[2] = {KernelChoice::baseline, KernelChoice::avx2};
  for (int k = 0; k < 2; ++k) {
    force_focal_adhesion_kernels(kernels[k]);
    FaWorld s(40, 40, 50e3);
    const CellId cell = s.add_disc(20, 20, 100);
    s.make_model(original_fa_params());
    RandomStream random(9, 7, 0);
    s.model->initialise(s.state, random);
    const std::vector<Vec2> stall = s.fma_stall_force(cell);
    for (int m = 0; m < 8; ++m) {
      s.model->advance_mcs(s.state, stall);
      RandomStream r(9, 7, static_cast<std::uint64_t>(m + 1));
      s.model->reseed(s.state, r);
    }
    sizes[k] = s.cell_sizes(cell);
    forces[k].assign(s.model->force().begin(), s.model->force().end());
  }
  force_focal_adhesion_kernels(KernelChoice::automatic);
  ASSERT_EQ(sizes[0].size(), sizes[1].size());
  int mature = 0;
  for (std::size_t i = 0; i < sizes[0].size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint64_t>(sizes[0][i]), std::bit_cast<std::uint64_t>(sizes[1][i]))
        << "site " << i;
    mature += sizes[0][i] > original_fa_params().nascent_size;
  }
  EXPECT_GT(mature, 0);  // the clusters did grow: the comparison is not of untouched values
  for (std::size_t i = 0; i < forces[0].size(); ++i) {
    ASSERT_EQ(forces[0][i].x, forces[1][i].x);
    ASSERT_EQ(forces[0][i].y, forces[1][i].y);
  }
}

// ---- CPM bookkeeping ---------------------------------------------------------------------

TEST(FocalAdhesion, CopyBookkeeping) {
  FaWorld s(12, 12);
  const CellId a = s.add_disc(4, 5, 4);
  const CellId b = s.add_disc(8, 5, 1);
  FocalAdhesionParams p = plain_params();
  p.max_bound_per_cell = 13.0 * p.nascent_size + 20.0;  // cell a: 13 sites, 20 left
  s.make_model(p);
  RandomStream random(1, 7, 0);
  s.model->initialise(s.state, random);
  ASSERT_EQ(s.state.cells().area(a), 13);
  EXPECT_DOUBLE_EQ(s.model->free_pool(a), 20.0);
  const Lattice& lattice = s.state.lattice();

  // Cell–cell: b takes a site of a: a loses N(x′), b pays N₀ from its own pool.
  const SiteIndex contact = lattice.index(6, 5);
  ASSERT_EQ(s.state.cell_at(contact), a);
  const double na = (*s.size)[contact];
  const double a_total = s.model->bound_total(a), b_total = s.model->bound_total(b);
  s.model->on_copy_accepted({lattice.index(7, 5), contact, b, a, 1, 0});
  s.state.copy_site(contact, b);
  EXPECT_DOUBLE_EQ(s.model->bound_total(a), a_total - na);
  EXPECT_DOUBLE_EQ(s.model->bound_total(b), b_total + p.nascent_size);
  EXPECT_DOUBLE_EQ((*s.size)[contact], p.nascent_size);

  // Retraction of a mature site of a: N(x′) = 0, ΣN falls, the pool grows.
  const SiteIndex edge = lattice.index(5, 6);
  ASSERT_EQ(s.state.cell_at(edge), a);
  (*s.size)[edge] = 120.0;
  s.model->reseed(s.state, random);  // recounts ΣN from the field (nothing to re-seed)
  const double total_before = s.model->bound_total(a);
  s.model->on_copy_accepted({lattice.index(6, 6), edge, kMediumCell, a, 1, 0});
  s.state.copy_site(edge, kMediumCell);
  EXPECT_EQ((*s.size)[edge], 0.0);
  EXPECT_DOUBLE_EQ(s.model->bound_total(a), total_before - 120.0);
  EXPECT_DOUBLE_EQ(s.model->free_pool(a), p.max_bound_per_cell - (total_before - 120.0));

  // Extensions of a into medium: N(x′) = min(N₀, N_a): N₀ while the pool lasts, then the
  // rest, then nothing.
  // {target x, y, source x, y}: each source belongs to a when its copy is made.
  const int copies[][4] = {{4, 2, 4, 3}, {4, 1, 4, 2}, {3, 3, 3, 4}, {5, 3, 5, 4},
                           {3, 2, 3, 3}, {5, 2, 5, 3}, {2, 4, 2, 5}, {2, 3, 2, 4}};
  int partial = 0, empty = 0;
  for (const auto& c : copies) {
    const SiteIndex site = lattice.index(c[0], c[1]);
    ASSERT_EQ(s.state.cell_at(site), kMediumCell);
    ASSERT_EQ(s.state.cell_at(lattice.index(c[2], c[3])), a);
    const double pool_before = s.model->free_pool(a);
    const double expected = std::min(p.nascent_size, pool_before);
    s.model->on_copy_accepted(
        {lattice.index(c[2], c[3]), site, a, kMediumCell, c[2] - c[0], c[3] - c[1]});
    s.state.copy_site(site, a);
    EXPECT_DOUBLE_EQ((*s.size)[site], expected);
    EXPECT_DOUBLE_EQ(s.model->free_pool(a), pool_before - expected);
    partial += expected > 0.0 && expected < p.nascent_size;
    empty += expected == 0.0;
  }
  EXPECT_EQ(partial, 1);
  EXPECT_GT(empty, 0);
  EXPECT_NEAR(s.model->bound_total(a), s.field_total(a), 1e-9);
  EXPECT_NEAR(s.model->bound_total(b), s.field_total(b), 1e-9);
}

// ---- re-seeding --------------------------------------------------------------------------

// Thesis rule: after growth no cell site keeps 0 < N < N₀; re-seeding gives every empty cell
// site N₀ while the pool lasts (then the pool is exactly empty).
TEST(FocalAdhesion, ThesisReseeding) {
  FaWorld s(40, 40);
  const CellId cell = s.add_disc(20, 20, 100);
  FocalAdhesionParams p = plain_params();
  p.reseed = ReseedRule::kThesis;
  s.make_model(p);
  RandomStream random(9, 7, 0);
  s.model->initialise(s.state, random);
  s.model->advance_mcs(s.state, s.fma_stall_force(cell));
  int empty = 0;
  for (double n : s.cell_sizes(cell)) {
    EXPECT_TRUE(n == 0.0 || n >= p.nascent_size) << n;
    empty += n == 0.0;
  }
  EXPECT_GT(empty, 0);
  s.model->reseed(s.state, random);
  for (double n : s.cell_sizes(cell)) EXPECT_GE(n, p.nascent_size);
  EXPECT_NEAR(s.model->bound_total(cell), s.field_total(cell), 1e-9);

  // Pool short: only part of the empty sites are served, and the pool ends at 0.
  s.model->advance_mcs(s.state, s.fma_stall_force(cell));
  const std::vector<double> sizes = s.cell_sizes(cell);
  const double total = std::accumulate(sizes.begin(), sizes.end(), 0.0);
  const auto zeros = std::count(sizes.begin(), sizes.end(), 0.0);
  ASSERT_GT(zeros, 3);
  FocalAdhesionParams tight = p;
  tight.max_bound_per_cell = total + 2.5 * p.nascent_size;
  FocalAdhesionModel model(tight, s.state.lattice(), *s.size, s.diagonal);
  model.reseed(s.state, random);
  const std::vector<double> after = s.cell_sizes(cell);
  EXPECT_EQ(std::count(after.begin(), after.end(), p.nascent_size) -
                std::count(sizes.begin(), sizes.end(), p.nascent_size),
            2);
  EXPECT_EQ(std::count(after.begin(), after.end(), 0.5 * p.nascent_size), 1);
  EXPECT_DOUBLE_EQ(model.free_pool(cell), 0.0);
}

// Original rule: m = #(N < 1) sites drawn among those with N < N₀ are raised to N₀; nothing is
// zeroed; the draw is reproducible from the stream and differs between streams.
TEST(FocalAdhesion, OriginalReseeding) {
  auto draw = [](std::uint64_t seed, std::vector<double>* before_out) {
    FaWorld s(20, 20);
    const CellId cell = s.add_disc(10, 10, 16);  // 49 sites
    FocalAdhesionParams p = plain_params();
    p.reseed = ReseedRule::kOriginal;
    s.make_model(p);
    RandomStream init(1, 7, 0);
    s.model->initialise(s.state, init);
    // 10 sites at 0, 5 at 0.5 (m = 15), 20 at 30 (< N₀), the rest at 100.
    int k = 0;
    for (int y = 0; y < 20; ++y) {
      for (int x = 0; x < 20; ++x) {
        if (s.state.lattice().at(x, y) != cell) continue;
        s.size->at(x, y) = k < 10 ? 0.0 : k < 15 ? 0.5 : k < 35 ? 30.0 : 100.0;
        ++k;
      }
    }
    EXPECT_EQ(k, 49);
    *before_out = s.cell_sizes(cell);
    RandomStream random(seed, 7, 0);
    s.model->reseed(s.state, random);
    EXPECT_NEAR(s.model->bound_total(cell), s.field_total(cell), 1e-9);
    return s.cell_sizes(cell);
  };
  std::vector<double> before;
  const std::vector<double> after = draw(42, &before);
  std::set<int> raised;
  for (std::size_t k = 0; k < after.size(); ++k) {
    if (after[k] != before[k]) {
      EXPECT_LT(before[k], 50.0);
      EXPECT_EQ(after[k], 50.0);
      raised.insert(static_cast<int>(k));
    }
  }
  EXPECT_EQ(raised.size(), 15u);
  EXPECT_EQ(std::count(after.begin(), after.end(), 100.0), 14);  // untouched, never zeroed
  std::vector<double> again_before;
  EXPECT_EQ(draw(42, &again_before), after);
  EXPECT_NE(draw(43, &again_before), after);
}

// ---- summaries, parameters ---------------------------------------------------------------

TEST(FocalAdhesion, SummaryHistogramAndTotals) {
  FaWorld s(40, 40);
  const CellId cell = s.add_disc(20, 20, 100);
  s.make_model(original_fa_params());
  RandomStream random(2, 7, 0);
  s.model->initialise(s.state, random);
  s.model->advance_mcs(s.state, s.fma_stall_force(cell));
  const auto summary = s.model->summarise(s.state, 13);
  ASSERT_EQ(summary.size(), 2u);
  const CellAdhesionSummary& c = summary[cell];
  EXPECT_EQ(c.sites, 317);
  EXPECT_EQ(std::accumulate(c.histogram.begin(), c.histogram.end(), std::int64_t{0}), 317);
  EXPECT_NEAR(c.total, s.model->bound_total(cell), 1e-9 * c.total);
  EXPECT_NEAR(c.pool, s.model->free_pool(cell), 1e-9 * c.total);
  EXPECT_GT(c.mature_sites, 0);
  EXPECT_EQ(summary[0].sites, 0);
}

TEST(FocalAdhesion, ParametersAreValidated) {
  EXPECT_NO_THROW(validate(original_fa_params()));
  EXPECT_NO_THROW(validate(thesis_fa_params()));
  EXPECT_EQ(original_fa_params().substeps(), 1000);
  FocalAdhesionParams p;
  p.fa_time_step_s = 0.03;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = FocalAdhesionParams{};
  p.max_size = 10.0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  // φ/N is the same in either integrin unit: original (100) and unscaled (1) give equal rates.
  const FocalAdhesionParams original = original_fa_params();
  FocalAdhesionParams unscaled = original;
  unscaled.integrin_unit = 1.0;
  EXPECT_DOUBLE_EQ(original.tension_factor() * 100.0, unscaled.tension_factor());
  FaWorld s(12, 12);
  EXPECT_THROW(FocalAdhesionModel(original, s.state.lattice(), *s.size,
                                  std::vector<double>(s.diagonal.size() - 2)),
               std::invalid_argument);
}

}  // namespace
}  // namespace cellmatrix
