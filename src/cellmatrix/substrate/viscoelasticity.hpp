// A substrate with memory (issue 17; thesis §2.4 and §7 contrast the elastic matrix of this
// thesis, undeformed again after every MCS, with the viscous matrices of Manoussaki and Namy):
// the displacement of one MCS carries over to the next through a linear viscoelastic law,
// integrated by implicit Euler with the time step Δt of one MCS. Every element has the same
// relaxation time τ and the same modulus ratio, so every stiffness is a multiple of the
// elastic K of E(x), and each MCS is one solve with K:
//
// * Kelvin–Voigt, σ = E ε + η ε̇, τ = η/E (retardation time):
//       (1 + τ/Δt) K uⁿ⁺¹ = f + (τ/Δt) K uⁿ.
//   Creep under a load f switched on at t = 0: u(t) = K⁻¹f (1 − e^(−t/τ)).
// * Zener (standard linear solid): a spring E∞ = E in parallel with a Maxwell arm (E₁ = κE,
//   relaxation time τ). The arm's nodal force p obeys ṗ + p/τ = κ K u̇, and K u + p = f:
//       (1 + βκ) K uⁿ⁺¹ = f − β pⁿ + βκ K uⁿ,   pⁿ⁺¹ = β (pⁿ + κ K (uⁿ⁺¹ − uⁿ)),
//   β = τ/(τ + Δt). Instantaneous modulus (1 + κ)E, relaxed modulus E. Stress relaxation at a
//   held strain ε₀: σ(t) = E(1 + κ e^(−t/τ)) ε₀. Creep under f: u(t) = K⁻¹f (1 − κ/(1 + κ)
//   e^(−t/τ_c)), τ_c = (1 + κ) τ.
// Both tend to the elastic substrate as τ/Δt → 0. The stress fields are the total stress:
// the spring's D(E)ε plus, per element, the dashpot's (τ/Δt) D(E)(εⁿ⁺¹ − εⁿ) (Kelvin–Voigt)
// or the Maxwell arm's qⁿ⁺¹ = β(qⁿ + κ D(E)(εⁿ⁺¹ − εⁿ)) (Zener), at the element centre.
//
//   [substrate]
//   rheology = "zener"            # elastic | kelvin_voigt | zener
//   relaxation_time = 600         # τ, s (Δt: simulation.seconds_per_mcs or adhesions.fa_time)
//   maxwell_modulus_ratio = 1     # κ = E₁/E∞ (zener)
#pragma once

#include <span>
#include <vector>

#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/substrate/elastic_problem.hpp"

namespace cellmatrix {

class CheckpointWriter;
class CheckpointReader;

enum class Rheology { kElastic, kKelvinVoigt, kZener };

struct ViscoelasticParams {
  Rheology rheology = Rheology::kElastic;
  double relaxation_time_s = 0.0;      // τ
  double maxwell_modulus_ratio = 1.0;  // κ (Zener)
  double time_step_s = 1.0;            // Δt, one MCS
};

class ViscoelasticMemory {
 public:
  // `params.rheology` is Kelvin–Voigt or Zener (an elastic substrate keeps no memory:
  // std::invalid_argument).
  ViscoelasticMemory(ViscoelasticParams params, const ElasticProblem& problem);

  // The load the next solve of K u = load′ must use, given the external load f.
  void effective_load(std::span<const double> load, std::span<double> out) const;
  // After the solve: the new displacement and its element strains (row-major elements) update
  // the history.
  void advance(const ElasticProblem& problem, std::span<const double> displacement,
               std::span<const SymTensor2> element_strain);
  // The viscous part of the stress of element k (Pa), added to the spring's D(E)ε.
  const SymTensor2& viscous_stress(std::size_t element) const { return viscous_stress_[element]; }
  const ViscoelasticParams& params() const { return params_; }

  void save_state(CheckpointWriter& out) const;
  void load_state(CheckpointReader& in);

 private:
  ViscoelasticParams params_;
  ElementMatrix unit_stiffness_;
  double beta_;                             // τ/(τ + Δt)
  std::vector<double> stiffness_times_u_;   // K uⁿ
  std::vector<double> maxwell_force_;       // pⁿ (Zener)
  std::vector<double> scratch_;             // K uⁿ⁺¹
  std::vector<SymTensor2> elastic_stress_;  // D(E) εⁿ per element
  std::vector<SymTensor2> viscous_stress_;  // per element, see the top
};

}  // namespace cellmatrix
