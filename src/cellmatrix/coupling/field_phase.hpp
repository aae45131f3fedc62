// A chemical field's phase: `steps_per_mcs` reaction–diffusion steps of `time_step` per MCS
// (ch. 6: 15 × 0.2 s), from MCS `start_mcs` on (ch. 6 lets the tissue settle for 100 MCS
// without the field).
#pragma once

#include <memory>
#include <string>

#include "cellmatrix/coupling/cell_sources.hpp"
#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/fields/reaction_diffusion.hpp"

namespace cellmatrix {

class FieldPhase final : public Operation {
 public:
  FieldPhase(std::string name, std::unique_ptr<ReactionDiffusion> field, CellSources sources,
             double time_step_s, int steps_per_mcs, std::int64_t start_mcs)
      : name_("field:" + std::move(name)),
        field_(std::move(field)),
        sources_(std::move(sources)),
        time_step_s_(time_step_s),
        steps_per_mcs_(steps_per_mcs),
        start_mcs_(start_mcs) {}
  std::string_view name() const override { return name_; }
  void apply(SimulationContext& context) override {
    if (context.mcs < start_mcs_) return;
    sources_.update(context.state, *field_);
    field_->advance(time_step_s_, steps_per_mcs_);
  }
  const ReactionDiffusion& field() const { return *field_; }
  void save_state(CheckpointWriter& out) const override { field_->save_state(out); }
  void load_state(CheckpointReader& in) override { field_->load_state(in); }

 private:
  std::string name_;
  std::unique_ptr<ReactionDiffusion> field_;
  CellSources sources_;
  double time_step_s_;
  int steps_per_mcs_;
  std::int64_t start_mcs_;
};

}  // namespace cellmatrix
