// Traction from the CPM Hamiltonian by virtual work (thesis appendix A, eq. 7.1–7.12;
// model-spec §4).
//
// 1. Virtual work across a membrane (eq. 7.2, 7.3). For a pair of different neighbouring
//    sites x and x + δx, δx ∈ {N = (0,1), NE = (1,1), E = (1,0), SE = (1,−1)} (lattice units):
//
//      ΔĤ_δx(x) = ( ΔH[σ(x) copied into x + δx] − ΔH[σ(x + δx) copied into x] ) / 2
//
//    i.e. the energy change when the interface between the two sites moves by +δx (σ(x)
//    advances), as a central difference of the two possible copies. The force f on that
//    membrane point obeys f·δx = −ΔĤ_δx (eq. 7.2): it points against the energy gradient, so a
//    contractile Hamiltonian (e.g. λ·a with λ > 0, eq. 7.1) pulls the membrane inwards.
//    Reading of eq. 7.3: the printed ΔĤ = −(ΔH(σ(x) → σ(x+δx)) − ΔH(σ(x+δx) → σ(x)))/2 is this
//    expression when "σ(x) → σ(x+δx)" is read as "the spin of x is replaced by σ(x+δx)"; the
//    other reading would make f = +∇H, pushing against every energy penalty. Copies are
//    evaluated with ΔH only (no constraint veto, no yield energy); sites beyond the lattice
//    are no partners; equal spins give ΔĤ = 0 (no membrane).
//
// 2. Projections on the nodes (eq. 7.4–7.7), node n = (i, j) at the corner of sites
//    (i−1|i, j−1|j). The membrane of an N pair is the horizontal edge between the two sites,
//    centred at n ± (½, 0) for the two horizontal edges meeting at n; E pairs likewise with the
//    vertical edges at n ± (0, ½); the NE pair through n is sites (i−1, j−1) → (i, j), the SE
//    pair sites (i−1, j) → (i, j−1). Then
//
//      f_N(n)  = w·(−ΔĤ_N(n − (½,0)) − ΔĤ_N(n + (½,0)))      f_NE(n) = −ΔĤ_NE(n)/√2
//      f_E(n)  = w·(−ΔĤ_E(n − (0,½)) − ΔĤ_E(n + (0,½)))      f_SE(n) = −ΔĤ_SE(n)/√2
//
//    with w = ¼ as printed (½ per edge, averaged over the two edges: axis_weight = kThesis) or
//    w = ½ (the plain mean of the two edges, so a straight membrane's nodes carry its full
//    virtual work: axis_weight = kMean). Absent membranes contribute 0.
//
// 3. The nodal force (eq. 7.8–7.12): f(n) minimises Σ_d (f·u_d − f_d)², u_d = δx_d/|δx_d|.
//    The thesis minimises it with Levenberg–Marquardt over f = (V cos α, V sin α); the problem
//    is linear least squares in f with normal matrix Σ_d u_d u_dᵀ = 2·I for these four
//    directions, so the unique minimiser (which LM converges to) is
//
//      f = ½·Σ_d f_d·u_d = ½·( f_E + (f_NE + f_SE)/√2 ,  f_N + (f_NE − f_SE)/√2 ).
//
// Units: f is in CPM energy units per lattice spacing; the load is force_scale·f in N per
// metre of thickness (force_scale = energy unit in J / (Δx·t)). Forces act on membrane nodes
// only (appendix A) and on interior nodes only (traction_model.hpp). For cells away from the
// walls the forces balance exactly (Σ f = 0 up to rounding) for the area terms: along every
// lattice line the membrane terms telescope. Adhesion balances on smooth shapes but leaves a
// small net force (≈ 1e-4 of Σ|f| on ragged test patterns); at a wall the membrane has no
// partner site and border nodes drop their share; terms that read an external field can leave
// a genuine net force. Nothing is rebalanced. The force is −∇H: ΔĤ is the energy terms' ΔH
// (Hamiltonian::delta_energy), so copy biases (durotaxis, chemotaxis, the ch. 4 adhesion
// centre) exert none.
#pragma once

#include <functional>
#include <span>
#include <string_view>

#include "cellmatrix/cpm/copy_attempt.hpp"
#include "cellmatrix/cpm/hamiltonian.hpp"
#include "cellmatrix/traction/traction_model.hpp"

namespace cellmatrix {

enum class AxisWeight {
  kThesis,  // w = ¼ (eq. 7.4/7.6 as printed)
  kMean,    // w = ½
};

struct HamiltonianTractionParams {
  double force_scale = 1.0;  // N/m per (energy unit / lattice spacing)
  AxisWeight axis_weight = AxisWeight::kThesis;
};

// ΔH of one copy attempt in the given configuration (e.g. Hamiltonian::delta_energy).
using DeltaEnergy = std::function<double(const CopyAttempt&, const CpmState&)>;

class HamiltonianTraction final : public TractionModel {
 public:
  HamiltonianTraction(HamiltonianTractionParams params, DeltaEnergy delta_energy);
  // Keeps a reference: `hamiltonian` must outlive this model.
  HamiltonianTraction(HamiltonianTractionParams params, const Hamiltonian& hamiltonian);

  std::string_view name() const override { return "hamiltonian"; }
  void compute(const CpmState& state, std::span<Vec2> nodal_force) const override;
  const HamiltonianTractionParams& params() const { return params_; }

 private:
  HamiltonianTractionParams params_;
  DeltaEnergy delta_energy_;
};

}  // namespace cellmatrix
