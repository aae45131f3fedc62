#include "cellmatrix/analysis/metrics_observer.hpp"

#include <algorithm>
#include <stdexcept>

#include "cellmatrix/analysis/observers.hpp"
#include "cellmatrix/core/checkpoint_archive.hpp"

namespace cellmatrix {
namespace {

std::vector<const morphometry::ScalarMeasure*> resolve_measures(
    const std::vector<std::string>& names, const SweepStatistics* sweep_totals) {
  std::vector<const morphometry::ScalarMeasure*> measures;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string& name = names[i];
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), name) !=
        names.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw std::invalid_argument("metrics: measure '" + name + "' is listed twice");
    }
    if (name == kCumulativeEnergyMetric) {
      if (sweep_totals == nullptr) {
        throw std::invalid_argument("metrics: H_cum needs the running totals of a CPM sweep");
      }
      measures.push_back(nullptr);
      continue;
    }
    const morphometry::ScalarMeasure* measure = morphometry::find_scalar_measure(name);
    if (measure == nullptr) throw std::invalid_argument("metrics: unknown measure '" + name + "'");
    measures.push_back(measure);
  }
  return measures;
}

}  // namespace

std::vector<std::string> metric_names() {
  std::vector<std::string> names;
  for (const morphometry::ScalarMeasure& m : morphometry::scalar_measures()) {
    names.emplace_back(m.name);
  }
  names.emplace_back(kCumulativeEnergyMetric);
  return names;
}

std::vector<std::string> default_metrics(bool with_adhesions) {
  std::vector<std::string> names = metric_names();
  if (!with_adhesions) std::erase(names, std::string("mean_adhesion_size"));
  return names;
}

std::vector<std::string> metrics_header(const std::vector<std::string>& measures) {
  std::vector<std::string> header{"mcs", "time_s"};
  header.insert(header.end(), measures.begin(), measures.end());
  return header;
}

MetricsObserver::MetricsObserver(const std::filesystem::path& path, MetricsSettings settings,
                                 const FieldRegistry* fields, const SweepStatistics* sweep_totals)
    : settings_(std::move(settings)),
      measures_(resolve_measures(settings_.measures, sweep_totals)),
      fields_(fields),
      sweep_totals_(sweep_totals),
      writer_(path, metrics_header(settings_.measures)) {}

double MetricsObserver::evaluate(const morphometry::ScalarMeasure* measure,
                                 const CpmState& state) const {
  if (measure == nullptr) return ledger_.current();
  morphometry::MeasureContext context{state, fields_, settings_.closing_angle_deg,
                                      settings_.order_radius};
  return measure->evaluate(context);
}

void MetricsObserver::observe(const Observation& observation) {
  // The ledger records every observation (not only when H_cum is a column) so that its first
  // record, the reference H(0), is the first row of the table.
  if (sweep_totals_ != nullptr) ledger_.record(observation.mcs, *sweep_totals_);
  std::vector<double> values;
  values.reserve(measures_.size());
  for (const morphometry::ScalarMeasure* measure : measures_) {
    values.push_back(evaluate(measure, observation.state));
  }
  std::vector<CsvValue> row;
  row.reserve(values.size() + 2);
  row.emplace_back(observation.mcs);
  const double time_s = static_cast<double>(observation.mcs) * settings_.seconds_per_mcs;
  row.push_back(settings_.seconds_per_mcs > 0 ? CsvValue(time_s) : CsvValue(std::string_view()));
  for (const double v : values) row.emplace_back(v);
  writer_.row(row);
  writer_.flush();
}

void MetricsObserver::finish() {
  writer_.finalize();
}

void MetricsObserver::save_state(CheckpointWriter& out) const {
  save_table_state(writer_, out);
  out.write(ledger_.reference());
  out.write_array(ledger_.series());
}

void MetricsObserver::load_state(CheckpointReader& in) {
  load_table_state(writer_, in);
  const auto reference = in.read<double>();
  std::vector<morphometry::EnergyPoint> series;
  in.read_array(series);
  ledger_.restore(reference, std::move(series));
}

}  // namespace cellmatrix
