// What the cells give a chemical field (thesis ch. 6, eq. 6.10): per site the source
// s = α(τ(σ))·1[σ>0] (cells secrete by kind) and the removal rate
// k = ε·1[x in the decay region] + u(τ(σ))·1[σ>0] (decay in the medium, in cells or
// everywhere; first-order uptake by kind). The field phase writes them into the
// ReactionDiffusion (fields/, which knows no cells) whenever the configuration has changed.
#pragma once

#include <cstdint>
#include <vector>

#include "cellmatrix/cpm/cpm_state.hpp"
#include "cellmatrix/fields/reaction_diffusion.hpp"

namespace cellmatrix {

enum class DecayRegion { kMedium, kCells, kEverywhere };

struct CellSourceParams {
  // α per cell kind, indexed by KindId (concentration per s); missing kinds secrete nothing;
  // entry 0 (the medium) must be 0, since only cell sites secrete (1[σ>0] in eq. 6.10).
  std::vector<double> secretion;
  // u per cell kind (1/s), indexed by KindId; entry 0 must be 0.
  std::vector<double> uptake;
  double decay = 0.0;  // ε, 1/s
  DecayRegion decay_region = DecayRegion::kMedium;
};

class CellSources {
 public:
  // Throws std::invalid_argument for a rate that is negative or not finite, or a medium entry
  // that is not 0.
  explicit CellSources(CellSourceParams params);

  // The largest removal rate a site can get: ε + max u (ReactionDiffusionParams::max_rate).
  double max_rate() const;
  // Writes the sources and rates of `state` into `field` if the configuration changed since
  // the last call (CpmState::version()); `state`'s lattice must have the field's geometry.
  // Returns whether it wrote them.
  bool update(const CpmState& state, ReactionDiffusion& field);
  const CellSourceParams& params() const { return params_; }

 private:
  CellSourceParams params_;
  const CpmState* state_ = nullptr;
  std::uint64_t version_ = 0;
};

}  // namespace cellmatrix
