#include "cellmatrix/nodal/nodal_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cellmatrix::nodal {

std::size_t NodalParameters::n_intervals() const {
  const double n = length_um / dx_um;
  const auto rounded = static_cast<std::size_t>(std::llround(n));
  if (rounded < 2 || std::abs(n - static_cast<double>(rounded)) > 1e-9 * n) {
    throw std::invalid_argument("nodal: L/dx must be an integer >= 2");
  }
  return rounded;
}

NodalModel::NodalModel(const NodalParameters& params, Production production)
    : params_(params), production_(production) {
  if (!(params.dt_s > 0.0) || !(params.diffusion_um2_per_s > 0.0)) {
    throw std::invalid_argument("nodal: dt and D must be positive");
  }
  const std::size_t n_nodes = params.n_intervals() + 1;
  dx_ = params.length_um / static_cast<double>(n_nodes - 1);
  state_.s_i.assign(n_nodes, 0.0);  // eq. 5.6-5.8: zero initial state
  state_.s_i_m.assign(n_nodes, 0.0);
  state_.s_e.assign(n_nodes, 0.0);
  for (auto* v : {&sub_, &diag_, &sup_, &rhs_, &delta_, &residual_, &scratch_}) {
    v->assign(n_nodes, 0.0);
  }
}

double NodalModel::production(double s_e) const {
  if (production_ == Production::kLinearised) return params_.c_per_s * s_e;  // eq. 5.9
  const double u = s_e / params_.h_e_mol_per_l;
  return params_.c_per_s * params_.m_e_mol_per_l * u / (1.0 + u);
}

double NodalModel::production_derivative(double s_e) const {
  if (production_ == Production::kLinearised) return params_.c_per_s;
  const double h = params_.h_e_mol_per_l;
  const double d = h + s_e;
  return params_.c_per_s * params_.m_e_mol_per_l * h / (d * d);
}

double NodalModel::total(const std::vector<double>& field) const {
  double sum = 0.5 * (field.front() + field.back());
  for (std::size_t j = 1; j + 1 < field.size(); ++j) sum += field[j];
  return sum * dx_;
}

StepInfo NodalModel::step() {
  const NodalParameters& p = params_;
  const double dt = p.dt_s;
  const double kf = p.maturation_rate();
  // Backward Euler of eq. 5.1-5.2 solved for the new local values (no diffusion, so exact):
  //   S_i'   = qa·(S_i + Δt·p(S_e')),          qa = 1/(1 + Δt(ε_i + kF))
  //   S_i^m' = qb·(S_i^m + Δt·kF·S_i'),        qb = 1/(1 + Δt(ε_i^m + s))
  // so the secretion term of eq. 5.3 becomes Δt·s·S_i^m' = R_j + G·p(S_e'_j).
  const double qa = 1.0 / (1.0 + dt * (p.eps_i_per_s + kf));
  const double qb = 1.0 / (1.0 + dt * (p.eps_i_m_per_s + p.s_per_s));
  const double gain = dt * p.s_per_s * qb * dt * kf * qa * dt;
  const double r = dt * p.diffusion_um2_per_s / (dx_ * dx_);
  const double decay_diag = 1.0 + dt * p.eps_e_per_s;
  const std::size_t n = state_.s_e.size();
  const std::size_t last = n - 1;

  // Constant part of the S_e equation: old S_e, the secreted old intracellular pool, and the
  // influx through the ghost node of the central difference at x = 0 (D·∂S_e/∂x = −P, eq. 5.5
  // gives S_e(−Δx) = S_e(Δx) + 2Δx·P/D, i.e. a source 2P/Δx in row 0).
  for (std::size_t j = 0; j < n; ++j) {
    rhs_[j] =
        state_.s_e[j] + dt * p.s_per_s * qb * (state_.s_i_m[j] + dt * kf * qa * state_.s_i[j]);
  }
  rhs_[0] += dt * 2.0 * p.influx() / dx_;
  double scale = 0.0;
  for (double v : rhs_) scale = std::max(scale, std::abs(v));
  if (scale == 0.0) scale = 1.0;  // nothing to solve for: the zero state is exact

  std::vector<double>& e = state_.s_e;  // Newton iterate, starts at S_e^n
  auto compute_residual = [&]() {
    double norm = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      double lap;  // Δx²·∇²S_e with the mirrored ghost nodes at both ends (eq. 5.4, 5.5)
      if (j == 0) {
        lap = 2.0 * (e[1] - e[0]);
      } else if (j == last) {
        lap = 2.0 * (e[last - 1] - e[last]);
      } else {
        lap = e[j - 1] - 2.0 * e[j] + e[j + 1];
      }
      residual_[j] = decay_diag * e[j] - r * lap - gain * production(e[j]) - rhs_[j];
      norm = std::max(norm, std::abs(residual_[j]));
    }
    return norm / scale;
  };

  StepInfo info;
  info.relative_residual = compute_residual();
  constexpr double kTolerance = 1e-14;
  constexpr int kMaxIterations = 50;
  while (info.relative_residual > kTolerance && info.newton_iterations < kMaxIterations) {
    // Jacobian of the reduced system: tridiagonal, the production enters the diagonal only.
    for (std::size_t j = 0; j < n; ++j) {
      diag_[j] = decay_diag + 2.0 * r - gain * production_derivative(e[j]);
      sub_[j] = (j == last) ? -2.0 * r : -r;
      sup_[j] = (j == 0) ? -2.0 * r : -r;
    }
    // Thomas algorithm for J·δ = −F; J is strictly diagonally dominant for the table values
    // (the production part G·p' is ~1e-5 of the diagonal), so no pivoting is needed.
    scratch_[0] = sup_[0] / diag_[0];
    delta_[0] = -residual_[0] / diag_[0];
    for (std::size_t j = 1; j < n; ++j) {
      const double denom = diag_[j] - sub_[j] * scratch_[j - 1];
      scratch_[j] = (j < last) ? sup_[j] / denom : 0.0;
      delta_[j] = (-residual_[j] - sub_[j] * delta_[j - 1]) / denom;
    }
    for (std::size_t j = last; j-- > 0;) delta_[j] -= scratch_[j] * delta_[j + 1];
    for (std::size_t j = 0; j < n; ++j) e[j] += delta_[j];
    ++info.newton_iterations;
    const double previous = info.relative_residual;
    info.relative_residual = compute_residual();
    // Once round-off dominates the residual stops falling; further iterations are useless.
    if (info.relative_residual >= 0.5 * previous) break;
  }

  for (std::size_t j = 0; j < n; ++j) {
    state_.s_i[j] = qa * (state_.s_i[j] + dt * production(e[j]));
    state_.s_i_m[j] = qb * (state_.s_i_m[j] + dt * kf * state_.s_i[j]);
  }
  state_.t_s += dt;
  return info;
}

double x_signal(const std::vector<double>& s_e, double dx_um, double threshold) {
  for (std::size_t j = s_e.size(); j-- > 0;) {
    if (s_e[j] > threshold) return static_cast<double>(j) * dx_um;
  }
  return kNoSignal;
}

NodalRun simulate(const NodalParameters& params, Production production, std::size_t record_every) {
  NodalModel model(params, production);
  const auto n_steps = static_cast<std::size_t>(std::llround(params.t_end_s / params.dt_s));
  const double dx = model.x_um(1);
  const double thr = params.threshold_mol_per_l;
  NodalRun run;
  run.t_signal_s.assign(model.state().s_e.size(), std::numeric_limits<double>::infinity());
  run.times_s.reserve(n_steps + 1);
  run.x_signal_um.reserve(n_steps + 1);
  run.total_s_e.reserve(n_steps + 1);
  auto observe = [&]() {
    const NodalState& s = model.state();
    run.times_s.push_back(s.t_s);
    run.x_signal_um.push_back(x_signal(s.s_e, dx, thr));
    run.total_s_e.push_back(model.total(s.s_e));
    for (std::size_t j = 0; j < s.s_e.size(); ++j) {
      if (s.s_e[j] > thr && std::isinf(run.t_signal_s[j])) run.t_signal_s[j] = s.t_s;
    }
  };
  auto record = [&]() {
    run.record_times_s.push_back(model.state().t_s);
    run.profiles.push_back(model.state());
  };
  observe();
  record();
  for (std::size_t i = 1; i <= n_steps; ++i) {
    const StepInfo info = model.step();
    run.max_newton_iterations = std::max(run.max_newton_iterations, info.newton_iterations);
    run.max_relative_residual = std::max(run.max_relative_residual, info.relative_residual);
    observe();
    if ((record_every > 0 && i % record_every == 0) || i == n_steps) {
      if (run.record_times_s.back() != model.state().t_s) record();
    }
  }
  return run;
}

double linear_alpha(const NodalParameters& p) {
  const double kf = p.maturation_rate();
  return p.s_per_s * p.c_per_s / (p.eps_i_m_per_s + p.s_per_s) * kf / (p.eps_i_per_s + kf) -
         p.eps_e_per_s;
}

LinearSteadyState linear_steady_state(const NodalParameters& p) {
  const double alpha = linear_alpha(p);
  if (!(alpha < 0.0)) {
    throw std::invalid_argument("nodal: the linearised model has no steady state for alpha >= 0");
  }
  const double lambda = std::sqrt(-alpha / p.diffusion_um2_per_s);
  const double flux = p.influx() / (p.diffusion_um2_per_s * lambda);  // P/(D·λ)
  const double ll = lambda * p.length_um;
  // From ∂S_e/∂x(L) = 0: C1·e^{−λL} = C2·e^{λL}, with C2 = C1 − P/(Dλ) (eq. 5.22). Eq. 5.23 as
  // printed has the opposite overall sign (and λ instead of λL in the exponents); the version
  // here satisfies both boundary conditions. Written with e^{−2λL} to avoid overflow.
  const double c1 = flux / (1.0 - std::exp(-2.0 * ll));
  const double c2 = c1 - flux;
  return {lambda, c1, c2};
}

double linear_steady_s_e(const NodalParameters& p, double x_um) {
  const LinearSteadyState ss = linear_steady_state(p);
  // C2·e^{λx} = C1·e^{−λ(2L−x)} keeps both terms bounded for large λL.
  return ss.c1 * (std::exp(-ss.lambda_per_um * x_um) +
                  std::exp(-ss.lambda_per_um * (2.0 * p.length_um - x_um)));
}

double linear_steady_s_i(const NodalParameters& p, double x_um) {
  return p.c_per_s / (p.eps_i_per_s + p.maturation_rate()) * linear_steady_s_e(p, x_um);
}

double linear_steady_s_i_m(const NodalParameters& p, double x_um) {
  return p.maturation_rate() / (p.eps_i_m_per_s + p.s_per_s) * linear_steady_s_i(p, x_um);
}

double linear_total_s_e(const NodalParameters& p) {
  return -p.influx() / linear_alpha(p);
}

}  // namespace cellmatrix::nodal
