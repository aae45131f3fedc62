// The simulation loop: an explicit, ordered list of phases run once per MCS, plus observers.
//
// Each phase is an Operation (issue 2 has one, the CPM sweep; the substrate issue adds
// traction → solve → strain before it, thesis §2.4.3). The phase list is printed at start and
// written to the run folder, and each phase's wall time is accumulated for summary.json.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/cpm/metropolis_sampler.hpp"
#include "cellmatrix/lattice/site_field.hpp"
#include "cellmatrix/substrate/substrate.hpp"

namespace cellmatrix {

// What a phase can reach: the CPM configuration, the seed and the MCS being computed.
struct SimulationContext {
  CpmState& state;
  const Hamiltonian& hamiltonian;
  FieldRegistry& fields;
  std::uint64_t seed;
  std::int64_t mcs;  // 0-based index of the MCS being computed
};

class Operation {
 public:
  virtual ~Operation() = default;
  virtual std::string_view name() const = 0;
  virtual void apply(SimulationContext& context) = 0;
};

// One Metropolis MCS with the kMetropolis random stream of this MCS.
class CpmSweep final : public Operation {
 public:
  CpmSweep(std::unique_ptr<MetropolisSampler> sampler, double temperature);
  std::string_view name() const override { return "cpm_sweep"; }
  void apply(SimulationContext& context) override;
  const SweepStatistics& totals() const { return totals_; }
  double temperature() const { return temperature_; }

 private:
  std::unique_ptr<MetropolisSampler> sampler_;
  double temperature_;
  SweepStatistics totals_;
};

struct PhaseTiming {
  std::string name;
  double seconds = 0.0;
};

class Simulation {
 public:
  // `fields` holds the named lattice fields the phases write and the terms read.
  Simulation(CpmState state, std::unique_ptr<FieldRegistry> fields, Hamiltonian hamiltonian,
             std::uint64_t seed);

  void add_phase(std::unique_ptr<Operation> phase);
  void add_observer(std::unique_ptr<Observer> observer, Trigger trigger);

  // Runs `mcs` MCS; observers fire on their triggers (MCS 0 before the first step, the last
  // MCS after the final one). `on_step` (optional) is called after every MCS.
  void run(std::int64_t mcs, const std::function<void(std::int64_t done)>& on_step = {});
  void step();
  void finish();  // completes every observer's output

  const CpmState& state() const { return state_; }
  CpmState& state() { return state_; }
  const Hamiltonian& hamiltonian() const { return *hamiltonian_; }
  FieldRegistry& fields() const { return *fields_; }
  std::int64_t mcs() const { return mcs_; }
  std::uint64_t seed() const { return seed_; }
  std::vector<std::string> phase_names() const;
  const std::vector<PhaseTiming>& phase_timings() const { return timings_; }
  double observer_seconds() const { return observer_seconds_; }
  const CpmSweep* cpm_sweep() const;
  // The first phase of type T, or nullptr.
  template <class T>
  const T* phase() const {
    for (const auto& p : phases_) {
      if (const auto* typed = dynamic_cast<const T*>(p.get())) return typed;
    }
    return nullptr;
  }
  // The substrate, when the scenario has one (phases refer to it; the simulation owns it).
  Substrate* substrate() const { return substrate_.get(); }
  Substrate& set_substrate(std::unique_ptr<Substrate> substrate) {
    substrate_ = std::move(substrate);
    return *substrate_;
  }
  // Takes ownership of a component that phases refer to (a focal-adhesion model, buffers);
  // it lives as long as the simulation, at a stable address.
  template <class T>
  T& own(std::unique_ptr<T> component) {
    T& ref = *component;
    owned_.push_back(std::shared_ptr<void>(std::move(component)));
    return ref;
  }
  // The focal-adhesion model, when the scenario has one.
  FocalAdhesionModel* adhesions() const { return adhesions_.get(); }
  FocalAdhesionModel& set_adhesions(std::unique_ptr<FocalAdhesionModel> model) {
    adhesions_ = std::move(model);
    return *adhesions_;
  }

 private:
  void observe(std::int64_t last_mcs);

  CpmState state_;
  std::unique_ptr<FieldRegistry> fields_;
  std::unique_ptr<Substrate> substrate_;
  std::unique_ptr<FocalAdhesionModel> adhesions_;
  std::vector<std::shared_ptr<void>> owned_;
  std::unique_ptr<Hamiltonian> hamiltonian_;  // heap: phases may keep its address
  std::uint64_t seed_;
  std::int64_t mcs_ = 0;
  std::vector<std::unique_ptr<Operation>> phases_;
  std::vector<PhaseTiming> timings_;
  std::vector<std::pair<std::unique_ptr<Observer>, Trigger>> observers_;
  std::int64_t last_observed_ = -1;
  double observer_seconds_ = 0.0;
};

}  // namespace cellmatrix
