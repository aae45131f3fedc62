// Matrix remodelling (issue 17; thesis §2.4 and §7: cells pull the matrix together, and the
// compacted matrix is stiffer, as in the viscous matrices of Manoussaki et al. 1996 and Namy
// et al. 2004). A matrix density ρ(x) (field `matrix_density`, 1 at t = 0) is carried by a
// plastic flow: each MCS a fraction r of the substrate's displacement u becomes permanent, and
// ρ obeys the continuity equation ∂ρ/∂t + ∇·(ρv) = 0 with v·Δt = r·u:
//     ρ_e ← ρ_e − Σ_faces F_f,   F_f = ρ_upwind · (r ū_f·n_f / h),
// over the four faces of element e (ū_f the mean normal displacement of the face's two nodes,
// ρ_upwind the density of the element the flow leaves). Mass moves between neighbours only, so
// Σρ is kept exactly (to round-off); nothing crosses the lattice's outer edges. A face moves
// at most a quarter of its upwind element per MCS (r|ū|/h ≤ 1/4, a limiter that keeps ρ ≥ 0).
// Matrix under contracting cells converges and densifies; stretched matrix between them thins.
// The stiffness follows the density, E(x) = E₀(x)·max(ρ, ρ_min)^m (collagen gels: m ≈ 2–3),
// written into the substrate's youngs_modulus every `every` MCS, after which the substrate
// sets its solver up again (a new multigrid hierarchy: the cost of remodelling).
//
//   [substrate]
//   remodelling_rate = 0.05       # r, per MCS (0: off)
//   remodelling_exponent = 2      # m
//   remodelling_every = 10        # MCS between stiffness updates
//   density_min = 0.1             # ρ_min: the stiffness of thinned matrix stays ≥ E₀ρ_min^m
#pragma once

#include <string_view>
#include <vector>

#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

struct RemodellingParams {
  double rate = 0.0;         // r
  double exponent = 2.0;     // m
  int every = 10;            // MCS
  double density_min = 0.1;  // floor of ρ in E = E₀ρ^m
};

// The mean matrix density under the cells, in the free matrix (medium sites) and overall
// (summary.json's matrix_density; 0 for a part with no site).
struct DensitySplit {
  double under_cells = 0.0;
  double free_matrix = 0.0;
  double mean = 0.0;
};
DensitySplit density_split(const SiteField<double>& density, const Lattice& lattice);

class MatrixRemodellingPhase final : public Operation {
 public:
  // Reads the substrate's displacement, changes the density field and the youngs_modulus
  // field; E₀ is the modulus field as it is now (before any remodelling).
  MatrixRemodellingPhase(RemodellingParams params, Substrate& substrate, SiteField<double>& density,
                         SiteField<double>& youngs_modulus);
  std::string_view name() const override { return "remodelling"; }
  void apply(SimulationContext& context) override;
  const RemodellingParams& params() const { return params_; }

 private:
  RemodellingParams params_;
  Substrate& substrate_;
  SiteField<double>& density_;
  SiteField<double>& modulus_;
  std::vector<double> initial_modulus_;  // E₀ per real site, row-major
  std::vector<double> change_;           // Δρ of this MCS per element, row-major (scratch)
};

}  // namespace cellmatrix
