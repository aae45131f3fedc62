#include "cellmatrix/scenario/expected_section.hpp"

#include <algorithm>

#include "cellmatrix/analysis/metrics_observer.hpp"
#include "cellmatrix/core/validate.hpp"

namespace cellmatrix {

const std::vector<CellSeriesMeasure>& cell_series_measures() {
  static const std::vector<CellSeriesMeasure> measures = {
      {"cells.count", "", "cells", "cells", 0},
      {"cells.area", "area_px", "cell area", "µm²", 2},
      {"cells.perimeter", "perimeter_px", "cell perimeter (unlike pairs)", "pairs", 0},
      {"cells.length", "length_px", "cell length (inertia tensor)", "µm", 1},
      {"cells.eccentricity", "eccentricity", "eccentricity", "1", 0},
      {"cells.speed", "", "speed (centroid steps)", "µm/MCS", 1}};
  return measures;
}

std::vector<std::string> expectable_measures() {
  std::vector<std::string> names;
  for (const CellSeriesMeasure& m : cell_series_measures()) names.emplace_back(m.measure);
  for (const std::string& name : metric_names()) names.push_back("metrics." + name);
  return names;
}

const ObjectSpec& expected_spec() {
  static const ObjectSpec s{
      "expected",
      "a thesis expectation drawn on a measure's time series in `cellmatrix report` (changes "
      "nothing in the run)",
      {make_param("measure", ParamType::kString, "", std::nullopt, std::nullopt, "",
                  "cells.count|area|perimeter|length|eccentricity|speed or metrics.<measure>"),
       make_param("low", ParamType::kReal, "", std::nullopt, std::nullopt, "",
                  "lower edge of the expected range, in the unit the report plots"),
       make_param("high", ParamType::kReal, "", std::nullopt, std::nullopt, "",
                  "upper edge of the expected range"),
       make_param("from_mcs", ParamType::kInteger, "MCS", 0.0, std::nullopt, "0",
                  "the range applies from this MCS on"),
       make_param("source", ParamType::kString, "", std::nullopt, std::nullopt, "",
                  "where it comes from: the figure, the thesis's words, how wide the band is "
                  "and why")}};
  return s;
}

void check_expected(const std::vector<NamedObject>& objects) {
  const std::vector<std::string> known = expectable_measures();
  for (const NamedObject& o : objects) {
    const ParamValues& v = o.values;
    const std::string measure = v.text("measure");
    if (std::find(known.begin(), known.end(), measure) == known.end()) {
      throw v.error("measure", "unknown measure '" + measure + "' in '" + v.path() + ".measure'" +
                                   did_you_mean(measure, known) +
                                   " (cells.area, cells.length, ..., or metrics.<a measure of "
                                   "`cellmatrix describe measures`>)");
    }
    if (!(v.real("low") <= v.real("high"))) {
      throw v.error("high", "'" + v.path() + ".high' must be at least '" + v.path() + ".low'");
    }
    if (v.text("source").empty()) {
      throw v.error("source", "'" + v.path() + ".source' is empty: say where the range comes from");
    }
  }
}

}  // namespace cellmatrix
