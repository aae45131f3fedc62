// [[expected]] tables: what the thesis says a measure of this scenario should be, drawn by
// `cellmatrix report` as a shaded band on the measure's time series. They change nothing in
// the simulation; they carry a figure's expectation along with the scenario that reproduces
// it, so that the report of any run of that scenario shows it next to the measured curve.
//
//   [[expected]]
//   measure = "cells.area"        # cells.<column> (table below) or metrics.<measure>
//   low = 2000.0                  # in the unit the report plots the measure in
//   high = 3000.0
//   from_mcs = 500                # the band starts here (e.g. once the cell has spread)
//   source = "fig. 4.2B: about 2500 µm² at 1 kPa (§4.2.1); band ±20 %"
#pragma once

#include <string>
#include <vector>

#include "cellmatrix/core/param_spec.hpp"
#include "cellmatrix/scenario/scenario.hpp"

namespace cellmatrix {

// The per-cell time series the report draws from cells.csv (mean ± SD over the cells), by
// measure name; the value of a row is column × spacing^spacing_power (areas in µm², lengths in
// µm). "cells.count" counts the rows of a sample; "cells.speed" is the centroid step per MCS.
struct CellSeriesMeasure {
  const char* measure;  // "cells.area"
  const char* column;   // "area_px"; "" for the derived count and speed
  const char* title;
  const char* unit;
  int spacing_power;
};
const std::vector<CellSeriesMeasure>& cell_series_measures();

// Every name `measure` may take: the cells.* series and metrics.<name> for every metrics.csv
// measure (cellmatrix describe measures).
std::vector<std::string> expectable_measures();

const ObjectSpec& expected_spec();

// The section's check: a known measure (with a did-you-mean), low <= high, a source.
void check_expected(const std::vector<NamedObject>& objects);

}  // namespace cellmatrix
