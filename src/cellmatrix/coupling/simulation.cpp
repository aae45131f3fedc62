#include "cellmatrix/coupling/simulation.hpp"

#include "cellmatrix/core/stream_ids.hpp"

namespace cellmatrix {
namespace {

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

CpmSweep::CpmSweep(std::unique_ptr<MetropolisSampler> sampler, double temperature)
    : sampler_(std::move(sampler)), temperature_(temperature) {}

void CpmSweep::apply(SimulationContext& context) {
  RandomStream random(context.seed, stream_number(StreamId::kMetropolis),
                      static_cast<std::uint64_t>(context.mcs));
  totals_ += sampler_->sweep(context.state, context.hamiltonian, temperature_, random);
}

Simulation::Simulation(CpmState state, std::unique_ptr<FieldRegistry> fields,
                       Hamiltonian hamiltonian, std::uint64_t seed)
    : state_(std::move(state)),
      fields_(std::move(fields)),
      hamiltonian_(std::make_unique<Hamiltonian>(std::move(hamiltonian))),
      seed_(seed) {}

void Simulation::add_phase(std::unique_ptr<Operation> phase) {
  timings_.push_back({std::string(phase->name()), 0.0});
  phases_.push_back(std::move(phase));
}

void Simulation::add_observer(std::unique_ptr<Observer> observer, Trigger trigger) {
  observers_.emplace_back(std::move(observer), trigger);
}

std::vector<std::string> Simulation::phase_names() const {
  std::vector<std::string> names;
  for (const auto& p : phases_) names.emplace_back(p->name());
  return names;
}

const CpmSweep* Simulation::cpm_sweep() const {
  for (const auto& p : phases_) {
    if (const auto* sweep = dynamic_cast<const CpmSweep*>(p.get())) return sweep;
  }
  return nullptr;
}

void Simulation::step() {
  SimulationContext context{state_, *hamiltonian_, *fields_, seed_, mcs_};
  for (std::size_t i = 0; i < phases_.size(); ++i) {
    const auto start = std::chrono::steady_clock::now();
    phases_[i]->apply(context);
    timings_[i].seconds += seconds_since(start);
  }
  ++mcs_;
}

void Simulation::observe(std::int64_t last_mcs) {
  if (last_observed_ == mcs_) return;
  const auto start = std::chrono::steady_clock::now();
  const Observation observation{state_, *hamiltonian_, mcs_};
  bool any = false;
  for (auto& [observer, trigger] : observers_) {
    if (trigger.fires(mcs_, last_mcs)) {
      observer->observe(observation);
      any = true;
    }
  }
  if (any) last_observed_ = mcs_;
  observer_seconds_ += seconds_since(start);
}

void Simulation::run(std::int64_t mcs, const std::function<void(std::int64_t)>& on_step) {
  const std::int64_t last = mcs_ + mcs;
  observe(last);
  while (mcs_ < last) {
    step();
    observe(last);
    if (on_step) on_step(mcs_);
  }
}

void Simulation::finish() {
  for (auto& [observer, trigger] : observers_) observer->finish();
}

}  // namespace cellmatrix
