#pragma once
// 1D Nodal/FurinA (Spaw) reaction-diffusion model of thesis chapter 5 (eq. 5.1-5.8), its
// backward-Euler / central-difference solver (§5.5.1) and the analytic steady state of the
// linearised model (eq. 5.18-5.23, 5.39).
//
// Units used internally: x in µm, t in s, concentrations in mol/L, D in µm²/s. The influx P is
// given in the table's mol m⁻² s⁻¹ and converted once (1 mol m⁻² s⁻¹ = 1e3 mol/L · µm/s), so
// that D ∂S_e/∂x and P carry the same unit.

#include <cstddef>
#include <limits>
#include <vector>

namespace cellmatrix::nodal {

// Table 5.1 (with the model-spec §0 correction k = 1e4 s⁻¹·L/mol instead of the printed 1e-4).
struct NodalParameters {
  double length_um = 1000.0;              // L [µm]
  double dx_um = 1.0;                     // Δx [µm]
  double dt_s = 15.0;                     // Δt [s]
  double t_end_s = 360.0 * 60.0;          // t_end [s]
  double diffusion_um2_per_s = 3.2;       // D [µm²/s]
  double eps_e_per_s = 1e-4;              // ε_e, extracellular clearance [1/s]
  double eps_i_per_s = 75e-4;             // ε_i, intracellular clearance [1/s]
  double eps_i_m_per_s = 1e-4;            // ε_i^m, clearance of the mature form [1/s]
  double c_per_s = 200e-4;                // c, synthesis activation rate [1/s]
  double s_per_s = 1e-4;                  // s, secretion rate [1/s]
  double k_l_per_mol_s = 1e4;             // k [L/(mol·s)], maturation rate is k·F
  double furin_mol_per_l = 1e-6;          // F, FurinA level [mol/L], 0 to 5e-6
  double h_e_mol_per_l = 4.15e-10;        // h_e, half-maximum S_e [mol/L]
  double m_e_mol_per_l = 8.3e-10;         // m_e, receptor saturation level [mol/L]
  double influx_mol_per_m2_s = 1.66e-8;   // P [mol m⁻² s⁻¹]
  double threshold_mol_per_l = 4.15e-10;  // S_e^threshold [mol/L]

  // P in the solver's unit mol/L · µm/s.
  [[nodiscard]] double influx() const { return influx_mol_per_m2_s * 1e3; }
  // Maturation rate k·F [1/s].
  [[nodiscard]] double maturation_rate() const { return k_l_per_mol_s * furin_mol_per_l; }
  // Number of grid intervals L/Δx (nodes are 0..n_intervals).
  [[nodiscard]] std::size_t n_intervals() const;
};

// Which production term the S_i equation uses.
enum class Production {
  // c·m_e·(S_e/h_e)/(1 + S_e/h_e): the printed c·m_e·S_e/(1 + S_e/h_e) (eq. 5.1) with S_e
  // measured in units of h_e, which is the only reading in which the text's "maximum c·m_e"
  // and "half maximum at h_e" both hold and the term has the unit of ∂S_i/∂t.
  kMichaelisMenten,
  // c·S_e, the thesis's linearisation (eq. 5.9), on which eq. 5.18-5.39 rest.
  kLinearised,
};

struct NodalState {
  double t_s = 0.0;
  std::vector<double> s_i;    // S_i [mol/L], per node
  std::vector<double> s_i_m;  // S_i^m [mol/L], per node
  std::vector<double> s_e;    // S_e [mol/L], per node
};

struct StepInfo {
  int newton_iterations = 0;
  double relative_residual = 0.0;  // ‖F(S_e)‖∞ / ‖right-hand side‖∞ after the last iteration
};

// Time stepper. Per step (backward Euler, implicit in all three species) the local species are
// eliminated exactly node by node (they have no diffusion), which leaves one nonlinear
// tridiagonal system for S_e^{n+1}; it is solved by Newton's method on that reduced system (=
// Newton on the full block-tridiagonal system with block elimination), one Thomas solve per
// iteration.
class NodalModel {
 public:
  NodalModel(const NodalParameters& params, Production production);

  StepInfo step();  // advance by params.dt_s
  [[nodiscard]] const NodalState& state() const { return state_; }
  [[nodiscard]] const NodalParameters& params() const { return params_; }
  [[nodiscard]] double x_um(std::size_t node) const { return static_cast<double>(node) * dx_; }

  // Production term p(S_e) and dp/dS_e for the chosen Production.
  [[nodiscard]] double production(double s_e) const;
  [[nodiscard]] double production_derivative(double s_e) const;

  // Spatial integral with the trapezoid weights; these are the weights for which the discrete
  // scheme conserves mass exactly (the ghost-node boundary rows telescope to the influx P).
  [[nodiscard]] double total(const std::vector<double>& field) const;

 private:
  NodalParameters params_;
  Production production_;
  double dx_;
  NodalState state_;
  std::vector<double> sub_, diag_, sup_, rhs_, delta_, residual_, scratch_;
};

// P with the table's value and unit (1.66e-8 mol m⁻² s⁻¹) makes S_e(0) ≈ P/sqrt(D·ε_e) ≈ 1e-3
// mol/L, six orders above the threshold, so even F = 0 signals over the whole domain, against
// §5.5.2 ("the threshold could not be reached in the absence of FurinA"). Without FurinA the
// threshold stays unreached iff P < threshold·sqrt(D·ε_e) ≈ 7.4e-15 mol m⁻² s⁻¹. The table
// value times 1e-8 restores all §5.5.2 calibration targets with F = 1e-6 (no signal for F = 0;
// x_signal(180 min) ≈ 677 µm; x = 1000 µm reached at ≈ 224 min), so it is offered as the
// calibrated influx; the default stays the table's value.
inline constexpr double kCalibratedInfluxMolPerM2S = 1.66e-16;

inline constexpr double kNoSignal = -1.0;  // x_signal when no node exceeds the threshold

struct NodalRun {
  std::vector<double> record_times_s;  // times of the recorded profiles
  std::vector<NodalState> profiles;    // every record_every-th step, t = 0 included
  std::vector<double> times_s;         // every step, t = 0 included
  std::vector<double> x_signal_um;     // per entry of times_s, kNoSignal if none
  std::vector<double> t_signal_s;      // per node, +inf if never above threshold
  std::vector<double> total_s_e;       // N_e per entry of times_s
  int max_newton_iterations = 0;
  double max_relative_residual = 0.0;
};

// Runs from the zero initial state (eq. 5.6-5.8) to params.t_end_s.
// record_every = 0 records only the initial and final profiles.
NodalRun simulate(const NodalParameters& params, Production production,
                  std::size_t record_every = 0);

// x_signal(t): the largest x with S_e(x, t) above the threshold (kNoSignal if none). This is
// the thesis's min{x : S_e < threshold} (§5.5.1) whenever the profile is decreasing in x.
double x_signal(const std::vector<double>& s_e, double dx_um, double threshold);

// ---- Linearised model (eq. 5.9-5.11, decay −ε_e·S_e), analytic results -------------------
// α = s·c/(ε_i^m + s) · kF/(ε_i + kF) − ε_e (text after eq. 5.20).
double linear_alpha(const NodalParameters& p);

struct LinearSteadyState {
  double lambda_per_um;  // sqrt(|α|/D)
  double c1;             // eq. 5.23 [mol/L]
  double c2;             // eq. 5.22 [mol/L]
};
// Constants of eq. 5.21. Requires α < 0 (no steady state otherwise; throws).
LinearSteadyState linear_steady_state(const NodalParameters& p);
double linear_steady_s_e(const NodalParameters& p, double x_um);    // eq. 5.21
double linear_steady_s_i(const NodalParameters& p, double x_um);    // eq. 5.19
double linear_steady_s_i_m(const NodalParameters& p, double x_um);  // eq. 5.20
// N_e = ∫ S_e dx = −P/α (eq. 5.39) [mol/L · µm].
double linear_total_s_e(const NodalParameters& p);

}  // namespace cellmatrix::nodal
