// The explicit registry of what [energy.NAME] tables build: one entry per `type`, making an
// energy term of H, a copy bias (directional, no H: durotaxis, chemotaxis, chemoinhibition),
// or both (adhesion with include_centre). Adding a term or a bias = its files + one entry in
// register_terms.cpp.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/cpm/energy_term.hpp"
#include "cellmatrix/cpm/hamiltonian.hpp"
#include "cellmatrix/lattice/site_field.hpp"

namespace cellmatrix {

// What a factory may read while building a term. Terms that read a field (e.g. the strain
// written by the substrate) keep a reference to it: fields have stable addresses.
struct TermContext {
  const Lattice& lattice;
  const CellRegistry& cells;
  FieldRegistry& fields;
};

struct EnergyTermFactory {
  ObjectSpec spec;
  std::function<HamiltonianParts(const ParamValues&, const TermContext&)> make;
};

const std::vector<EnergyTermFactory>& energy_term_registry();
const EnergyTermFactory* find_energy_term(const std::string& type);

// Neighbourhood described by the shared keys `neighbourhood`, `order`, `radius` (used by
// adhesion and by anything else that takes a configurable stencil).
Neighbourhood neighbourhood_from(const ParamValues& values);
std::vector<ParamSpec> neighbourhood_specs(int default_order);

}  // namespace cellmatrix
