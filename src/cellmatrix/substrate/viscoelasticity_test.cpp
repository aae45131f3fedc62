// The viscoelastic substrate (viscoelasticity.hpp): creep of a free plate under a constant
// stretch against the analytic Kelvin–Voigt and Zener curves, the Zener stress relaxation at
// a held strain, the total stress balancing the load, and the elastic limit.
#include "cellmatrix/substrate/viscoelasticity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/solver_registry.hpp"
#include "cellmatrix/substrate/substrate.hpp"
#include "cellmatrix/substrate/testing.hpp"

namespace cellmatrix {
namespace {

constexpr double kModulus = 10000.0;  // Pa
constexpr double kNu = 0.45;
constexpr double kSigma = 100.0;  // Pa, uniaxial along y

// A 12 × 10 free plate under a uniaxial stress σ along y (uniform strain σ/E once relaxed).
struct Plate : StretchedPlate {
  explicit Plate(const ViscoelasticParams& params) : StretchedPlate(12, 10, kModulus, kNu, kSigma) {
    substrate->set_viscoelasticity(params);
    fields.read<SymTensor2>("stress");  // a reader: the stresses are computed
  }
  // One MCS; returns ε_yy / (σ/E) at the centre (1 = the relaxed elastic strain).
  double step() {
    solve();
    return fields.get<SymTensor2>("strain_tensor").at(6, 5).yy / (kSigma / kModulus);
  }
  double stress_yy() const { return fields.get<SymTensor2>("stress").at(6, 5).yy; }
};

// Kelvin–Voigt creep: u(t) = u∞(1 − e^(−t/τ)). Implicit Euler gives (1 + Δt/τ)^(−n) for the
// exponential, whose error at Δt = τ/200 is below 0.3 % of u∞ up to t = 3τ (the bar: 3e-3);
// the recurrence itself is matched to 1e-9 (the direct solver's round-off).
TEST(Viscoelasticity, KelvinVoigtCreepFollowsTheAnalyticCurve) {
  const double tau = 200.0, dt = 1.0;
  Plate plate({Rheology::kKelvinVoigt, tau, 1.0, dt});
  for (int n = 1; n <= 600; ++n) {
    const double strain = plate.step();
    const double discrete = 1.0 - std::pow(1.0 + dt / tau, -n);
    const double analytic = 1.0 - std::exp(-n * dt / tau);
    ASSERT_NEAR(strain, discrete, 1e-9) << n;
    ASSERT_NEAR(strain, analytic, 3e-3) << n;
    // The total stress (spring + dashpot) balances the constant load at every step.
    ASSERT_NEAR(plate.stress_yy(), kSigma, 1e-6 * kSigma) << n;
  }
}

// Zener creep: instantaneous strain u∞/(1 + κ), then u(t) = u∞(1 − κ/(1 + κ) e^(−t/τ_c)),
// τ_c = (1 + κ)τ. The same time-step bound as above (Δt = τ/200): 3e-3 of u∞.
TEST(Viscoelasticity, ZenerCreepFollowsTheAnalyticCurve) {
  const double tau = 200.0, kappa = 3.0, dt = 1.0;
  Plate plate({Rheology::kZener, tau, kappa, dt});
  const double tau_creep = (1.0 + kappa) * tau;
  for (int n = 1; n <= 2400; ++n) {  // to t = 3 τ_c
    const double strain = plate.step();
    const double analytic = 1.0 - kappa / (1.0 + kappa) * std::exp(-n * dt / tau_creep);
    ASSERT_NEAR(strain, analytic, 3e-3) << n;
    ASSERT_NEAR(plate.stress_yy(), kSigma, 1e-6 * kSigma) << n;
  }
}

// Stress relaxation of the Zener law at a held uniform strain ε₀ (displacement control, set
// on the memory directly): σ(t) = E(1 + κ e^(−t/τ))ε₀ per element; implicit Euler gives
// β^n = (τ/(τ + Δt))^n for the exponential (matched to 1e-12), within 3e-3 of it at τ/200.
TEST(Viscoelasticity, ZenerStressRelaxesAtAHeldStrain) {
  const double tau = 200.0, kappa = 2.0, dt = 1.0, strain = 1e-3;
  ElasticProblem problem;
  problem.mesh = {4, 3, 2.5e-6};
  problem.poisson_ratio = 0.0;  // σ_yy = E ε_yy for a uniaxial strain
  problem.youngs_modulus = ElementModuli(4, 3, kModulus);
  problem.fixed = pinned_rigid_modes(problem.mesh);
  ViscoelasticMemory memory({Rheology::kZener, tau, kappa, dt}, problem);
  std::vector<double> u(static_cast<std::size_t>(problem.mesh.dof_count()), 0.0);
  for (int j = 0; j <= problem.mesh.ny; ++j) {
    for (int i = 0; i <= problem.mesh.nx; ++i) {
      u[2 * problem.mesh.node(i, j) + 1] = strain * j * problem.mesh.spacing_m;
    }
  }
  const std::vector<SymTensor2> held(12, SymTensor2{0.0, strain, 0.0});
  for (int n = 1; n <= 600; ++n) {
    memory.advance(problem, u, held);
    const double total = kModulus * strain + memory.viscous_stress(5).yy;
    const double beta = tau / (tau + dt);
    ASSERT_NEAR(total / (kModulus * strain), 1.0 + kappa * std::pow(beta, n), 1e-12) << n;
    ASSERT_NEAR(total / (kModulus * strain), 1.0 + kappa * std::exp(-n * dt / tau), 3e-3) << n;
  }
}

// τ = 0: no memory (Substrate::set_viscoelasticity keeps none); every rheology gives the
// elastic strain of the load at once.
TEST(Viscoelasticity, ZeroRelaxationTimeIsTheElasticSubstrate) {
  for (const Rheology rheology : {Rheology::kKelvinVoigt, Rheology::kZener}) {
    Plate plate({rheology, 0.0, 1.0, 1.0});
    EXPECT_NEAR(plate.step(), 1.0, 1e-9);
    EXPECT_NEAR(plate.step(), 1.0, 1e-9);
  }
}

}  // namespace
}  // namespace cellmatrix
