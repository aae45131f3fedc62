// The explicit registry of yield energies (thesis eq. 4.1): one entry per `type` of the
// scenario's yield table. A Hamiltonian holds at most one yield (Hamiltonian::set_yield).
// Adding a yield = its files + one entry in register_yield.cpp.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/cpm/energy_term.hpp"
#include "cellmatrix/cpm/terms/register_terms.hpp"

namespace cellmatrix {

// A yield reads the same context as an energy term (TermContext, register_terms.hpp): the
// lattice, the cells and the fields, of which it keeps references.
struct YieldFactory {
  ObjectSpec spec;
  std::function<std::unique_ptr<YieldEnergy>(const ParamValues&, const TermContext&)> make;
};

const std::vector<YieldFactory>& yield_registry();
const YieldFactory* find_yield(const std::string& type);  // nullptr if unknown

}  // namespace cellmatrix
