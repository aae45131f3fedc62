// Cell growth and division (issue 17; thesis ch. 6 discussion: "if we allow cell
// proliferation, branch splitting does occur").
//
// Growth: every MCS the target area of a cell of kind τ grows by g(τ) sites, up to the
// division area A_div(τ):  A(σ) ← min(A(σ) + g(τ), A_div(τ)).
// Division: a cell whose area reaches A_div(τ) splits across its long axis (the cleavage line
// runs along the short axis, through the centroid, as in Hertwig's rule): the sites x with
// (x − x̄)·ê > 0, ê the long axis of the inertia tensor (eq. 2.14), become a new cell of the
// same kind, the rest stay with the mother; each daughter gets half the mother's target area.
// A split whose halves would not each be connected (4- or 8-connected, as the connectivity
// constraint of the scenario asks) is postponed to a later MCS and counted; nothing changes.
// Cells are visited in id order; a cell born in this MCS neither grows nor divides until the
// next. A cell confined by its neighbours never reaches A_div (the area constraint), so
// proliferation stops in a crowd (contact inhibition), without a rule for it.
//
// The sites change owner through CpmState::copy_site (areas, moments and perimeters stay
// exact); copy listeners are not told: a division relabels sites, it is no copy. Models that
// keep per-cell state other than the registry's cannot follow a division (the focal
// adhesions' integrin pool: refused at load time).
//
//   [proliferation]
//   growth_rate = { epithelial = 0.05 }    # g, sites/MCS
//   division_area = { epithelial = 100 }   # A_div, sites (0: never divides)
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/cpm/cpm_state.hpp"

namespace cellmatrix {

struct ProliferationParams {
  std::vector<double> growth_rate;    // per KindId, sites/MCS
  std::vector<double> division_area;  // per KindId, sites; 0 = never
  bool diagonal_connectivity = true;  // the halves must be 8-connected (else 4-connected)
};

// Splits `mother` (given its sites) across its long axis as described above. Returns the new
// cell, or kMediumCell when the split is refused (a half empty or not connected).
CellId divide_cell(CpmState& state, CellId mother, const std::vector<SiteIndex>& sites,
                   bool diagonal_connectivity);

class ProliferationPhase final : public Operation {
 public:
  explicit ProliferationPhase(ProliferationParams params);
  std::string_view name() const override { return "proliferation"; }
  void apply(SimulationContext& context) override;
  std::int64_t divisions() const { return divisions_; }
  std::int64_t postponed() const { return postponed_; }
  // The counters (target areas are saved with the cells).
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

 private:
  ProliferationParams params_;
  std::int64_t divisions_ = 0;
  std::int64_t postponed_ = 0;
};

}  // namespace cellmatrix
