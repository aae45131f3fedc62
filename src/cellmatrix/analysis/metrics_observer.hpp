// metrics.csv: the named measures of the configuration (morphometry/measures.hpp) and the
// cumulative energy H_cum, one row per sampled MCS:
//   mcs,time_s,<measure>,...
// time_s = MCS × seconds_per_mcs (empty without a time scale, as in cells.csv); a measure that
// is undefined for the configuration (no cells, no contacts) is written as nan.
//
// The same observer writes analysis.csv for `cellmatrix analyze` from saved lattices, so a live
// table and an analysis of the same frames have the same columns and the same numbers. H_cum is
// the exception: it is the sampler's ledger of accepted ΔH (morphometry/energy_ledger.hpp), not
// a function of one configuration, so only a live run can record it.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "cellmatrix/analysis/observer.hpp"
#include "cellmatrix/cpm/metropolis_sampler.hpp"
#include "cellmatrix/io/csv_writer.hpp"
#include "cellmatrix/lattice/site_field.hpp"
#include "cellmatrix/morphometry/energy_ledger.hpp"
#include "cellmatrix/morphometry/measures.hpp"

namespace cellmatrix {

// The column of the cumulative energy H(t) − H(0) = Σ accepted ΔH (model-spec §8).
inline constexpr std::string_view kCumulativeEnergyMetric = "H_cum";

// Every name a metrics list accepts: the scalar measures, then H_cum.
std::vector<std::string> metric_names();

// The list an empty `output.metrics` stands for: every scalar measure and H_cum.
// mean_adhesion_size only with focal adhesions: elsewhere there is no adhesion_size field and
// the column would be nan in every row.
std::vector<std::string> default_metrics(bool with_adhesions);

struct MetricsSettings {
  std::vector<std::string> measures;  // the columns after mcs,time_s, in this order
  double seconds_per_mcs = 0.0;       // 0: time_s is left empty
  double closing_angle_deg = 0.0;     // closing line of aggregate_orientation, from +x (§3.5)
  double order_radius = 0.0;          // r of order_parameter S(r), sites; 0 = global S
};

// "mcs", "time_s", then the measures.
std::vector<std::string> metrics_header(const std::vector<std::string>& measures);

class MetricsObserver final : public Observer {
 public:
  // fields: where mean_adhesion_size finds the adhesion_size field (nullptr: none).
  // sweep_totals: the running totals of the CPM sweep, read at every observation for H_cum;
  // it must outlive the observer. Throws std::invalid_argument for an unknown measure name, a
  // name given twice, or H_cum without sweep totals.
  MetricsObserver(const std::filesystem::path& path, MetricsSettings settings,
                  const FieldRegistry* fields = nullptr,
                  const SweepStatistics* sweep_totals = nullptr);
  std::string_view name() const override { return "metrics_csv"; }
  void observe(const Observation& observation) override;
  void finish() override;
  // Checkpoints: the table's committed size and rows, and the H_cum reference and series.
  void save_state(CheckpointWriter& out) const override;
  void load_state(CheckpointReader& in) override;

 private:
  double evaluate(const morphometry::ScalarMeasure* measure, const CpmState& state) const;

  MetricsSettings settings_;
  std::vector<const morphometry::ScalarMeasure*> measures_;  // nullptr: H_cum
  const FieldRegistry* fields_;
  const SweepStatistics* sweep_totals_;
  morphometry::CumulativeEnergy ledger_;
  CsvWriter writer_;
};

}  // namespace cellmatrix
