// H = Σ terms; the copy biases, the constraints that veto copies and an optional yield energy.
#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cellmatrix/cpm/energy_term.hpp"

namespace cellmatrix {

// What one [energy.NAME] table contributes: an energy term, a copy bias, or both (adhesion
// with the ch. 4 centre quirk), added in this order.
struct HamiltonianParts {
  std::unique_ptr<EnergyTerm> term;
  std::unique_ptr<CopyBias> bias;
};

// The cost of one copy: its ΔH (energy terms only), its bias, and their sum taken in the order
// the terms and biases were added (the sum the acceptance uses).
struct CopyCost {
  double delta_energy = 0.0;
  double bias = 0.0;
  double total = 0.0;
};

class Hamiltonian {
 public:
  void add_term(std::unique_ptr<EnergyTerm> term) {
    order_.push_back({term.get(), nullptr});
    terms_.push_back(std::move(term));
  }
  void add_bias(std::unique_ptr<CopyBias> bias) {
    order_.push_back({nullptr, bias.get()});
    biases_.push_back(std::move(bias));
  }
  void add(HamiltonianParts parts) {
    if (parts.term) add_term(std::move(parts.term));
    if (parts.bias) add_bias(std::move(parts.bias));
  }
  // Removes every energy term and copy bias (constraints, yield and listeners stay): a caller
  // changing a term's parameters between MCS adds the terms again, rebuilt (terms are pure, so
  // a rebuilt term with the old values is the same term).
  void clear_terms_and_biases() {
    terms_.clear();
    biases_.clear();
    order_.clear();
  }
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
  // ΔH of the energy terms: H(after) − H(before).
  double delta_energy(const CopyAttempt& attempt, const CpmState& state) const {
    double delta = 0.0;
    for (const auto& t : terms_) delta += t->delta_energy(attempt, state);
    return delta;
  }
  CopyCost copy_cost(const CopyAttempt& attempt, const CpmState& state) const {
    CopyCost cost;
    if (biases_.empty()) {  // the common case: the same sum, without the per-part branch
      cost.delta_energy = delta_energy(attempt, state);
      cost.total = cost.delta_energy;
      return cost;
    }
    for (const Part& part : order_) {
      if (part.term != nullptr) {
        const double delta = part.term->delta_energy(attempt, state);
        cost.delta_energy += delta;
        cost.total += delta;
      } else {
        const double bias = part.bias->bias(attempt, state);
        cost.bias += bias;
        cost.total += bias;
      }
    }
    return cost;
  }
  double yield_energy(const CopyAttempt& attempt, const CpmState& state) const {
    return yield_ ? yield_->yield_energy(attempt, state) : 0.0;
  }
  double total_energy(const CpmState& state) const;
  // (term name, total energy) per energy term, in the order the terms were added.
  std::vector<std::pair<std::string, double>> energy_breakdown(const CpmState& state) const;

  const std::vector<std::unique_ptr<EnergyTerm>>& terms() const { return terms_; }
  const std::vector<std::unique_ptr<CopyBias>>& biases() const { return biases_; }
  const std::vector<std::unique_ptr<CopyConstraint>>& constraints() const { return constraints_; }
  const YieldEnergy* yield() const { return yield_.get(); }

 private:
  struct Part {
    const EnergyTerm* term;  // one of the two is set
    const CopyBias* bias;
  };

  std::vector<std::unique_ptr<EnergyTerm>> terms_;
  std::vector<std::unique_ptr<CopyBias>> biases_;
  std::vector<Part> order_;  // terms and biases in the order they were added
  std::vector<std::unique_ptr<CopyConstraint>> constraints_;
  std::unique_ptr<YieldEnergy> yield_;
  std::vector<CopyListener*> listeners_;
};

}  // namespace cellmatrix
