// The simulation loop: an explicit, ordered list of phases run once per MCS, plus observers.
//
// Each phase is an Operation (issue 2 has one, the CPM sweep; the substrate issue adds
// traction → solve → strain before it, thesis §2.4.3). The phase list is printed at start and
// written to the run folder, and each phase's wall time is accumulated for summary.json.
//
// Checkpoints (ARCHITECTURE.md, "Checkpoints"). write_checkpoint() saves, atomically (temp
// file + rename), every piece of state that persists from one MCS to the next: the lattice,
// the cells (with their unwrapped moments), every field, the phases' state (sampler site
// lists, sweep totals, traction buffers, reaction–diffusion ledgers), the substrate (loads,
// displacement = warm start, counters), the focal adhesions, the observers' own state, the
// MCS count and the observation bookkeeping. Random numbers are keyed by (seed, stream, MCS)
// and no stream is kept across MCS, so the MCS is the whole RNG state. A resumed run is
// bit-identical to an uninterrupted one. To resume, the caller must:
//   1. build a Simulation from the same scenario (the run folder's scenario.toml with the
//      same overrides, through build_simulation) and add the same observers in the same order;
//   2. call set_scenario_hash() with the value the writer had (e.g. content_hash() of the
//      resolved scenario text);
//   3. read_checkpoint(path), then continue with run(total_mcs − mcs()), calling finish() at
//      the end as usual.
// Write checkpoints between MCS from run()'s on_step callback (after the observers of that
// MCS): ending a run(n) at MCS n fires every observer at n, as the run's last MCS, which an
// uninterrupted longer run would not do.
#pragma once

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/core/checkpoint_archive.hpp"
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
  // Checkpoints: state the phase keeps from one MCS to the next (none by default). State of
  // components the Simulation owns (substrate, focal adhesions, fields) is saved by it.
  virtual void save_state(CheckpointWriter&) const {}
  virtual void load_state(CheckpointReader&) {}
};

// One Metropolis MCS with the kMetropolis random stream of this MCS.
class CpmSweep final : public Operation {
 public:
  CpmSweep(std::unique_ptr<MetropolisSampler> sampler, double temperature);
  std::string_view name() const override { return "cpm_sweep"; }
  void apply(SimulationContext& context) override;
  const SweepStatistics& totals() const { return totals_; }
  double temperature() const { return temperature_; }
  // Between MCS (the Python API's parameter setter); not saved in checkpoints.
  void set_temperature(double temperature) { temperature_ = temperature; }
  const MetropolisSampler& sampler() const { return *sampler_; }
  // The totals and the sampler's state.
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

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
  // As run(), without its end rule: observers fire on their triggers only (MCS 0 included),
  // so that many short calls (the Python API's step()) observe what one long run would
  // observe before its last MCS.
  void advance(std::int64_t mcs, const std::function<void(std::int64_t done)>& on_step = {});
  void step();
  void finish();  // completes every observer's output

  // Checkpoints (see the top of this file). write_checkpoint throws std::runtime_error naming
  // the path if it cannot be written (an existing file is then left untouched).
  void write_checkpoint(const std::filesystem::path& path) const;
  // Restores the state saved by write_checkpoint into this simulation, built from the same
  // scenario. A checkpoint of another format version, cellmatrix version, build (git hash,
  // unless kAnyBuild), scenario hash, seed, lattice, phase or observer list, or a truncated or
  // corrupt file, is a std::runtime_error naming the file. After an error the simulation may
  // be partly overwritten and must be discarded. Returns the checkpoint's header.
  enum class BuildCheck { kSameBuild, kAnyBuild };
  CheckpointHeader read_checkpoint(const std::filesystem::path& path,
                                   BuildCheck build = BuildCheck::kSameBuild);
  // The checks of read_checkpoint (the file decodes, its checksum, build and scenario hash
  // match) without loading anything: a resume verifies before it touches the run folder.
  void verify_checkpoint(const std::filesystem::path& path,
                         BuildCheck build = BuildCheck::kSameBuild) const;
  // Written into checkpoints and compared on reading; supplied by the caller.
  void set_scenario_hash(std::string hash) { scenario_hash_ = std::move(hash); }
  const std::string& scenario_hash() const { return scenario_hash_; }

  const CpmState& state() const { return state_; }
  CpmState& state() { return state_; }
  const Hamiltonian& hamiltonian() const { return *hamiltonian_; }
  // Between MCS only (terms rebuilt with new parameters).
  Hamiltonian& hamiltonian() { return *hamiltonian_; }
  FieldRegistry& fields() const { return *fields_; }
  std::int64_t mcs() const { return mcs_; }
  std::uint64_t seed() const { return seed_; }
  std::vector<std::string> phase_names() const;
  const std::vector<PhaseTiming>& phase_timings() const { return timings_; }
  double observer_seconds() const { return observer_seconds_; }
  const CpmSweep* cpm_sweep() const;
  CpmSweep* cpm_sweep() { return const_cast<CpmSweep*>(std::as_const(*this).cpm_sweep()); }
  // The first phase of type T, or nullptr.
  template <class T>
  const T* phase() const {
    for (const auto& p : phases_) {
      if (const auto* typed = dynamic_cast<const T*>(p.get())) return typed;
    }
    return nullptr;
  }
  // Every phase of type T, in phase order.
  template <class T>
  std::vector<const T*> phases_of() const {
    std::vector<const T*> found;
    for (const auto& p : phases_) {
      if (const auto* typed = dynamic_cast<const T*>(p.get())) found.push_back(typed);
    }
    return found;
  }
  // Work done once, when the simulation first runs (before its first observation), not when
  // it is built: a static substrate solve, so that `validate` (which only builds) never pays
  // for a factorisation (a 400² direct solve took a minute on a loaded machine).
  void add_before_first_run(std::function<void()> action) {
    before_first_run_.push_back(std::move(action));
  }
  // Does that work now (once; run() then skips it): for front ends that show the state before
  // the first MCS, like the Python API's fields right after building.
  void prepare() {
    for (const auto& action : before_first_run_) action();
    before_first_run_.clear();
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
  // `mcs` steps, observing after each with `observed_as_last` as the run's last MCS.
  void run_observing(std::int64_t mcs, std::int64_t observed_as_last,
                     const std::function<void(std::int64_t)>& on_step);
  CheckpointHeader checkpoint_header() const;
  void check_header(const CheckpointHeader& header, const std::string& source,
                    BuildCheck build) const;
  void save_bookkeeping(CheckpointWriter& out) const;
  void load_bookkeeping(CheckpointReader& in);
  void save_components(CheckpointWriter& out) const;
  void load_components(CheckpointReader& in);

  CpmState state_;
  std::unique_ptr<FieldRegistry> fields_;
  std::unique_ptr<Substrate> substrate_;
  std::unique_ptr<FocalAdhesionModel> adhesions_;
  std::vector<std::shared_ptr<void>> owned_;
  std::unique_ptr<Hamiltonian> hamiltonian_;  // heap: phases may keep its address
  std::uint64_t seed_;
  std::int64_t mcs_ = 0;
  std::vector<std::function<void()>> before_first_run_;
  std::vector<std::unique_ptr<Operation>> phases_;
  std::vector<PhaseTiming> timings_;
  std::vector<std::pair<std::unique_ptr<Observer>, Trigger>> observers_;
  std::int64_t last_observed_ = -1;
  double observer_seconds_ = 0.0;
  std::string scenario_hash_;
};

}  // namespace cellmatrix
