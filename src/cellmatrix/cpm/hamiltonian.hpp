// H = Σ terms, plus the constraints that veto copies and an optional yield energy.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/cpm/energy_term.hpp"

namespace cellmatrix {

class Hamiltonian {
 public:
  void add_term(std::unique_ptr<EnergyTerm> term) { terms_.push_back(std::move(term)); }
  void add_constraint(std::unique_ptr<CopyConstraint> c) { constraints_.push_back(std::move(c)); }
  void set_yield(std::unique_ptr<YieldEnergy> yield) { yield_ = std::move(yield); }
  // Listeners are borrowed (their owner outlives the Hamiltonian's use).
  void add_copy_listener(CopyListener& listener) { listeners_.push_back(&listener); }
  void notify_accepted(const CopyAttempt& attempt, const CpmState& state) const {
    for (CopyListener* l : listeners_) l->on_copy_accepted(attempt, state);
  }

  bool allows(const CopyAttempt& attempt, const CpmState& state) const {
    for (const auto& c : constraints_) {
      if (!c->allows(attempt, state)) return false;
    }
    return true;
  }
  double delta_energy(const CopyAttempt& attempt, const CpmState& state) const {
    double delta = 0.0;
    for (const auto& t : terms_) delta += t->delta_energy(attempt, state);
    return delta;
  }
  double yield_energy(const CopyAttempt& attempt, const CpmState& state) const {
    return yield_ ? yield_->yield_energy(attempt, state) : 0.0;
  }
  double total_energy(const CpmState& state) const;
  // (term name, total energy) per term, in the order the terms were added.
  std::vector<std::pair<std::string, double>> energy_breakdown(const CpmState& state) const;

  const std::vector<std::unique_ptr<EnergyTerm>>& terms() const { return terms_; }
  const std::vector<std::unique_ptr<CopyConstraint>>& constraints() const { return constraints_; }
  const YieldEnergy* yield() const { return yield_.get(); }

 private:
  std::vector<std::unique_ptr<EnergyTerm>> terms_;
  std::vector<std::unique_ptr<CopyConstraint>> constraints_;
  std::unique_ptr<YieldEnergy> yield_;
  std::vector<CopyListener*> listeners_;
};

}  // namespace cellmatrix
