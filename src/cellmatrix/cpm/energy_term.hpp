// The extension points of the Hamiltonian: energy terms, constraints and the yield energy.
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
