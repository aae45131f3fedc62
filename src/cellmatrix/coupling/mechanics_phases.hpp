// The mechanical phases of the per-MCS loop (thesis §2.4.3, fig. 3.6):
//   stretch   a time-dependent boundary stress (cyclic stretch, issue 17) → the boundary load
//   traction  cell shapes → nodal forces (a TractionModel)
//   solve     K u = f on the substrate
//   strain    strains and stresses → the lattice fields the CPM terms read
// followed by the CPM sweep. The order is data in the scenario's phase list and is printed at
// the start of a run.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/coupling/simulation.hpp"
#include "cellmatrix/substrate/boundary_conditions.hpp"
#include "cellmatrix/substrate/substrate.hpp"
#include "cellmatrix/traction/traction_model.hpp"

namespace cellmatrix {

class TractionPhase final : public Operation {
 public:
  TractionPhase(std::unique_ptr<TractionModel> model, Substrate& substrate);
  std::string_view name() const override { return "traction"; }
  void apply(SimulationContext& context) override;
  const TractionModel& model() const { return *model_; }
  const std::vector<Vec2>& nodal_force() const { return force_; }
  // The traction models keep only memoised scratch; the last nodal forces are saved.
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

 private:
  std::unique_ptr<TractionModel> model_;
  Substrate& substrate_;
  std::vector<Vec2> force_;
};

// Sets the substrate's boundary load to the protocol's at t = the MCS being computed, so the
// solve of MCS m and the sweep after it see the stretch s(m). Stateless: the load follows from
// the MCS (a resumed run computes the same one).
class BoundaryStretchPhase final : public Operation {
 public:
  BoundaryStretchPhase(StretchProtocol protocol, Substrate& substrate)
      : protocol_(protocol), substrate_(substrate) {}
  std::string_view name() const override { return "stretch"; }
  void apply(SimulationContext& context) override {
    std::vector<double> load(substrate_.boundary_load().size(), 0.0);
    add_stretch_loads(substrate_.problem().mesh, protocol_, static_cast<double>(context.mcs), load);
    substrate_.set_boundary_load(std::move(load));
  }
  const StretchProtocol& protocol() const { return protocol_; }

 private:
  StretchProtocol protocol_;
  Substrate& substrate_;
};

class SubstrateSolvePhase final : public Operation {
 public:
  explicit SubstrateSolvePhase(Substrate& substrate) : substrate_(substrate) {}
  std::string_view name() const override { return "solve"; }
  // A solve that does not converge stops the run, naming the MCS.
  void apply(SimulationContext& context) override {
    try {
      substrate_.solve();
    } catch (const SolveFailed& e) {
      throw SolveFailed("MCS " + std::to_string(context.mcs) + ": " + e.what());
    }
  }

 private:
  Substrate& substrate_;
};

class StrainPhase final : public Operation {
 public:
  explicit StrainPhase(Substrate& substrate) : substrate_(substrate) {}
  std::string_view name() const override { return "strain"; }
  void apply(SimulationContext&) override { substrate_.update_fields(); }

 private:
  Substrate& substrate_;
};

}  // namespace cellmatrix
