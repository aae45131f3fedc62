// The outputs a run folder can receive: one registry entry per observer type, each an
// ObjectSpec (the keys of an [[outputs]] table: `every` and the type's own) plus a factory.
// The scenario's [[outputs]] tables, its [output] shorthand (cells_every, frame_every, …) and
// any other front end build observers through it, so a new output is its observer plus one
// entry in output_registry.cpp.
//
//   [[outputs]]
//   type = "frames"
//   every = 200
//   frame_background = "hydrostatic_stress"
//
// Types: cells (cells.csv), adhesions (adhesions.csv, with [adhesions]), metrics
// (metrics.csv), frames (frames/*.png), lattice_vti (lattice/*.vti), substrate_vti
// (substrate/*.vti, with [substrate]), field_vti (fields/*.vti, with [fields.NAME]).
#pragma once

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cellmatrix/adhesions/focal_adhesion_model.hpp"
#include "cellmatrix/analysis/metrics_observer.hpp"
#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/core/param_values.hpp"
#include "cellmatrix/core/tensor.hpp"
#include "cellmatrix/cpm/metropolis_sampler.hpp"
#include "cellmatrix/lattice/site_field.hpp"
#include "cellmatrix/substrate/substrate.hpp"

namespace cellmatrix {

// What the observers of one simulation may read (pointers: null when the part is absent).
struct OutputSources {
  FieldRegistry* fields = nullptr;
  Substrate* substrate = nullptr;  // observers that read stresses switch them on
  const FocalAdhesionModel* adhesions = nullptr;
  const std::vector<Vec2>* nodal_force = nullptr;  // the traction phase's (arrows in frames)
  const SweepStatistics* sweep_totals = nullptr;   // H_cum in metrics.csv
  double spacing_um = 1.0;
  double seconds_per_mcs = 0.0;              // 0: time_s columns stay empty
  double closing_angle_deg = 0.0;            // aggregates' closing line (the stretch axis, §3.5)
  std::vector<std::string> chemical_fields;  // the [fields.NAME] names, in scenario order
  std::vector<std::string> chemical_field_units;  // their `unit`s, in the same order
};

struct OutputFactory {
  ObjectSpec spec;
  // The problems that only the simulation reveals (a frame_field that names no field, a
  // substrate output without a substrate), as InputErrors of `values`; called before the run
  // folder exists.
  std::function<void(const ParamValues&, const OutputSources&)> check;
  // The observer writing under `out`, and when it fires.
  std::function<std::unique_ptr<Observer>(const ParamValues&, const OutputSources&,
                                          const std::filesystem::path& out)>
      make;
};

const std::vector<OutputFactory>& output_registry();
const OutputFactory* find_output(std::string_view type);
// The columns and context of metrics.csv for a `metrics` output's values: `metrics` (or, when
// empty, default_metrics()), the time scale, the stretch axis, order_radius in sites.
MetricsSettings metrics_settings(const ParamValues& values, const OutputSources& sources);

// The spec's keys other than `type` and `every` (the [output] shorthand takes them as they
// are).
std::vector<ParamSpec> output_options(std::string_view type);

}  // namespace cellmatrix
