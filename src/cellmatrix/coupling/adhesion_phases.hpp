// The focal-adhesion phases of the chapter 4 loop (model-spec §5, thesis §4.4):
//   stall_forces  F_s from the cells (FMA with line of sight, divided by the area, eq. 4.9)
//   adhesions     t_FA of coupled force build-up (eq. 4.8) and catch–slip growth (eq. 4.10)
//   solve, strain the substrate under the built-up forces F (stresses for model M2)
//   cpm_sweep     with the yield energy; accepted copies update the adhesions (listener)
//   reseed        nascent adhesions re-seeded
#pragma once

#include <memory>
#include <vector>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/substrate/substrate.hpp"
#include "cellmatrix/traction/traction_model.hpp"

namespace cellmatrix {

// Keeps the adhesions in step with accepted copies (retraction: N = 0; extension: N₀).
class AdhesionCopyListener final : public CopyListener {
 public:
  explicit AdhesionCopyListener(FocalAdhesionModel& model) : model_(model) {}
  void on_copy_accepted(const CopyAttempt& attempt, const CpmState&) override {
    model_.on_copy_accepted(attempt);
  }

 private:
  FocalAdhesionModel& model_;
};

// Stall-force reinforcement (eq. 4.14, fig. 4.12), the alternative to the yield's stress
// reinforcement: F_s at a node is multiplied by 1 + λ_s·⟨g/(σ_h + g)⟩ over the node's four
// sites, g the hydrostatic stress of the previous MCS. λ_s = 0 switches it off.
struct StallReinforcement {
  double strength = 0.0;         // λ_s (thesis: 5)
  double stress_half_pa = 5000;  // σ_h, Pa
  const SiteField<double>* hydrostatic_stress = nullptr;
};

class StallForcePhase final : public Operation {
 public:
  StallForcePhase(std::unique_ptr<TractionModel> model, std::vector<Vec2>& stall_force,
                  StallReinforcement reinforcement = {})
      : model_(std::move(model)), stall_force_(stall_force), reinforcement_(reinforcement) {}
  std::string_view name() const override { return "stall_forces"; }
  void apply(SimulationContext& context) override;
  // The stall-force buffer (shared with the growth phase) is saved here.
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

 private:
  std::unique_ptr<TractionModel> model_;
  std::vector<Vec2>& stall_force_;
  StallReinforcement reinforcement_;
};

class AdhesionGrowthPhase final : public Operation {
 public:
  AdhesionGrowthPhase(FocalAdhesionModel& model, const std::vector<Vec2>& stall_force,
                      Substrate& substrate)
      : model_(model), stall_force_(stall_force), substrate_(substrate) {}
  std::string_view name() const override { return "adhesions"; }
  void apply(SimulationContext& context) override;

 private:
  FocalAdhesionModel& model_;
  const std::vector<Vec2>& stall_force_;
  Substrate& substrate_;
};

class AdhesionReseedPhase final : public Operation {
 public:
  explicit AdhesionReseedPhase(FocalAdhesionModel& model) : model_(model) {}
  std::string_view name() const override { return "reseed"; }
  void apply(SimulationContext& context) override;

 private:
  FocalAdhesionModel& model_;
};

}  // namespace cellmatrix
