// The extension points of the Hamiltonian: energy terms, copy biases, constraints and the
// yield energy.
#pragma once

#include <string_view>

#include "cellmatrix/cpm/copy_attempt.hpp"
#include "cellmatrix/cpm/cpm_state.hpp"

namespace cellmatrix {

// One additive term of H. delta_energy() must equal total_energy(after) − total_energy(before)
// for the attempt (the generic term test checks this for every registered term) and must not
// change any state.
class EnergyTerm {
 public:
  virtual ~EnergyTerm() = default;
  virtual std::string_view name() const = 0;
  virtual double delta_energy(const CopyAttempt& attempt, const CpmState& state) const = 0;
  virtual double total_energy(const CpmState& state) const = 0;
};

// A directional contribution to the cost of a copy that is no difference H(after) − H(before)
// of any state function: it depends on the copy direction or on which neighbour is the source
// ("additional energy changes associated with the copy direction", thesis §3.4.1). Durotaxis
// (eq. 2.8/3.2), chemotaxis and chemoinhibition (eq. 6.2) are biases, and so is the ch. 4
// original's count of the target site in the adhesion sum. The sampler accepts on
// ΔH + bias + Y; the energy ledger keeps Σ ΔH (= H(t) − H(0)) and the bias work apart.
// bias() must not change any state.
class CopyBias {
 public:
  virtual ~CopyBias() = default;
  virtual std::string_view name() const = 0;
  virtual double bias(const CopyAttempt& attempt, const CpmState& state) const = 0;
};

// A hard veto, never an energy (e.g. the connectivity constraint).
class CopyConstraint {
 public:
  virtual ~CopyConstraint() = default;
  virtual std::string_view name() const = 0;
  virtual bool allows(const CopyAttempt& attempt, const CpmState& state) const = 0;
};

// The yield energy Y of thesis eq. 4.1: enters the acceptance as exp(−(ΔH + Y)/T) but is not
// part of H (it is dissipated, not stored). Focal adhesions (ch. 4) provide one.
class YieldEnergy {
 public:
  virtual ~YieldEnergy() = default;
  virtual std::string_view name() const = 0;
  virtual double yield_energy(const CopyAttempt& attempt, const CpmState& state) const = 0;
};

// Told about every accepted copy, after the state changed: for models that keep per-site state
// in step with the cells (focal adhesions: a retraction removes the site's adhesion, an
// extension seeds a nascent one). Never consulted for the acceptance itself.
class CopyListener {
 public:
  virtual ~CopyListener() = default;
  virtual void on_copy_accepted(const CopyAttempt& attempt, const CpmState& state) = 0;
};

}  // namespace cellmatrix
