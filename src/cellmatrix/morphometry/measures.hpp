// Named scalar measures of one configuration, for observers (a live metrics.csv) and for
// `cellmatrix analyze` of saved lattices: each is a pure function double(const
// MeasureContext&), listed with its name, unit and a one-line definition in
// scalar_measures(). A caller picks measures by name, evaluates each on a context built from
// the current state, and writes one column per measure. Measures of time series (MSD and D,
// contact durations, H_cum, durotaxis speed) need more than one frame; they are the functions
// of motility.hpp, contacts.hpp and energy_ledger.hpp, fed by the caller's own samples.
//
// Lengths are in sites and areas in sites (× lattice.spacing or its square for µm); angles in
// degrees. A measure that is undefined for the configuration (no cells, no adhesion field)
// returns NaN.
//
// Adding a measure: a function below in measures.cpp and one entry in its table.
#pragma once

#include <span>
#include <string_view>

#include "cellmatrix/cpm/cpm_state.hpp"
#include "cellmatrix/lattice/site_field.hpp"
#include "cellmatrix/morphometry/skeleton.hpp"
#include "cellmatrix/morphometry/thickness.hpp"

namespace cellmatrix::morphometry {

struct MeasureContext {
  const CpmState& state;
  const FieldRegistry* fields = nullptr;  // for field-based measures (adhesion_size)
  double stretch_angle_deg = 0.0;         // closing direction of aggregate_orientation (§3.5)
  double order_radius = 0.0;              // r of S(r), sites; 0: the global order parameter
  // Branch length: spurs shorter than about one cell diameter (2·√(50/π) ≈ 8 sites at the
  // ch. 6 target area) are the CPM's boundary roughness, not branches.
  SkeletonOptions skeleton{true, 8.0};
  ThicknessOptions thickness{};
};

struct ScalarMeasure {
  std::string_view name;
  std::string_view unit;
  std::string_view definition;  // one line, with the thesis reference
  double (*evaluate)(const MeasureContext&);
};

// Every registered measure, in a stable order.
std::span<const ScalarMeasure> scalar_measures();
// The measure called `name`, or nullptr.
const ScalarMeasure* find_scalar_measure(std::string_view name);

}  // namespace cellmatrix::morphometry
