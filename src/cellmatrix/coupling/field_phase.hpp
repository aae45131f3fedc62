// A chemical field's phase: `steps_per_mcs` reaction–diffusion steps of `time_step` per MCS
// (ch. 6: 15 × 0.2 s), from MCS `start_mcs` on (ch. 6 lets the tissue settle for 100 MCS
// without the field). With a stress release (stress_release.hpp) the source of each MCS is the
// cells' (cell_sources.hpp) plus what the matrix stress releases from the latent pool.
#pragma once

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/coupling/cell_sources.hpp"
#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/coupling/stress_release.hpp"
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
  // A release from the latent pool in the matrix, from the next MCS on.
  void set_stress_release(std::unique_ptr<StressRelease> release) { release_ = std::move(release); }
  void apply(SimulationContext& context) override {
    if (context.mcs < start_mcs_) return;
    const bool rewritten = sources_.update(context.state, *field_);
    if (release_) add_release(rewritten);
    field_->advance(time_step_s_, steps_per_mcs_);
  }
  const ReactionDiffusion& field() const { return *field_; }
  const StressRelease* stress_release() const { return release_.get(); }
  void save_state(CheckpointWriter& out) const override { field_->save_state(out); }
  void load_state(CheckpointReader& in) override { field_->load_state(in); }

 private:
  // The cells' sources (kept while the configuration does not change) plus this MCS's release.
  void add_release(bool cell_sources_rewritten) {
    std::span<double> source = field_->source();
    if (cell_sources_rewritten || cell_source_.empty()) {
      cell_source_.assign(source.begin(), source.end());
    }
    std::copy(cell_source_.begin(), cell_source_.end(), source.begin());
    release_->release(time_step_s_ * steps_per_mcs_, source);
    field_->rates_changed();
  }

  std::string name_;
  std::unique_ptr<ReactionDiffusion> field_;
  std::unique_ptr<StressRelease> release_;
  std::vector<double> cell_source_;
  CellSources sources_;
  double time_step_s_;
  int steps_per_mcs_;
  std::int64_t start_mcs_;
};

}  // namespace cellmatrix
