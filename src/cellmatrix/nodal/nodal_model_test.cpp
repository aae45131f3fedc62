#include "cellmatrix/nodal/nodal_model.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cellmatrix::nodal {
namespace {

// Fig. 5.3 parameters (c = 90e-6, ε_e = 100e-6 per s): α < 0, so the linearised model has the
// steady state of eq. 5.21 (with table 5.1's c the linearised model grows without bound).
NodalParameters fig_5_3_params(double dx_um) {
  NodalParameters p;
  p.c_per_s = 90e-6;
  p.eps_e_per_s = 100e-6;
  p.furin_mol_per_l = 1e-6;
  p.dx_um = dx_um;
  // Backward Euler is L-stable, so huge steps march straight to the discrete steady state;
  // 200 steps of 1e5 s damp the slowest mode (rate ~1e-5/s) by ~2^-200.
  p.dt_s = 1e5;
  p.t_end_s = 200 * p.dt_s;
  return p;
}

double max_relative_error_s_e(const NodalParameters& p, const NodalState& s) {
  double err = 0.0;
  const double peak = linear_steady_s_e(p, 0.0);
  for (std::size_t j = 0; j < s.s_e.size(); ++j) {
    const double x = static_cast<double>(j) * p.dx_um;
    err = std::max(err, std::abs(s.s_e[j] - linear_steady_s_e(p, x)) / peak);
  }
  return err;
}

NodalParameters calibrated(double furin) {
  NodalParameters p;
  p.influx_mol_per_m2_s = kCalibratedInfluxMolPerM2S;
  p.furin_mol_per_l = furin;
  return p;
}

TEST(NodalAnalytic, SteadyStateSatisfiesBoundaryConditionsAndEq539) {
  // Checks the sign of C1 (eq. 5.23 as printed has the opposite sign): D·S_e'(0) = −P,
  // S_e'(L) = 0, and ∫S_e = −P/α (eq. 5.39).
  const NodalParameters p = fig_5_3_params(1.0);
  ASSERT_LT(linear_alpha(p), 0.0);
  const double h = 1e-3;
  const double d0 = (linear_steady_s_e(p, h) - linear_steady_s_e(p, 0.0)) / h;
  const double d_l =
      (linear_steady_s_e(p, p.length_um) - linear_steady_s_e(p, p.length_um - h)) / h;
  const double flux = p.influx() / p.diffusion_um2_per_s;
  EXPECT_NEAR(d0, -flux, 1e-5 * flux);
  EXPECT_NEAR(d_l, 0.0, 1e-5 * flux);
  // Composite Simpson with 2000 panels: error ~ (λh)^4, negligible.
  const int n = 2000;
  const double step = p.length_um / n;
  double integral = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    integral += w * linear_steady_s_e(p, i * step);
  }
  integral *= step / 3.0;
  EXPECT_NEAR(integral, linear_total_s_e(p), 1e-10 * linear_total_s_e(p));
  EXPECT_GT(linear_steady_s_e(p, 0.0), linear_steady_s_e(p, p.length_um));
}

TEST(NodalAnalytic, AlphaSaturatesInFurin) {
  // Text after eq. 5.39: α increases with F towards s·c/(ε_i^m + s) − ε_e.
  NodalParameters p = fig_5_3_params(1.0);
  double previous = -1e300;
  for (double f : {0.0, 1e-7, 1e-6, 5e-6, 1e-3}) {
    p.furin_mol_per_l = f;
    EXPECT_GT(linear_alpha(p), previous);
    previous = linear_alpha(p);
  }
  const double limit = p.s_per_s * p.c_per_s / (p.eps_i_m_per_s + p.s_per_s) - p.eps_e_per_s;
  EXPECT_NEAR(previous, limit, 1e-3 * std::abs(limit));  // kF/(ε_i + kF) = 0.99925 at F = 1e-3
}

TEST(NodalSolver, LinearisedLongTimeSolutionMatchesEq521WithSecondOrderConvergence) {
  // Central differences with mirrored ghost nodes are O(Δx²): the error is ~(λΔx)²/12 relative
  // with λ = sqrt(|α|/D) ≈ 4.8e-3/µm, i.e. ~2e-6 at Δx = 1 µm.
  std::vector<double> errors;
  for (double dx : {4.0, 2.0, 1.0}) {
    const NodalParameters p = fig_5_3_params(dx);
    const NodalRun run = simulate(p, Production::kLinearised);
    const NodalState& s = run.profiles.back();
    errors.push_back(max_relative_error_s_e(p, s));
    // Eq. 5.19-5.20 hold node by node in the discrete steady state.
    for (std::size_t j = 0; j < s.s_e.size(); j += 50) {
      const double x = static_cast<double>(j) * dx;
      const double si = linear_steady_s_i(p, x);
      EXPECT_NEAR(s.s_i[j], si, 5e-5 * linear_steady_s_i(p, 0.0));
      EXPECT_NEAR(s.s_i_m[j], linear_steady_s_i_m(p, x), 5e-5 * linear_steady_s_i_m(p, 0.0));
    }
  }
  EXPECT_LT(errors.back(), 1e-5);
  EXPECT_GT(errors[0] / errors[1], 3.5);
  EXPECT_GT(errors[1] / errors[2], 3.5);
}

TEST(NodalSolver, LinearisedSpatialTotalMatchesEq539) {
  // The trapezoid total of the discrete steady state obeys eq. 5.36-5.38 exactly (the
  // discrete Laplacian telescopes), so N_e = −P/α holds to round-off, not just to O(Δx²).
  const NodalParameters p = fig_5_3_params(1.0);
  NodalModel model(p, Production::kLinearised);
  for (int i = 0; i < 200; ++i) model.step();
  const double expected = linear_total_s_e(p);
  EXPECT_NEAR(model.total(model.state().s_e), expected, 1e-10 * expected);
}

TEST(NodalSolver, TableInfluxSignalsEvenWithoutFurin) {
  // Documents the unit inconsistency of table 5.1's P (see kCalibratedInfluxMolPerM2S).
  NodalParameters p;
  p.furin_mol_per_l = 0.0;
  const NodalRun run = simulate(p, Production::kMichaelisMenten);
  EXPECT_GT(run.profiles.back().s_e[0], 1e3 * p.threshold_mol_per_l);
}

TEST(NodalSolver, NoSignalWithoutFurin) {
  const NodalParameters p = calibrated(0.0);
  const NodalRun run = simulate(p, Production::kMichaelisMenten);
  for (double x : run.x_signal_um) EXPECT_EQ(x, kNoSignal);
  for (double t : run.t_signal_s) EXPECT_TRUE(std::isinf(t));
  EXPECT_LT(run.profiles.back().s_e[0], p.threshold_mol_per_l);
}

TEST(NodalSolver, SignalRangeGrowsWithFurinAndSaturates) {
  const std::vector<double> furin = {1e-7, 1e-6, 5e-6};
  std::vector<double> x_final, t_reach_500;
  for (double f : furin) {
    const NodalRun run = simulate(calibrated(f), Production::kMichaelisMenten);
    for (std::size_t i = 1; i < run.x_signal_um.size(); ++i) {
      ASSERT_GE(run.x_signal_um[i], run.x_signal_um[i - 1]) << "F = " << f << ", step " << i;
    }
    // Index 720 is t = 180 min (Δt = 15 s), the time of fig. 5.2E.
    x_final.push_back(run.x_signal_um[720]);
    t_reach_500.push_back(run.t_signal_s[500]);
  }
  EXPECT_LT(x_final[0], x_final[1]);
  EXPECT_LT(x_final[1], x_final[2]);
  // §5.5.2 calibration with F = 1e-6: signal within 0..700 µm after 180 min.
  EXPECT_GT(x_final[1], 0.0);
  EXPECT_LT(x_final[1], 700.0);
  // Saturation: the arrival time at 500 µm gains less per decade of F at high F.
  ASSERT_TRUE(std::isfinite(t_reach_500[0]));
  const double gain_low = (t_reach_500[0] - t_reach_500[1]) / std::log10(furin[1] / furin[0]);
  const double gain_high = (t_reach_500[1] - t_reach_500[2]) / std::log10(furin[2] / furin[1]);
  EXPECT_GT(gain_high, 0.0);
  EXPECT_LT(gain_high, 0.5 * gain_low);
}

TEST(NodalSolver, BackwardEulerMassBalance) {
  // Summing the backward-Euler rows with trapezoid weights gives, per species and step,
  //   ΔN_e = Δt(P − ε_e N_e' + s N_m'),  ΔN_i = Δt(∫p(S_e') − (ε_i + kF) N_i'),
  //   ΔN_m = Δt(kF N_i' − (ε_i^m + s) N_m'),
  // hence for the total: ΔN = Δt(P + ∫p − ε_e N_e' − ε_i N_i' − ε_i^m N_m').
  NodalParameters p;  // table values, nonlinear production
  p.furin_mol_per_l = 1e-6;
  NodalModel model(p, Production::kMichaelisMenten);
  const double dt = p.dt_s;
  const double kf = p.maturation_rate();
  for (int i = 0; i < 400; ++i) {
    const NodalState old = model.state();
    model.step();
    const NodalState& s = model.state();
    std::vector<double> prod(s.s_e.size());
    std::transform(s.s_e.begin(), s.s_e.end(), prod.begin(),
                   [&](double e) { return model.production(e); });
    const double ne = model.total(s.s_e), ni = model.total(s.s_i), nm = model.total(s.s_i_m);
    const double d_ne = ne - model.total(old.s_e);
    const double d_ni = ni - model.total(old.s_i);
    const double d_nm = nm - model.total(old.s_i_m);
    const double pr = model.total(prod);
    const double scale = ne + dt * p.influx();
    EXPECT_NEAR(d_ne, dt * (p.influx() - p.eps_e_per_s * ne + p.s_per_s * nm), 1e-12 * scale);
    EXPECT_NEAR(d_ni, dt * (pr - (p.eps_i_per_s + kf) * ni), 1e-12 * (ni + dt * pr + 1e-300));
    EXPECT_NEAR(d_nm, dt * (kf * ni - (p.eps_i_m_per_s + p.s_per_s) * nm),
                1e-12 * (nm + dt * kf * ni + 1e-300));
    EXPECT_NEAR(
        d_ne + d_ni + d_nm,
        dt * (p.influx() + pr - p.eps_e_per_s * ne - p.eps_i_per_s * ni - p.eps_i_m_per_s * nm),
        1e-12 * scale);
  }
}

TEST(NodalSolver, NewtonConverges) {
  for (double f : {1e-7, 1e-6, 5e-6}) {
    for (const NodalParameters& p : {calibrated(f), [f] {
                                       NodalParameters q;
                                       q.furin_mol_per_l = f;
                                       return q;
                                     }()}) {
      const NodalRun run = simulate(p, Production::kMichaelisMenten);
      EXPECT_LT(run.max_relative_residual, 1e-12) << "F = " << f;
      EXPECT_LE(run.max_newton_iterations, 6) << "F = " << f;
    }
  }
}

TEST(NodalSolver, XSignalIsLargestNodeAboveThreshold) {
  const std::vector<double> s_e = {5.0, 3.0, 4.0, 1.0, 0.5};
  EXPECT_EQ(x_signal(s_e, 2.0, 2.0), 4.0);
  EXPECT_EQ(x_signal(s_e, 2.0, 10.0), kNoSignal);
}

}  // namespace
}  // namespace cellmatrix::nodal
