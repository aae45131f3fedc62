// The explicit registry of traction models: one entry per `type` of a traction table.
//
//   type = "fma"          FmaTraction (eq. 2.7, 3.6/3.10, 4.9)
//     traction        μ, tension per unit length, nN/µm (1 nN/µm = 1e-9 N / 1e-6 m = 1e-3 N/m;
//                     ch. 2: 0.01, ch. 3: 0.0025, ch. 4: μ_FA = 1e-3 N/m = 1)
//     thickness       t, µm (10; the ch. 4 original used 1)
//     line_of_sight   bool, default true (ch. 3–4); false = all pairs (ch. 2)
//     divide_by_area  bool, default false; true divides by the cell area in sites (eq. 4.9)
//   type = "centroid"     CentroidTraction (fig. 3.7A): traction, thickness,
//     center          "nodes" (mean of the cell's nodes, = eq. 2.7) or "sites" (centre of mass)
//   type = "hamiltonian"  HamiltonianTraction (appendix A), needs TractionContext::hamiltonian:
//     force_scale     N/m per (energy unit / lattice spacing), required
//     axis_weight     "thesis" (eq. 7.4/7.6 as printed, ¼ per edge) or "mean" (½ per edge)
//
// μ_t = μ/t: the defaults (0.01 nN/µm, 10 µm) give 1 N/m² (model-spec §4).
//
//   [traction]
//   type = "fma"
//   traction = 0.0025       # nN/µm
//   thickness = 10          # µm
//   line_of_sight = true
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/cpm/hamiltonian.hpp"
#include "cellmatrix/lattice/lattice.hpp"
#include "cellmatrix/traction/traction_model.hpp"

namespace cellmatrix {

// What a factory may read. Every factory refuses a lattice with a periodic axis (the
// substrate mesh does not wrap).
struct TractionContext {
  const Lattice& lattice;
  double spacing_m = 2.5e-6;                 // lattice spacing Δx, m
  const Hamiltonian* hamiltonian = nullptr;  // "hamiltonian" only; must outlive the model
};

struct TractionFactory {
  ObjectSpec spec;
  std::function<std::unique_ptr<TractionModel>(const ParamValues&, const TractionContext&)> make;
};

const std::vector<TractionFactory>& traction_registry();
const TractionFactory* find_traction(const std::string& type);

// Unit conversions used by the specs.
inline constexpr double kNewtonPerMetrePerNanonewtonPerMicrometre = 1e-3;  // nN/µm → N/m
inline constexpr double kMetrePerMicrometre = 1e-6;

}  // namespace cellmatrix
